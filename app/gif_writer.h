#pragma once
// An animated GIF written frame by frame through giflib: each frame quantised to its own 256
// colours (giflib's median cut), only the rectangle that changed since the previous frame stored,
// looping forever. Memory stays one frame whatever the length.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

struct GifFileType;

namespace superz {
class OutputFile;
}

namespace superz {

class GifWriter {
 public:
  /** Opens `path` for a width × height animation. Throws InputError naming the file when giflib
   * cannot open it or the size is outside 1..65535. */
  GifWriter(const std::filesystem::path& path, int width, int height);
  /** Closes the file if Close was not called (errors then are lost: call Close). */
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  /** A frame of 8-bit sRGB (height × width × 3) shown for `delay_cs` hundredths of a second.
   * Throws InputError naming the file on a write error or a buffer of the wrong size. */
  void AddFrame(std::span<const std::uint8_t> rgb, int delay_cs);
  /** Writes the trailer, closes and gives the file its name (until then it is a temporary);
   * throws InputError naming the file on an error. */
  void Close();

  long frames() const { return frames_; }

 private:
  static int WriteBytes(GifFileType* gif, const unsigned char* bytes, int count);
  void Fail(const char* what, int error) const;

  std::filesystem::path path_;
  int width_, height_;
  std::unique_ptr<OutputFile> file_;
  std::string write_error_;  // the OutputFile's message when a write failed
  GifFileType* gif_ = nullptr;
  std::vector<std::uint8_t> previous_;  // (height × width × 3) the last frame, for its changes
  long frames_ = 0;
};

}  // namespace superz
