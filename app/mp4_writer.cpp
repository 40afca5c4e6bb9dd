#include "app/mp4_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "superz/base/check.h"

extern char** environ;

namespace superz {
namespace {

// Spawns argv[0] with stdin from `in` (-1: /dev/null), stdout to `out` (-1: /dev/null) and
// stderr shared, in its own process group. Returns its pid; throws InputError naming `what`.
pid_t Spawn(const std::vector<std::string>& args, int in, int out, const std::string& what) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (in >= 0)
    posix_spawn_file_actions_adddup2(&actions, in, 0);
  else
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  if (out >= 0)
    posix_spawn_file_actions_adddup2(&actions, out, 1);
  else
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw InputError(what + ": could not start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

std::string ExitText(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "ended with wait status " + std::to_string(status);
}

int WaitFor(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// Whether `ffmpeg -encoders` lists libx264 (its output read whole: a few kilobytes).
bool HasLibx264(const std::filesystem::path& ffmpeg, const std::string& what) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return false;
  pid_t pid = -1;
  try {
    pid = Spawn({ffmpeg.string(), "-hide_banner", "-loglevel", "error", "-encoders"}, -1, fds[1],
                what);
  } catch (const InputError&) {
    close(fds[0]);
    close(fds[1]);
    throw;
  }
  close(fds[1]);
  std::string listing;
  char buffer[4096];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    listing.append(buffer, std::size_t(n));
  }
  close(fds[0]);
  WaitFor(pid);
  return listing.find(" libx264 ") != std::string::npos;
}

// write(2) of all of `bytes` with SIGPIPE held back: a reader that has gone gives EPIPE here,
// and the signal it raised is taken off this thread before SIGPIPE is let through again.
bool WriteAll(int fd, const std::uint8_t* bytes, std::size_t size) {
  sigset_t pipe_signal, old_mask, pending;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old_mask);
  sigpending(&pending);
  const bool was_pending = sigismember(&pending, SIGPIPE);
  bool ok = true;
  while (size > 0) {
    const ssize_t n = write(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      break;
    }
    bytes += n;
    size -= std::size_t(n);
  }
  sigpending(&pending);
  if (!was_pending && sigismember(&pending, SIGPIPE)) {
    const timespec now{0, 0};
    sigtimedwait(&pipe_signal, nullptr, &now);
  }
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  return ok;
}

}  // namespace

std::optional<std::filesystem::path> FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  const std::string_view folders(path);
  for (std::size_t start = 0; start <= folders.size();) {
    std::size_t end = folders.find(':', start);
    if (end == std::string_view::npos) end = folders.size();
    const std::string folder(folders.substr(start, end - start));
    const std::filesystem::path candidate =
        std::filesystem::path(folder.empty() ? "." : folder) / program;
    struct stat s;
    if (stat(candidate.c_str(), &s) == 0 && S_ISREG(s.st_mode) &&
        access(candidate.c_str(), X_OK) == 0)
      return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

Mp4Writer::Mp4Writer(const std::filesystem::path& ffmpeg, const std::filesystem::path& path,
                     int width, int height, double fps)
    : ffmpeg_(ffmpeg), file_(std::make_unique<OutputFile>(path)), width_(width), height_(height) {
  const std::string what = path.string();
  encoder_ = HasLibx264(ffmpeg, what) ? "libx264" : "mpeg4";
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.9g", fps);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  std::vector<std::string> args = {ffmpeg.string(), "-hide_banner", "-loglevel", "error", "-y"};
  // In: raw RGB frames on stdin.
  args.insert(args.end(), {"-f", "rawvideo", "-pix_fmt", "rgb24", "-video_size", size});
  args.insert(args.end(), {"-framerate", rate, "-i", "pipe:0"});
  // Out: yuv420p needs even sides; one thread leaves the run its core.
  args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", encoder_});
  if (encoder_ == "mpeg4") args.insert(args.end(), {"-q:v", "3"});
  args.insert(args.end(), {"-pix_fmt", "yuv420p", "-threads", "1"});
  args.insert(args.end(), {"-f", "mp4", file_->temp_path().string()});
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    throw InputError(what + ": a pipe to ffmpeg: " + std::strerror(errno));
  try {
    pid_ = Spawn(args, fds[0], -1, what);
  } catch (const InputError&) {
    close(fds[0]);
    close(fds[1]);
    throw;
  }
  close(fds[0]);
  input_ = fds[1];
}

Mp4Writer::~Mp4Writer() {
  if (pid_ < 0) return;
  if (input_ >= 0) close(input_);
  kill(pid_, SIGTERM);
  WaitFor(pid_);
}

void Mp4Writer::AddFrame(const std::vector<std::uint8_t>& rgb) {
  SUPERZ_CHECK(rgb.size() == std::size_t(width_) * std::size_t(height_) * 3,
               "an MP4 frame of " + std::to_string(rgb.size()) + " bytes, expected " +
                   std::to_string(width_) + "x" + std::to_string(height_) + "x3");
  if (broken_ || input_ < 0) return;
  if (!WriteAll(input_, rgb.data(), rgb.size())) {
    broken_ = true;
    return;
  }
  ++frames_;
}

std::string Mp4Writer::Close() {
  SUPERZ_CHECK(pid_ >= 0, "Mp4Writer::Close twice");
  std::string error = Wait();
  if (error.empty()) {
    try {
      file_->Commit();
    } catch (const InputError& e) {
      error = e.what();
    }
  }
  file_.reset();  // removes the temporary unless committed
  return error;
}

std::string Mp4Writer::Wait() {
  close(input_);
  input_ = -1;
  const int status = WaitFor(pid_);
  pid_ = -1;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
    return broken_ ? "ffmpeg exited with status 0 before taking every frame" : "";
  return "ffmpeg " + ExitText(status);
}

}  // namespace superz
