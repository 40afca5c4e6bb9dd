#include <algorithm>
#include <cmath>

#include "app/viewer.h"

namespace superz {

std::uint8_t LinearToSrgb8(float linear) {
  // The same encoding and rounding as render/image_io.cpp's PNG writer, so that the window
  // shows exactly the bytes `superz render --out x.png` writes.
  const double v = std::clamp(double(linear), 0.0, 1.0);
  const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
  return std::uint8_t(std::lround(255.0 * s));
}

}  // namespace superz
