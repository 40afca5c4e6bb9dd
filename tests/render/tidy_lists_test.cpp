#include "superz/render/internal/tidy_lists.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "list_buffers.h"
#include "superz/base/check.h"
#include "superz/render/compositor.h"
#include "superz/render/superz_builder.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

using Seg = testing::ListSegment;

// A buffer of `lists.size()` pixels in one row.
SuperZBuffer Row(const std::vector<std::vector<Seg>>& lists, int materials) {
  return testing::BufferOfLists(int(lists.size()), 1, lists, materials);
}

bool Continues(const TidyLists& t, std::size_t i) {
  return t.material[i] & TidyLists::kGroupContinues;
}

TEST(TidyLists, OverlapSplitsIntoOneCoincidentGroup) {
  // A = [10,12] and B = [11,13]: A's front half, {A's back half, B's front half}, B's back half.
  const float ta = 2.0f, tb = 4.0f;
  const SuperZBuffer b = Row({{{10, 12, ta, 0.5f, 0}, {11, 13, tb, 0.9f, 1}}}, 2);
  TidyLists t;
  TidyBuffer(b, t);
  ASSERT_EQ(t.num_pieces(), 4u);
  EXPECT_EQ(t.offset[1], 4u);
  EXPECT_FLOAT_EQ(t.tau[0], ta / 2);
  EXPECT_FALSE(Continues(t, 0));
  EXPECT_TRUE(Continues(t, 1));  // the group of two
  EXPECT_FALSE(Continues(t, 2));
  EXPECT_FLOAT_EQ(t.tau[1], ta / 2);
  EXPECT_FLOAT_EQ(t.tau[2], tb / 2);
  EXPECT_EQ(t.material[1] & TidyLists::kMaterialMask, 0);
  EXPECT_EQ(t.material[2] & TidyLists::kMaterialMask, 1);
  EXPECT_FLOAT_EQ(t.tau[3], tb / 2);
  EXPECT_EQ(t.material[3], 1);
  // Colour per unit opacity: shade / (1 − e^−τ), the same for every piece of a segment.
  EXPECT_FLOAT_EQ(t.diffuse[0], float(0.5 / -std::expm1(-double(ta))));
  EXPECT_FLOAT_EQ(t.diffuse[1], t.diffuse[0]);
  EXPECT_EQ(t.overlapping_pixels, 1u);
}

TEST(TidyLists, DisjointTouchingOpaqueAndEmptySegments) {
  const float inf = std::numeric_limits<float>::infinity();
  const SuperZBuffer b = Row({{{0, 1, 1, 1, 0}, {1, 2, 1, 1, 1}},  // touching: no split
                              {{0, 4, inf, 1, 0}, {2, 3, 1, 1, 1}},
                              {{0, 1, 0, 0, 0}, {3, 3, 0.5f, 0.2f, 1}}},
                             2);
  TidyLists t;
  TidyBuffer(b, t);
  ASSERT_EQ(t.offset.size(), 4u);
  EXPECT_EQ(t.offset[1], 2u);
  EXPECT_FALSE(Continues(t, 0));
  EXPECT_FALSE(Continues(t, 1));
  // The opaque one is cut at 2 and 3; its pieces carry −x, the length fraction.
  ASSERT_EQ(t.offset[2] - t.offset[1], 4u);
  EXPECT_FLOAT_EQ(t.tau[2], -0.5f);
  EXPECT_FLOAT_EQ(t.tau[3], -0.25f);
  EXPECT_TRUE(Continues(t, 3));
  EXPECT_FLOAT_EQ(t.tau[4], 1.0f);
  EXPECT_FLOAT_EQ(t.tau[5], -0.25f);
  // τ = 0 can never show and is dropped; a zero-length segment is one point piece.
  ASSERT_EQ(t.offset[3] - t.offset[2], 1u);
  EXPECT_FLOAT_EQ(t.tau[6], 0.5f);
  EXPECT_EQ(t.overlapping_pixels, 1u);
}

TEST(TidyLists, CompositeMatchesTheDoublePrecisionPixelPrimitive) {
  // Random overlapping lists of three materials; the float composite of the tidied pieces must
  // equal CompositeExactPixel (double, tidying per call) for several looks.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> z(0.0f, 20.0f), len(0.0f, 6.0f), tau(0.0f, 3.0f);
  std::vector<std::vector<Seg>> lists(64);
  for (std::vector<Seg>& list : lists) {
    const int n = int(rng() % 7);
    for (int i = 0; i < n; ++i) {
      const float f = z(rng);
      const float length = i == 2 ? 0.0f : len(rng);  // some point samples inside clusters
      list.push_back({f, f + length, i == 3 ? std::numeric_limits<float>::infinity() : tau(rng),
                      0.3f + 0.1f * i, std::uint16_t(rng() % 3)});
    }
    std::sort(list.begin(), list.end(),
              [](const Seg& a, const Seg& b) { return a.z_front < b.z_front; });
  }
  const SuperZBuffer b = Row(lists, 3);
  RenderSettings st;
  st.mode = CompositeMode::kExact;
  st.early_termination = 1.0;
  Compositor c;
  std::vector<LookedSegment> looked;
  PixelScratch scratch;
  for (double t0 : {1.0, 0.5, 0.05, 0.0}) {
    std::vector<MaterialLook> looks(3);
    looks[0].transparency = t0;
    looks[1].transparency = 1.0 - 0.5 * t0;
    looks[2].color = {0.1f, 0.9f, 0.4f};
    looks[2].transparency = 0.7;
    Image im;
    c.Composite(b, looks, st, im);
    for (int x = 0; x < b.width; ++x) {
      Compositor::LookSegments(b, looks, x, 0, looked);
      const PixelRgba p = CompositeExactPixel(looked, {}, 1.0, scratch);
      const float* q = im.pixel(x, 0);
      EXPECT_NEAR(q[0], p.r, 2e-6) << "pixel " << x << " t " << t0;
      EXPECT_NEAR(q[1], p.g, 2e-6) << "pixel " << x << " t " << t0;
      EXPECT_NEAR(q[2], p.b, 2e-6) << "pixel " << x << " t " << t0;
      EXPECT_NEAR(q[3], p.a, 2e-6) << "pixel " << x << " t " << t0;
    }
  }
  // With early termination a hidden material's ends may stop a pixel inside a segment: the result
  // stays within 1 − early_termination of the primitive's.
  st.early_termination = 0.99;
  std::vector<MaterialLook> looks(3);
  looks[1].transparency = 0.0;
  Image im;
  c.Composite(b, looks, st, im);
  for (int x = 0; x < b.width; ++x) {
    Compositor::LookSegments(b, looks, x, 0, looked);
    const PixelRgba p = CompositeExactPixel(looked, {}, st.early_termination, scratch);
    EXPECT_NEAR(im.pixel(x, 0)[3], p.a, 1 - st.early_termination + 2e-6) << "pixel " << x;
  }
}

TEST(TidyLists, AFailedTidyLeavesNoValidRevision) {
  SuperZBuffer b = Row({{{0, 1, 1, 1, 0}}, {{0, 1, 1, 1, 0x8000}}}, 1);
  b.revision = NewBufferRevision();
  TidyLists t;
  EXPECT_THROW(TidyBuffer(b, t), InputError);
  EXPECT_EQ(t.revision, 0u);
  b.material[1] = 0;
  TidyBuffer(b, t);
  EXPECT_EQ(t.revision, b.revision);
}

// Two balls cast for exact mode, with a sub-object update that moves the second one.
struct ExactScene {
  static RenderSettings ExactSettings() {
    RenderSettings s;
    s.mode = CompositeMode::kExact;
    return s;
  }
  std::vector<RenderMaterial> materials = testing::TwoBalls();
  RenderSettings settings = ExactSettings();
  SuperZBuilder builder{testing::CubeCamera(24.0, 24), settings};
  SuperZBuffer buffer = builder.Build(materials);
  std::vector<MaterialLook> looks = LooksOf(materials);

  void MoveSecondBall() {
    materials[1].field = testing::Ball(24, 1.0, {16, 10, 9}, 5.0);
    builder.Update(buffer, materials, 1);
  }
  // Carves voxels [5, 8] × all × [k0, k1] out of the first ball and updates inside their box;
  // returns the pixels re-cast.
  PixelRect Carve(int k0, int k1) {
    auto carved = std::make_shared<ScalarVolume>(*materials[0].field);
    for (int k = k0; k <= k1; ++k)
      for (int j = 0; j < 24; ++j)
        for (int i = 5; i <= 8; ++i)
          carved->mutable_values()[carved->geometry().Index(i, j, k)] = 0;
    materials[0].field = carved;
    // Trilinear sampling reaches one voxel beyond the changed voxels.
    builder.Update(
        buffer, materials, 0,
        Eigen::AlignedBox3d(Eigen::Vector3d(4, -1, k0 - 1), Eigen::Vector3d(9, 24, k1 + 1)));
    return builder.last_stats().recast_rect;
  }
};

TEST(Compositor, TidyCacheFollowsTheBufferRevision) {
  ExactScene s;
  const std::uint64_t first = s.buffer.revision;
  EXPECT_NE(first, 0u);
  Compositor c;
  Image before, after, fresh;
  EXPECT_TRUE(c.Composite(s.buffer, s.looks, s.settings, before).tidied_buffer);
  EXPECT_FALSE(
      c.Composite(s.buffer, s.looks, s.settings, PixelRect{2, 2, 9, 9}, before).tidied_buffer);
  // A sub-object update gives a new revision, so the compositor re-tidies.
  s.MoveSecondBall();
  EXPECT_NE(s.buffer.revision, first);
  EXPECT_TRUE(c.Composite(s.buffer, s.looks, s.settings, after).tidied_buffer);
  Compositor().Composite(s.buffer, s.looks, s.settings, fresh);
  EXPECT_EQ(after.rgba, fresh.rgba);
  EXPECT_NE(after.rgba, before.rgba);
  // Revision 0 (edited by hand) is tidied on every call.
  s.buffer.revision = 0;
  for (float& tau : s.buffer.tau) tau *= 0.5f;
  Image halved;
  EXPECT_TRUE(c.Composite(s.buffer, s.looks, s.settings, halved).tidied_buffer);
  Compositor().Composite(s.buffer, s.looks, s.settings, fresh);
  EXPECT_EQ(halved.rgba, fresh.rgba);
  EXPECT_NE(halved.rgba, after.rgba);
}

// A sub-object update lays out again only the rows it changed, a chain of them the rows of all,
// and an edit by hand (a new revision outside the chain) every row; the image is the same as a
// fresh compositor's, in both modes.
TEST(Compositor, SubObjectUpdatesLayOutOnlyTheirRows) {
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    ExactScene s;
    s.settings.mode = mode;
    Compositor c;
    Image im, fresh;
    auto composite = [&] {
      const CompositeStats stats = c.Composite(s.buffer, s.looks, s.settings, im);
      Compositor().Composite(s.buffer, s.looks, s.settings, fresh);
      EXPECT_EQ(im.rgba, fresh.rgba) << ToString(mode);
      return stats.laid_out_rows;
    };
    EXPECT_EQ(composite(), 24);
    EXPECT_EQ(composite(), 0);
    const Image before = im;
    const PixelRect carved = s.Carve(10, 13);
    ASSERT_GT(carved.height(), 0);
    ASSERT_LT(carved.height(), 24);
    EXPECT_EQ(composite(), carved.height()) << ToString(mode);
    EXPECT_NE(im.rgba, before.rgba);
    const PixelRect a = s.Carve(3, 4), b = s.Carve(17, 18);
    ASSERT_LT(a.Union(b).height(), 24);
    EXPECT_EQ(composite(), a.Union(b).height()) << ToString(mode);
    // An edit recorded by hand: every pixel of rows [8, 12) changes, so each must be laid out.
    const std::uint64_t from = s.buffer.revision;
    for (std::uint32_t i = s.buffer.offset[8 * 24]; i < s.buffer.offset[12 * 24]; ++i)
      s.buffer.tau[i] *= 0.5f;
    s.buffer.revision = NewBufferRevision();
    s.buffer.edits.push_back({from, s.buffer.revision, PixelRect{0, 8, 24, 12}});
    EXPECT_EQ(composite(), 4) << ToString(mode);
    // A new revision outside the chain: every row.
    for (float& tau : s.buffer.tau) tau *= 0.5f;
    s.buffer.revision = NewBufferRevision();
    EXPECT_EQ(composite(), 24) << ToString(mode);
  }
}

TEST(Compositor, ParallelLanesShareAndRenewTheTidy) {
  ExactScene s;
  std::vector<Compositor> lanes(2);
  const PixelRect full = PixelRect::Full(24, 24);
  Image a, b;
  EXPECT_TRUE(CompositeParallel(s.buffer, s.looks, s.settings, full, a, lanes, 0).tidied_buffer);
  EXPECT_FALSE(CompositeParallel(s.buffer, s.looks, s.settings, full, a, lanes, 0).tidied_buffer);
  s.MoveSecondBall();
  EXPECT_TRUE(CompositeParallel(s.buffer, s.looks, s.settings, full, a, lanes, 0).tidied_buffer);
  Compositor().Composite(s.buffer, s.looks, s.settings, b);
  EXPECT_EQ(a.rgba, b.rgba);
  // A lane used alone afterwards sees the same buffer without re-tidying.
  EXPECT_FALSE(lanes[1].Composite(s.buffer, s.looks, s.settings, b).tidied_buffer);
  EXPECT_EQ(a.rgba, b.rgba);
}

}  // namespace
}  // namespace superz
