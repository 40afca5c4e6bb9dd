#pragma once
// Every file superz writes goes through OutputFile: the bytes go to a temporary name in the
// final file's folder, every write is checked, and Commit() fsyncs, closes and renames onto the
// final name. On any failure the temporary is removed and InputError names the final path and
// the reason (strerror), so no output is ever left under its final name half written: a reader
// sees the old file, the complete new one, or none.
//
// Temporary names are ".superz-tmp-PID-N-NAME" (NAME the final name, so its extension stays);
// only a process killed outright (SIGKILL, a power cut) leaves one behind.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "superz/base/output_fault.h"

namespace superz {

/** The prefix of every temporary name OutputFile uses ("run --force" clears these). */
inline constexpr std::string_view kOutputTempPrefix = ".superz-tmp-";

class OutputFile {
 public:
  /** Creates the temporary beside `path`. Throws InputError naming `path` when its folder is
   * missing or not writable, or when `path` exists and is not a regular file (a folder, a
   * device, a FIFO: renaming onto one would replace it). A symbolic link is followed: the file
   * is written where it points. `buffer_bytes` = 0 makes each Write one write(2) loop. */
  explicit OutputFile(const std::filesystem::path& path, std::size_t buffer_bytes = 1 << 16);
  /** Removes the temporary unless Commit() succeeded. */
  ~OutputFile();
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&& other) noexcept;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /** Appends bytes (buffered). Throws InputError (and removes the temporary) on failure. */
  void Write(std::string_view bytes);
  /** Hands what is buffered to the kernel. Throws as Write does. */
  void Flush();
  /** Flush, then fsync: what is written so far survives a power cut (under the temporary). */
  void Sync();
  /** Flush, fsync, close, rename onto the final name. Throws as Write does; afterwards the file
   * is closed either way. */
  void Commit();
  /** Removes the temporary now (what the destructor does when not committed). */
  void Discard() noexcept;

  /** Where a library that writes by file name (niftilib) should write instead of Write(); it
   * must write there and nowhere else. Commit() then syncs and renames that file. */
  const std::filesystem::path& temp_path() const { return temp_path_; }
  /** The final name. */
  const std::filesystem::path& path() const { return path_; }
  bool is_open() const { return fd_ >= 0; }
  /** Bytes handed to the kernel so far. */
  std::uint64_t bytes_written() const { return bytes_written_; }

 private:
  void WriteToFd(const char* data, std::size_t size);
  [[noreturn]] void Fail(const std::string& what, int error);

  std::filesystem::path path_, temp_path_;
  int fd_ = -1;
  std::string buffer_;  // (buffer_capacity_) bytes not yet written
  std::size_t buffer_capacity_ = 0;
  std::uint64_t bytes_written_ = 0;
  std::optional<OutputFault> fault_;
};

/** Writes `bytes` to `path` through an OutputFile: all of it or nothing. */
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace superz
