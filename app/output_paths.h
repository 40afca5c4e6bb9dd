#pragma once
// Output paths checked before any work, so that a bad one is found in a second, not after a cast
// and with some outputs already written.

#include <filesystem>
#include <string>

namespace superz {

/** A file the command will write for `flag`: its folder must exist and be writable, and it must
 * not be a folder or a device. Throws InputError naming the file, the flag and what was
 * expected (or the reason, strerror). */
void CheckWritableFile(const std::filesystem::path& file, const std::string& flag);

/** The same for an image, whose extension must also be one the image writer knows (.png, .pfm,
 * .exr). */
void CheckImageFile(const std::filesystem::path& file, const std::string& flag);

}  // namespace superz
