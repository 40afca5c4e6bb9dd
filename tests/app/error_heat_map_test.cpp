#include "app/error_heat_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "superz/base/check.h"
#include "superz/render/srgb.h"
#include "tests/support/superz_cli.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::array<int, 3> Srgb8At(const Image& image, int x, int y) {
  const float* p = image.pixel(x, y);
  return {LinearToSrgb8(p[0]), LinearToSrgb8(p[1]), LinearToSrgb8(p[2])};
}

void SetGrey(Image& image, int x, int y, float value) {
  float* p = image.pixel(x, y);
  p[0] = p[1] = p[2] = value;
  p[3] = 1.0f;
}

// 4x1: pixel 0 brighter by 0.5 in the fast image, pixel 1 darker by 0.2, pixels 2, 3 equal.
struct Pair {
  Image fast{4, 1}, reference{4, 1};
  Pair() {
    for (int x = 0; x < 4; ++x) SetGrey(reference, x, 0, 0.3f);
    SetGrey(fast, 0, 0, 0.8f);
    SetGrey(fast, 1, 0, 0.1f);
    SetGrey(fast, 2, 0, 0.3f);
    SetGrey(fast, 3, 0, 0.3f);
  }
};

TEST(ErrorHeatMap, SignOfTheErrorPicksTheSideOfTheColourMap) {
  const Pair pair;
  const std::vector<double> e = LuminanceError(pair.fast, pair.reference);
  EXPECT_NEAR(e[0], 0.5, 1e-6);
  EXPECT_NEAR(e[1], -0.2, 1e-6);
  EXPECT_EQ(e[2], 0.0);
  const ErrorHeatMap map = DrawErrorHeatMap(pair.fast, pair.reference);
  EXPECT_NEAR(map.max_abs_error, 0.5, 1e-6);
  // +max: RdBu's dark red end (sRGB 103, 0, 31).
  EXPECT_EQ(Srgb8At(map.image, 0, 0), (std::array<int, 3>{103, 0, 31}));
  // −0.4 max → −sqrt(0.4) = −0.632 on the map: on the blue side, between RdBu's second and third
  // classes (sRGB 33, 102, 172 and 67, 147, 195), 0.838 of the way.
  const std::array<int, 3> darker = Srgb8At(map.image, 1, 0);
  EXPECT_NEAR(darker[0], 33 + 0.838 * (67 - 33), 1.0);
  EXPECT_NEAR(darker[1], 102 + 0.838 * (147 - 102), 1.0);
  EXPECT_NEAR(darker[2], 172 + 0.838 * (195 - 172), 1.0);
  // No error: RdBu's centre, near white.
  EXPECT_EQ(Srgb8At(map.image, 2, 0), (std::array<int, 3>{247, 247, 247}));
}

TEST(ErrorHeatMap, ColourBarEndsAreTheLargestError) {
  const Pair pair;
  const ErrorHeatMap map = DrawErrorHeatMap(pair.fast, pair.reference);
  EXPECT_EQ(map.top_label, "+0.5");
  EXPECT_EQ(map.bottom_label, "\u22120.5");
  EXPECT_EQ(map.image.width, 4 + kErrorBarStripWidth);
  // The bar's top row is the +max colour, as the map's pixel 0; its bottom row is −max's.
  EXPECT_EQ(Srgb8At(map.image, map.bar_x, map.bar_top), Srgb8At(map.image, 0, 0));
  EXPECT_EQ(Srgb8At(map.image, map.bar_x, map.bar_bottom), (std::array<int, 3>{5, 48, 97}));
  EXPECT_EQ(ErrorLabel(-0.012345), "\u22120.0123");
  EXPECT_DOUBLE_EQ(ScalePosition(-0.25), -0.5);
  EXPECT_DOUBLE_EQ(ScalePosition(0.04), 0.2);
  EXPECT_EQ(ErrorLabel(0), "0");
}

TEST(ErrorHeatMap, IdenticalImagesAreWhite) {
  const Pair pair;
  const ErrorHeatMap map = DrawErrorHeatMap(pair.reference, pair.reference);
  EXPECT_EQ(map.max_abs_error, 0.0);
  EXPECT_EQ(map.top_label, "0");
  for (int x = 0; x < 4; ++x)
    EXPECT_EQ(Srgb8At(map.image, x, 0), (std::array<int, 3>{247, 247, 247}));
}

TEST(ErrorHeatMap, DifferentSizesAreAnError) {
  try {
    LuminanceError(Image(4, 1), Image(2, 2));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("image 4x1 against a reference of 2x2"));
  }
}

using testing::Superz;

TEST(ErrorHeatMap, RenderWritesItBesideTheReferenceOrWhereAsked) {
  const testing::TempDir dir("error_map");
  std::ofstream(dir / "s.toml") << "[volume]\nphantom = \"spheres\"\nsize = [24, 24, 24]\n"
                                   "[render]\nwidth = 32\nheight = 32\nstep = 1.0\ndelta = 1.0\n";
  const std::string scene = (dir / "s.toml").string();
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"render", scene, "--out", (dir / "a.png").string(), "--reference",
                    (dir / "ref.png").string()}),
            0);
  EXPECT_THAT(::testing::internal::GetCapturedStdout(), HasSubstr("ref_error.png"));
  EXPECT_TRUE(fs::exists(dir / "ref_error.png"));
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"render", scene, "--out", (dir / "a.png").string(), "--reference",
                    "--error-map", (dir / "e.png").string()}),
            0);
  ::testing::internal::GetCapturedStdout();
  EXPECT_TRUE(fs::exists(dir / "e.png"));

  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--error-map", (dir / "x.png").string()}, "x.png: needs --reference"},
      {{"--reference", "--error-map", (dir / "x.exr").string()},
       "x.exr: extension \".exr\", expected .png"},
      {{"--reference", "--error-map", (dir / "no" / "x.png").string()}, "--error-map: the folder"},
  };
  for (const auto& [extra, expected] : cases) {
    std::vector<std::string> args = {"render", scene, "--out", (dir / "b.png").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(Superz(args), 1) << expected;
    EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr(expected));
    EXPECT_FALSE(fs::exists(dir / "b.png")) << expected;
  }
}

}  // namespace
}  // namespace superz
