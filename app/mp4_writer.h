#pragma once
// preview.mp4 through the `ffmpeg` program, when one is on PATH: raw RGB frames piped to its
// stdin (posix_spawn, no shell: every argument, the output path included, is its own argv
// element), encoded as H.264 (libx264) when that ffmpeg has it, else MPEG-4 part 2; yuv420p,
// padded to even dimensions, at the frames' rate. ffmpeg writes to an OutputFile's temporary name
// in the folder, renamed onto the final name once ffmpeg succeeded (base/output_file.h). ffmpeg
// runs in its own process group (a Ctrl-C to the run leaves it to finish the frames so far) and
// on one thread (the run's timings keep their core). If it dies, writes to it fail with EPIPE
// (SIGPIPE is held back while writing) and the rest of the frames are dropped: never a hang or
// a killed run.
//
//   if (auto ffmpeg = FindOnPath("ffmpeg")) {
//     Mp4Writer mp4(*ffmpeg, dir / "preview.mp4", width, height, 30.0);
//     mp4.AddFrame(rgb);                       // height × width × 3 bytes
//     if (std::string error = mp4.Close(); !error.empty()) warn(error);
//   }

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "superz/base/output_file.h"

namespace superz {

/** The first executable regular file named `program` in $PATH's folders (an empty entry: the
 * current folder); none when PATH is unset or holds none. */
std::optional<std::filesystem::path> FindOnPath(const std::string& program);

class Mp4Writer {
 public:
  /** Starts `ffmpeg` writing `path` from width × height RGB frames at `fps` frames a second.
   * Throws InputError naming `path` when its temporary cannot be made or ffmpeg cannot be
   * started. */
  Mp4Writer(const std::filesystem::path& ffmpeg, const std::filesystem::path& path, int width,
            int height, double fps);
  /** Without Close: ffmpeg is stopped and the temporary removed. */
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  /** One frame, (height × width × 3) bytes, row 0 at the top. Ignored once ffmpeg has gone. */
  void AddFrame(const std::vector<std::uint8_t>& rgb);
  /** Ends ffmpeg's input and waits for it; on success renames the file onto its name and
   * returns "", else removes it and returns why ("ffmpeg exited with status 1"). */
  std::string Close();

  /** "libx264" or "mpeg4". */
  const std::string& encoder() const { return encoder_; }
  long frames() const { return frames_; }

 private:
  std::string Wait();

  std::filesystem::path ffmpeg_;
  std::unique_ptr<OutputFile> file_;
  int width_, height_;
  std::string encoder_;
  pid_t pid_ = -1;
  int input_ = -1;       // the write end of ffmpeg's stdin; -1 once closed or broken
  bool broken_ = false;  // a write failed: ffmpeg is gone
  long frames_ = 0;
};

}  // namespace superz
