#pragma once
// An OpenEXR file's headers checked before OpenEXR reads them: OpenEXR allocates what an
// attribute's stored size claims before it reads the value, so a 1 KB file claiming a 1.3 GB
// attribute took 1.3 GB (found by fuzz/deep_exr_fuzz). Here every attribute must fit in what is
// left of the file, names must end within their length limit, and the headers must end.

#include <filesystem>

namespace superz {

/** Throws InputError naming `path`, the attribute and its size when the headers of the OpenEXR
 * file do not fit in it (or the magic number is not OpenEXR's). Reads at most the headers. */
void CheckExrHeaders(const std::filesystem::path& path);

}  // namespace superz
