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
  const Image im = OverlapView(Lists(), looks);
  // Pixel 0: material colour at the front (shade 1).
  EXPECT_FLOAT_EQ(im.pixel(0, 0)[0], 0.2f);
  EXPECT_FLOAT_EQ(im.pixel(0, 0)[2], 0.6f);
  // Pixel 1: two segments → red, z = 3 of range [1, 4] → shade 1 − 0.75·2/3 = 0.5.
  EXPECT_FLOAT_EQ(im.pixel(1, 0)[0], 0.5f);
  EXPECT_FLOAT_EQ(im.pixel(1, 0)[1], 0.0f);
  // Pixel 2: eight segments → white, at the back (shade 0.25).
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(im.pixel(2, 0)[c], 0.25f);
  // Hiding material 1 makes pixel 1 a single segment.
  looks[1].transparency = 0;
  const Image hidden = OverlapView(Lists(), looks);
  EXPECT_FLOAT_EQ(hidden.pixel(1, 0)[2], 0.6f * 0.5f);
  EXPECT_EQ(OverlapColour(3, {}), Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(OverlapColour(6, {}), Eigen::Vector3f(1, 0, 1));
}

}  // namespace
}  // namespace superz
