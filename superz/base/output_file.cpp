#include "superz/base/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

#include "superz/base/check.h"

namespace superz {
namespace {

namespace fs = std::filesystem;

// Where the bytes really go: the final path with symbolic links followed (at most 40, as the
// kernel allows), so that writing to a link replaces its target, not the link.
fs::path FollowLinks(const fs::path& path) {
  fs::path p = path;
  std::error_code ec;
  for (int i = 0; i < 40 && fs::is_symlink(p, ec); ++i) {
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return p;
}

std::string TempName(const fs::path& target, unsigned attempt) {
  static std::atomic<unsigned> counter{0};
  return std::string(kOutputTempPrefix) + std::to_string(::getpid()) + "-" +
         std::to_string(counter.fetch_add(1) + attempt) + "-" + target.filename().string();
}

// After the rename, the folder's entry is made durable too. A failure here cannot be undone
// (the file is already in place and complete), and some file systems refuse to sync a folder,
// so it is not an error.
void SyncFolder(const fs::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

OutputFile::OutputFile(const fs::path& path, std::size_t buffer_bytes)
    : path_(path), buffer_capacity_(buffer_bytes) {
  const fs::path target = FollowLinks(path);
  struct stat st;
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw InputError(path.string() + ": found " +
                     (S_ISDIR(st.st_mode) ? "a folder" : "a device, FIFO or socket") +
                     ", expected a regular file or a new name to write");
  fault_ = OutputFaultFor(target.filename().string());
  const fs::path folder = target.parent_path();
  for (unsigned attempt = 0; fd_ < 0; ++attempt) {
    temp_path_ = folder / TempName(target, attempt);
    fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && (errno != EEXIST || attempt == 100)) {
      const int error = errno;
      temp_path_.clear();
      Fail("cannot create a file in the folder '" + (folder.empty() ? "." : folder.string()) + "'",
           error);
    }
  }
  buffer_.reserve(buffer_capacity_);
}

OutputFile::~OutputFile() { Discard(); }

OutputFile::OutputFile(OutputFile&& other) noexcept
    : path_(std::move(other.path_)),
      temp_path_(std::move(other.temp_path_)),
      fd_(std::exchange(other.fd_, -1)),
      buffer_(std::move(other.buffer_)),
      buffer_capacity_(other.buffer_capacity_),
      bytes_written_(other.bytes_written_),
      fault_(std::move(other.fault_)) {
  other.temp_path_.clear();
}

OutputFile& OutputFile::operator=(OutputFile&& other) noexcept {
  if (this != &other) {
    Discard();
    path_ = std::move(other.path_);
    temp_path_ = std::move(other.temp_path_);
    other.temp_path_.clear();
    fd_ = std::exchange(other.fd_, -1);
    buffer_ = std::move(other.buffer_);
    buffer_capacity_ = other.buffer_capacity_;
    bytes_written_ = other.bytes_written_;
    fault_ = std::move(other.fault_);
  }
  return *this;
}

void OutputFile::Discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_path_.empty()) ::unlink(temp_path_.c_str());
  temp_path_.clear();
  buffer_.clear();
}

void OutputFile::Fail(const std::string& what, int error) {
  Discard();
  throw InputError(path_.string() + ": " + what + ": " + std::strerror(error));
}

void OutputFile::WriteToFd(const char* data, std::size_t size) {
  if (fd_ < 0) throw InputError(path_.string() + ": written after it was closed or failed");
  while (size > 0) {
    std::size_t chunk = size;
    int injected = 0;
    if (fault_ && fault_->step == OutputFault::Step::kWrite &&
        bytes_written_ + chunk > fault_->at_byte) {
      chunk = std::size_t(fault_->at_byte - std::min(fault_->at_byte, bytes_written_));
      injected = fault_->error;
    }
    const ssize_t n = chunk > 0 ? ::write(fd_, data, chunk) : 0;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Fail("writing failed after " + std::to_string(bytes_written_) + " bytes", errno);
    bytes_written_ += std::uint64_t(n);
    data += n;
    size -= std::size_t(n);
    if (size > 0 && (injected != 0 || n == 0))  // a write that makes no progress: never spin
      Fail("writing failed after " + std::to_string(bytes_written_) + " bytes",
           injected != 0 ? injected : EIO);
  }
}

void OutputFile::Write(std::string_view bytes) {
  if (buffer_.size() + bytes.size() <= buffer_capacity_) {
    buffer_.append(bytes);
    return;
  }
  Flush();
  if (bytes.size() >= buffer_capacity_)
    WriteToFd(bytes.data(), bytes.size());
  else
    buffer_.append(bytes);
}

void OutputFile::Flush() {
  if (buffer_.empty()) return;
  WriteToFd(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void OutputFile::Sync() {
  Flush();
  if (fd_ < 0) throw InputError(path_.string() + ": synced after it was closed or failed");
  const bool fail_sync = fault_ && fault_->step == OutputFault::Step::kSync;
  if (fail_sync || ::fsync(fd_) != 0) Fail("fsync failed", fail_sync ? fault_->error : errno);
}

void OutputFile::Commit() {
  Sync();
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) Fail("closing failed", errno);
  const fs::path target = FollowLinks(path_);
  const bool fail_rename = fault_ && fault_->step == OutputFault::Step::kRename;
  if (fail_rename || ::rename(temp_path_.c_str(), target.c_str()) != 0)
    Fail("cannot rename the finished file '" + temp_path_.filename().string() + "' onto it",
         fail_rename ? fault_->error : errno);
  temp_path_.clear();
  SyncFolder(target.parent_path());
}

void WriteFileAtomically(const fs::path& path, std::string_view bytes) {
  OutputFile file(path, 0);
  file.Write(bytes);
  file.Commit();
}

}  // namespace superz
