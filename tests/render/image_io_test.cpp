#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "superz/base/check.h"
#include "superz/render/image.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

const testing::TempDir& TempDir() { return testing::ProgramTempDir(); }

Image Gradient() {
  Image im(7, 5);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      float* p = im.pixel(x, y);
      const float a = 0.2f + 0.1f * x;
      p[0] = a * (0.1f * y);
      p[1] = a * 0.5f;
      p[2] = a * (1.0f - 0.1f * x);
      p[3] = a;
    }
  return im;
}

TEST(ImageIo, ExrRoundTripKeepsFloatRgba) {
  const Image im = Gradient();
  const auto path = TempDir() / "a.exr";
  WriteImage(path, im);
  const Image back = ReadImage(path);
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  for (std::size_t i = 0; i < im.rgba.size(); ++i) EXPECT_EQ(back.rgba[i], im.rgba[i]);
}

TEST(ImageIo, PfmRoundTripKeepsRgbAndRowOrder) {
  const Image im = Gradient();
  const auto path = TempDir() / "a.pfm";
  WriteImage(path, im);
  const Image back = ReadImage(path);
  ASSERT_EQ(back.width, 7);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(back.pixel(x, y)[c], im.pixel(x, y)[c]);
}

TEST(ImageIo, PngRoundTripWithinEightBits) {
  const Image im = Gradient();
  const auto path = TempDir() / "a.png";
  WriteImage(path, im);
  const Image back = ReadImage(path);
  ASSERT_EQ(back.height, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) {
      EXPECT_NEAR(back.pixel(x, y)[3], im.pixel(x, y)[3], 0.5 / 255 + 1e-6);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.pixel(x, y)[c], im.pixel(x, y)[c], 0.01);
    }
}

TEST(ImageIo, RejectsUnknownExtensionAndEmptyImage) {
  try {
    WriteImage(TempDir() / "a.bmp", Gradient());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(".bmp"));
  }
  try {
    WriteImage(TempDir() / "b.png", Image());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("0x0"));
  }
  EXPECT_THROW(WriteImage("/nonexistent_dir_superz/x.png", Gradient()), InputError);
  EXPECT_THROW(ReadImage(TempDir() / "missing.exr"), InputError);
}

}  // namespace
}  // namespace superz
