#include "superz/render/overlap_view.h"

#include <gtest/gtest.h>

namespace superz {
namespace {

// A 3x1 buffer: pixel 0 has one segment, pixel 1 two, pixel 2 eight.
SuperZBuffer Lists() {
  SuperZBuffer b;
  b.width = 3;
  b.height = 1;
  b.offset = {0, 1, 3, 11};
  for (int i = 0; i < 11; ++i) {
    b.z_front.push_back(i == 0 ? 1.0f : i == 1 ? 3.0f : 1.0f + i);
    b.z_back.push_back(b.z_front.back() + 1);
    b.tau.push_back(1);
    b.shade_diffuse.push_back(1);
    b.shade_specular.push_back(0);
    b.material.push_back(i == 2 ? 1 : 0);
    b.count.push_back(1);
  }
  b.material_rects = {{0, 0, 3, 1}, {1, 0, 2, 1}};
  return b;
}

TEST(OverlapView, ColoursByCountAndShadesByDepth) {
  std::vector<MaterialLook> looks(2);
  looks[0].color = {0.2f, 0.4f, 0.6f};
  const OverlapImage view = OverlapView(Lists(), looks);
  const Image& im = view.image;
  EXPECT_EQ(view.max_overlaps, 7);
  // Pixel 0: material colour at the front (shade 1).
  EXPECT_FLOAT_EQ(im.pixel(0, 0)[0], 0.2f);
  EXPECT_FLOAT_EQ(im.pixel(0, 0)[2], 0.6f);
  // Pixel 1: two segments → red, z = 3 of range [1, 4] → shade 1 − 0.75·2/3 = 0.5.
  EXPECT_FLOAT_EQ(im.pixel(1, 0)[0], 0.5f);
  EXPECT_FLOAT_EQ(im.pixel(1, 0)[1], 0.0f);
  // Pixel 2: eight segments, the most of any pixel → the ramp's rose end, sRGB (0.72, 0.21,
  // 0.47) = linear (0.4770, 0.0363, 0.1873), at the back (shade 0.25).
  EXPECT_NEAR(im.pixel(2, 0)[0], 0.25 * 0.4770, 1e-4);
  EXPECT_NEAR(im.pixel(2, 0)[1], 0.25 * 0.0363, 1e-4);
  EXPECT_NEAR(im.pixel(2, 0)[2], 0.25 * 0.1873, 1e-4);
  // Hiding material 1 makes pixel 1 a single segment.
  looks[1].transparency = 0;
  const Image hidden = OverlapView(Lists(), looks).image;
  EXPECT_FLOAT_EQ(hidden.pixel(1, 0)[2], 0.6f * 0.5f);
  EXPECT_EQ(OverlapColour(3, {}, 7), Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(OverlapColour(6, {}, 7), Eigen::Vector3f(1, 0, 1));
}

TEST(OverlapView, CountsAboveSixGetDistinctColoursOfRisingLightness) {
  const int max_overlaps = 40;
  double last_luminance = -1;
  for (int overlaps = kOverlapCodes + 1; overlaps <= max_overlaps; ++overlaps) {
    const Eigen::Vector3f c = OverlapColour(overlaps, {}, max_overlaps);
    const double luminance = 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z();
    EXPECT_GT(luminance, last_luminance) << overlaps << " overlaps";
    last_luminance = luminance;
    // Not one of the six codes at any depth shade.
    for (int code = 1; code <= kOverlapCodes; ++code)
      for (float shade = 0.25f; shade <= 1.0f; shade += 0.01f)
        EXPECT_GT((c - shade * OverlapColour(code, {}, max_overlaps)).norm(), 0.1f)
            << overlaps << " overlaps look like code " << code << " shaded " << shade;
  }
  // The ramp's top is pale yellow (sRGB 0.99, 0.99, 0.75), and counts above the top keep it.
  EXPECT_NEAR(OverlapColour(max_overlaps, {}, max_overlaps).z(), 0.522, 1e-3);
  EXPECT_EQ(OverlapColour(max_overlaps + 5, {}, max_overlaps),
            OverlapColour(max_overlaps, {}, max_overlaps));
}

}  // namespace
}  // namespace superz
