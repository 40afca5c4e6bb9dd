#include "superz/render/srgb.h"

#include <algorithm>
#include <array>
#include <bit>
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

namespace {

// steps[k - 1]: the smallest float whose code is at least k.
std::array<float, 255> CodeSteps() {
  std::array<float, 255> steps{};
  const std::uint32_t one = std::bit_cast<std::uint32_t>(1.0f);  // code 255
  for (int k = 1; k <= 255; ++k) {
    // Non-negative floats order as their bit patterns do.
    std::uint32_t lo = 0, hi = one;  // LinearToSrgb8(lo) < k (k >= 1) <= LinearToSrgb8(hi)
    while (hi - lo > 1) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      (LinearToSrgb8(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
    }
    steps[std::size_t(k - 1)] = std::bit_cast<float>(hi);
  }
  return steps;
}

}  // namespace

std::uint8_t EncodeSrgb8(float linear) {
  static const std::array<float, 255> steps = CodeSteps();
  if (!(linear >= steps[0])) return 0;  // below the first step, or NaN
  return std::uint8_t(std::upper_bound(steps.begin(), steps.end(), linear) - steps.begin());
}

}  // namespace superz
