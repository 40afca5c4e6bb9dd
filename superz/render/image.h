#pragma once
// Images: linear, premultiplied float RGBA, row 0 at the top.

#include <filesystem>
#include <vector>

#include "superz/render/pixel_rect.h"

namespace superz {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  // (height × width × 4), premultiplied, linear

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4, 0.0f) {}
  float* pixel(int x, int y) { return &rgba[(std::size_t(y) * width + x) * 4]; }
  const float* pixel(int x, int y) const { return &rgba[(std::size_t(y) * width + x) * 4]; }
};

/** Writes by extension: .png (8-bit sRGB over the image's own alpha), .pfm or .exr (linear float
 * RGBA, alpha kept). Throws InputError for another extension or an unwritable file. */
void WriteImage(const std::filesystem::path& path, const Image& image);
/** Reads .png, .pfm or .exr back into linear premultiplied RGBA. */
Image ReadImage(const std::filesystem::path& path);

}  // namespace superz
