#pragma once
// An OpenEXR file's headers checked before the C++ library (Imf, OpenEXR 3.1) reads them: Imf
// allocates what an attribute claims before it reads the value, and reads a channel list to
// its end whatever size its attribute states, so a small file can make it allocate gigabytes
// (found by fuzz/deep_exr_fuzz). The check is OpenEXR's own C core (OpenEXRCore), whose header
// parse validates every attribute against the file and which allocates through a cap here.

#include <filesystem>

namespace superz {

/** Throws InputError naming `path` and OpenEXRCore's reason when the file's headers are not
 * valid, ask for an image larger than `max_side` a side, or make the parse allocate more than
 * the file's size plus a megabyte at once; or when a scan-line chunk's table claims more than
 * the file holds, or more unpacked bytes in all than SUPERZ_MAX_DECOMPRESSED_BYTES. */
void CheckExrHeaders(const std::filesystem::path& path, int max_side);

}  // namespace superz
