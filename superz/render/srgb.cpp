#include "superz/render/srgb.h"

#include <algorithm>
#include <cmath>

namespace superz {

double LinearToSrgb(double linear) {
  const double v = std::clamp(linear, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

double SrgbToLinear(double srgb) {
  const double v = std::clamp(srgb, 0.0, 1.0);
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

std::uint8_t LinearToSrgb8(double linear) {
  return std::uint8_t(std::lround(255.0 * LinearToSrgb(linear)));
}

double Srgb8ToLinear(std::uint8_t code) { return SrgbToLinear(code / 255.0); }

}  // namespace superz
