#include "superz/base/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "superz/base/check.h"
#include "superz/base/input_limits.h"

namespace superz {
namespace {

std::string KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void Refuse(const std::filesystem::path& path, const std::string& found,
                         std::string_view what) {
  throw InputError(path.string() + ": file: found " + found + ", expected " + std::string(what) +
                   (found == "no such file" ? "" : " (a regular file)"));
}

void RequireRegular(const std::filesystem::path& path, const struct stat& info,
                    std::string_view what) {
  if (!S_ISREG(info.st_mode)) Refuse(path, KindOf(info.st_mode), what);
}

struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

void RequireRegularFile(const std::filesystem::path& path, std::string_view what) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0)
    Refuse(path, errno == ENOENT || errno == ENOTDIR ? "no such file" : std::strerror(errno), what);
  RequireRegular(path, info, what);
}

std::string ReadRegularFile(const std::filesystem::path& path, std::string_view what,
                            std::uint64_t max_bytes) {
  // O_NONBLOCK: a FIFO opens at once instead of waiting for a writer, and fstat then names it.
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0)
    Refuse(path, errno == ENOENT || errno == ENOTDIR ? "no such file" : std::strerror(errno), what);
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) Refuse(path, std::strerror(errno), what);
  RequireRegular(path, info, what);
  if (std::uint64_t(info.st_size) > max_bytes)
    throw InputError(path.string() + ": file: found " + std::to_string(info.st_size) +
                     " bytes, expected at most " + CapText("SUPERZ_MAX_TEXT_BYTES", max_bytes) +
                     " bytes for " + std::string(what));
  std::string text(std::size_t(info.st_size), '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t got = ::read(file.fd, text.data() + done, text.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) Refuse(path, std::string("a read error (") + std::strerror(errno) + ")", what);
    if (got == 0) break;  // shrank while reading
    done += std::size_t(got);
  }
  text.resize(done);
  return text;
}

}  // namespace superz
