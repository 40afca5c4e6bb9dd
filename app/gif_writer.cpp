#include "app/gif_writer.h"

#include <gif_lib.h>

#include <algorithm>
#include <string>
#include <string_view>

#include "superz/base/check.h"
#include "superz/base/output_file.h"

namespace superz {
namespace {

constexpr int kColours = 256;

// The pixels that differ between two frames, as a rectangle [x0, x1) × [y0, y1); a 1×1 one at the
// origin when none do (a frame must still be stored for its delay).
struct Changed {
  int x0, y0, x1, y1;
};

Changed ChangedRect(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b, int width,
                    int height) {
  Changed r{width, height, 0, 0};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = (std::size_t(y) * width + x) * 3;
      if (a[i] == b[i] && a[i + 1] == b[i + 1] && a[i + 2] == b[i + 2]) continue;
      r.x0 = std::min(r.x0, x);
      r.y0 = std::min(r.y0, y);
      r.x1 = std::max(r.x1, x + 1);
      r.y1 = std::max(r.y1, y + 1);
    }
  if (r.x0 >= r.x1) return {0, 0, 1, 1};
  return r;
}

}  // namespace

GifWriter::GifWriter(const std::filesystem::path& path, int width, int height)
    : path_(path), width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 65535 || height > 65535)
    throw InputError(path.string() + ": a GIF of " + std::to_string(width) + "x" +
                     std::to_string(height) + ", expected sides in 1..65535");
  // giflib writes through WriteBytes into an OutputFile (base/output_file.h): a temporary that
  // Close renames, so a failed or killed run leaves no GIF under its name.
  file_ = std::make_unique<OutputFile>(path);
  int error = 0;
  gif_ = EGifOpen(this, &GifWriter::WriteBytes, &error);
  if (!gif_) Fail("cannot open", error);
  EGifSetGifVersion(gif_, true);  // GIF89a: delays and looping
  if (EGifPutScreenDesc(gif_, width, height, 8, 0, nullptr) == GIF_ERROR)
    Fail("cannot write the screen", gif_->Error);
  // The NETSCAPE2.0 application block: loop forever.
  static const unsigned char kLoop[3] = {1, 0, 0};
  if (EGifPutExtensionLeader(gif_, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(gif_, 11, "NETSCAPE2.0") == GIF_ERROR ||
      EGifPutExtensionBlock(gif_, 3, kLoop) == GIF_ERROR ||
      EGifPutExtensionTrailer(gif_) == GIF_ERROR)
    Fail("cannot write the loop block", gif_->Error);
}

GifWriter::~GifWriter() {
  if (gif_) EGifCloseFile(gif_, nullptr);
}

int GifWriter::WriteBytes(GifFileType* gif, const GifByteType* bytes, int count) {
  auto* self = static_cast<GifWriter*>(gif->UserData);
  if (!self->write_error_.empty()) return 0;
  try {
    self->file_->Write(std::string_view(reinterpret_cast<const char*>(bytes), std::size_t(count)));
  } catch (const InputError& e) {  // not through giflib's C frames: kept for Fail to throw
    self->write_error_ = e.what();
    return 0;
  }
  return count;
}

void GifWriter::Fail(const char* what, int error) const {
  if (!write_error_.empty()) throw InputError(write_error_);
  throw InputError(path_.string() + ": " + what + " (giflib: " + GifErrorString(error) + ")");
}

void GifWriter::AddFrame(std::span<const std::uint8_t> rgb, int delay_cs) {
  SUPERZ_CHECK(gif_ != nullptr, "GifWriter::AddFrame after Close");
  const std::size_t size = std::size_t(width_) * std::size_t(height_) * 3;
  if (rgb.size() != size)
    throw InputError(path_.string() + ": a frame of " + std::to_string(rgb.size()) +
                     " bytes, expected " + std::to_string(size) + " (" + std::to_string(width_) +
                     "x" + std::to_string(height_) + " RGB)");
  const Changed r =
      frames_ == 0 ? Changed{0, 0, width_, height_} : ChangedRect(rgb, previous_, width_, height_);
  const int w = r.x1 - r.x0, h = r.y1 - r.y0;
  std::vector<GifByteType> red(std::size_t(w) * h), green(red.size()), blue(red.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t in = (std::size_t(r.y0 + y) * width_ + r.x0 + x) * 3;
      const std::size_t out = std::size_t(y) * w + x;
      red[out] = rgb[in];
      green[out] = rgb[in + 1];
      blue[out] = rgb[in + 2];
    }
  int colours = kColours;
  GifColorType palette[kColours] = {};
  std::vector<GifByteType> indices(red.size());
  if (GifQuantizeBuffer(unsigned(w), unsigned(h), &colours, red.data(), green.data(), blue.data(),
                        indices.data(), palette) == GIF_ERROR)
    Fail("cannot quantise a frame", D_GIF_ERR_NOT_ENOUGH_MEM);
  ColorMapObject* map = GifMakeMapObject(kColours, palette);
  if (!map) Fail("cannot make a colour map", E_GIF_ERR_NOT_ENOUGH_MEM);

  GraphicsControlBlock gcb{};
  gcb.DisposalMode = DISPOSE_DO_NOT;  // the next frame's rectangle lands on this one
  gcb.DelayTime = delay_cs;
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType extension[4];
  EGifGCBToExtension(&gcb, extension);
  const bool ok = EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, 4, extension) != GIF_ERROR &&
                  EGifPutImageDesc(gif_, r.x0, r.y0, w, h, false, map) != GIF_ERROR;
  GifFreeMapObject(map);
  if (!ok) Fail("cannot write a frame", gif_->Error);
  for (int y = 0; y < h; ++y)
    if (EGifPutLine(gif_, indices.data() + std::size_t(y) * w, w) == GIF_ERROR)
      Fail("cannot write a frame's pixels", gif_->Error);
  previous_.assign(rgb.begin(), rgb.end());
  ++frames_;
}

void GifWriter::Close() {
  if (!gif_) return;
  int error = 0;
  const int status = EGifCloseFile(gif_, &error);
  gif_ = nullptr;
  if (status == GIF_ERROR) Fail("cannot finish the file", error);
  file_->Commit();
}

}  // namespace superz
