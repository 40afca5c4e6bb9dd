#pragma once
// Every file superz reads is checked to be a regular file first: opening a FIFO blocks until a
// writer comes, a directory reads as nothing, and a device such as /dev/zero never ends.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace superz {

/** Throws InputError "PATH: file: found no such file, expected WHAT" or "PATH: file: found a FIFO
 * (named pipe), expected WHAT (a regular file)" unless `path` names, through any symbolic links,
 * a regular file. `what` says what the file was for ("a trajectory file"). */
void RequireRegularFile(const std::filesystem::path& path, std::string_view what);

/** The whole of a regular file (opened without blocking, checked on the open descriptor);
 * throws InputError as RequireRegularFile does, and naming the cap for a file of more than
 * max_bytes. */
std::string ReadRegularFile(const std::filesystem::path& path, std::string_view what,
                            std::uint64_t max_bytes);

}  // namespace superz
