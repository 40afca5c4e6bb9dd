#include "superz/render/srgb.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace superz {
namespace {

// Against the pow-based encoder: at every float around each code's step, and at many others from
// below 0 to above 1.
TEST(EncodeSrgb8, GivesLinearToSrgb8sCodeForEveryFloat) {
  // Code k begins where the sRGB value is (k - 1/2) / 255: every float within 512 of there.
  for (int code = 1; code < 256; ++code) {
    const float step = float(SrgbToLinear((code - 0.5) / 255.0));
    const std::uint32_t at = std::bit_cast<std::uint32_t>(step);
    for (std::uint32_t b = at - 512; b <= at + 512; ++b)
      ASSERT_EQ(EncodeSrgb8(std::bit_cast<float>(b)), LinearToSrgb8(std::bit_cast<float>(b)))
          << std::bit_cast<float>(b) << " near the step to " << code;
  }
  std::mt19937 random(7);
  std::uniform_real_distribution<float> value(-0.1f, 1.1f);
  for (int i = 0; i < 200000; ++i) {
    const float v = value(random);
    ASSERT_EQ(EncodeSrgb8(v), LinearToSrgb8(v)) << v;
  }
  EXPECT_EQ(EncodeSrgb8(-1.0f), 0);
  EXPECT_EQ(EncodeSrgb8(2.0f), 255);
  EXPECT_EQ(EncodeSrgb8(std::numeric_limits<float>::infinity()), 255);
  EXPECT_EQ(EncodeSrgb8(std::numeric_limits<float>::quiet_NaN()), 0);
}

}  // namespace
}  // namespace superz
