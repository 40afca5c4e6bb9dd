#pragma once
// Checks a mesh file before OpenMesh reads it. OpenMesh trusts what a file says: it reserves
// memory for the counts in a header (gigabytes for a broken one), loops forever on a PLY version
// that is not a number or a truncated property line, crashes on a property before any element,
// reads `vertex nan` in ASCII STL as 0 and follows an OBJ's `mtllib` wherever it points. So
// every header is parsed here, the counts checked against the caps and the file's size, and the
// body walked (allocating nothing per element) to check each face's vertex count.

#include <filesystem>
#include <string>

#include "superz/base/input_limits.h"

namespace superz {

/** `ext` is the lower-case extension (".obj", ".off", ".stl", ".ply"). Throws InputError
 * "PATH: FIELD: found VALUE, expected WHAT" (naming the cap where one is passed). */
void CheckMeshFile(const std::filesystem::path& path, const std::string& ext,
                   const InputLimits& limits);

}  // namespace superz
