#include "app/overlap_legend.h"

#include <gtest/gtest.h>

#include <set>

#include "superz/render/srgb.h"

namespace superz {
namespace {

// A row of `pixels` pixels, pixel p with p + 1 segments of material 0, every first segment at
// z = 1: the view's depth shading is 1 everywhere, so pixels show their count's colour itself.
SuperZBuffer CountRamp(int pixels) {
  SuperZBuffer b;
  b.width = pixels;
  b.height = 1;
  b.offset = {0};
  for (int p = 0; p < pixels; ++p) {
    for (int i = 0; i <= p; ++i) {
      b.z_front.push_back(1.0f + 2.0f * float(i));
      b.z_back.push_back(b.z_front.back() + 1);
      b.tau.push_back(1);
      b.shade_diffuse.push_back(1);
      b.shade_specular.push_back(0);
      b.material.push_back(0);
      b.count.push_back(1);
    }
    b.offset.push_back(std::uint32_t(b.z_front.size()));
  }
  b.material_rects = {{0, 0, pixels, 1}};
  return b;
}

std::array<std::uint8_t, 3> Srgb8At(const Image& image, int x, int y) {
  const float* p = image.pixel(x, y);
  return {LinearToSrgb8(p[0]), LinearToSrgb8(p[1]), LinearToSrgb8(p[2])};
}

TEST(OverlapLegend, SwatchesShowTheColoursOfTheirCountsInTheView) {
  const int pixels = 30;  // up to 29 overlaps: codes and a ramp from 7 to 29
  std::vector<MaterialLook> looks(1);
  looks[0].color = {0.2f, 0.4f, 0.6f};
  const OverlapImage view = OverlapView(CountRamp(pixels), looks);
  ASSERT_EQ(view.max_overlaps, pixels - 1);
  const OverlapPicture picture = OverlapViewWithLegend(view);
  EXPECT_EQ(picture.image.width, pixels + kOverlapLegendWidth);
  EXPECT_GT(picture.image.height, 1);  // the key is taller than the one-row view

  std::set<int> shown;
  for (const LegendSwatch& s : picture.swatches) {
    ASSERT_GE(s.x, pixels) << "a swatch inside the view";
    // Pixel s.overlaps of the view has s.overlaps + 1 segments.
    EXPECT_EQ(Srgb8At(picture.image, s.x, s.y), Srgb8At(picture.image, s.overlaps, 0))
        << s.overlaps << " overlaps";
    shown.insert(s.overlaps);
  }
  // The six codes, the ramp's ends and its middle.
  for (int overlaps = 1; overlaps <= kOverlapCodes; ++overlaps) EXPECT_TRUE(shown.count(overlaps));
  EXPECT_TRUE(shown.count(kOverlapCodes + 1));
  EXPECT_TRUE(shown.count(pixels - 1));
  EXPECT_EQ(shown.size(), std::size_t(kOverlapCodes + 3));
  // Two segments are red, as the key says.
  EXPECT_EQ(Srgb8At(picture.image, 1, 0), (std::array<std::uint8_t, 3>{255, 0, 0}));
  // A lone segment keeps its material's colour.
  EXPECT_EQ(
      Srgb8At(picture.image, 0, 0),
      (std::array<std::uint8_t, 3>{LinearToSrgb8(0.2), LinearToSrgb8(0.4), LinearToSrgb8(0.6)}));
}

TEST(OverlapLegend, CountsAboveSixAreDistinctInTheView) {
  const int pixels = 30;
  const OverlapPicture picture =
      OverlapViewWithLegend(OverlapView(CountRamp(pixels), std::vector<MaterialLook>(1)));
  std::set<std::array<std::uint8_t, 3>> colours;
  for (int p = kOverlapCodes + 1; p < pixels; ++p) colours.insert(Srgb8At(picture.image, p, 0));
  EXPECT_EQ(colours.size(), std::size_t(pixels - kOverlapCodes - 1));
  for (int code = 1; code <= kOverlapCodes; ++code)
    EXPECT_FALSE(colours.count(Srgb8At(picture.image, code, 0))) << "code " << code;
}

TEST(OverlapLegend, KeyHasText) {
  const OverlapPicture picture =
      OverlapViewWithLegend(OverlapView(CountRamp(3), std::vector<MaterialLook>(1)));
  // The title's row (baseline 18, 13 px font) has light ink on the dark strip.
  int ink = 0;
  for (int y = 6; y < 20; ++y)
    for (int x = 3; x < picture.image.width; ++x) ink += Srgb8At(picture.image, x, y)[0] > 128;
  EXPECT_GT(ink, 40);
  EXPECT_EQ(picture.swatches.size(), std::size_t(kOverlapCodes)) << "no ramp below 7 overlaps";
}

}  // namespace
}  // namespace superz
