#include "superz/render/internal/lane_opacities.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "list_buffers.h"
#include "superz/base/check.h"
#include "superz/render/compositor.h"

namespace superz {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kLanes = LaneLists::kLanes;
using Seg = testing::ListSegment;

SuperZBuffer Buffer(int width, int height, const std::vector<std::vector<Seg>>& lists,
                    int materials) {
  SuperZBuffer b = testing::BufferOfLists(width, height, lists, materials);
  b.revision = NewBufferRevision();
  return b;
}

// Blocks that hold a piece of a material of `changed`, counted pixel by pixel.
std::size_t BlocksWith(const LaneLists& l, const std::vector<int>& changed) {
  std::size_t n = 0;
  for (int y = 0; y < l.height; ++y)
    for (int x0 = 0; x0 < l.width; x0 += kLanes) {
      const std::size_t block = std::size_t(y) * l.blocks_per_row + x0 / kLanes;
      bool any = false;
      for (int x = x0; x < std::min(x0 + kLanes, l.width); ++x) {
        const std::size_t p = std::size_t(y) * l.width + x;
        for (std::uint32_t j = 0; j < l.pixel_offset[p + 1] - l.pixel_offset[p]; ++j) {
          const int m = l.material[(l.block_step[block] + j) * kLanes + x % kLanes] &
                        LaneLists::kMaterialMask;
          for (int c : changed) any |= m == c;
        }
      }
      n += any;
    }
  return n;
}

// Composing again where transparencies changed gives the layout made at them, bit for bit, and
// touches only the blocks of the materials that changed.
TEST(LaneOpacities, ChangedTransparenciesEqualALayoutMadeAtThem) {
  const int materials = 5;
  const SuperZBuffer b = Buffer(45, 6, testing::RandomLists(45, 6, materials, 7), materials);
  LaneLists l;
  LayOutLanes(b, CompositeMode::kExact, l);
  EXPECT_EQ(l.opacity_t, std::vector<float>(materials, 1.0f));
  const std::vector<std::vector<float>> steps = {
      {1, 0.5f, 1, 1, 1}, {0.2f, 0.5f, 0, 1, 0.9f}, {0.2f, 0.5f, 0, 1, 0.9f}, {1, 1, 1, 1, 1}};
  std::vector<float> before = l.opacity_t;
  for (const std::vector<float>& t : steps) {
    std::vector<int> changed;
    for (int m = 0; m < materials; ++m)
      if (t[m] != before[m]) changed.push_back(m);
    const std::string where = "materials changed: " + std::to_string(changed.size());
    EXPECT_EQ(ChangedTransparencies(l, t) != 0, !changed.empty()) << where;
    const std::size_t composed = SetTransparencies(l, t);
    EXPECT_EQ(composed, BlocksWith(l, changed)) << where;
    EXPECT_EQ(l.opacity_t, t) << where;
    LaneLists fresh;
    LayOutLanes(b, CompositeMode::kExact, fresh, t);
    EXPECT_EQ(l.opacity, fresh.opacity) << where;
    before = t;
  }
  // Missing transparencies are 1.
  SetTransparencies(l, std::vector<float>{0.5f});
  EXPECT_EQ(l.opacity_t, (std::vector<float>{0.5f, 1, 1, 1, 1}));
}

TEST(LaneOpacities, TransparenciesOutsideZeroToOneAreRejected) {
  const SuperZBuffer b = Buffer(9, 2, testing::RandomLists(9, 2, 3, 4), 3);
  LaneLists l;
  LayOutLanes(b, CompositeMode::kExact, l);
  const std::vector<float> before = l.opacity;
  for (float bad : {-0.1f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
    const std::vector<float> t = {1.0f, bad, 0.5f};
    EXPECT_THAT([&] { SetTransparencies(l, t); },
                ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(
                    "material 1: transparency got " + std::string(std::isnan(bad) ? "nan" : ""))));
    EXPECT_EQ(l.opacity, before);
    EXPECT_EQ(l.opacity_t, std::vector<float>(3, 1.0f));
    LaneLists fresh;
    EXPECT_THROW(LayOutLanes(b, CompositeMode::kExact, fresh, t), InputError);
    EXPECT_EQ(fresh.revision, 0u);
  }
}

// On two threads (a layout big enough for a second one), the same opacities and counts as on one.
TEST(LaneOpacities, TwoThreadsComposeWhatOneDoes) {
  const int materials = 4;
  const SuperZBuffer b = Buffer(400, 120, testing::RandomLists(400, 120, materials, 5), materials);
  LaneLists one, two;
  LayOutLanes(b, CompositeMode::kExact, one);
  ASSERT_GE(one.num_steps() * kLanes, std::size_t(2) << 17);
  two = one;
  const std::vector<float> t = {0.3f, 1.0f, 0.0f, 0.8f};
  const std::size_t n1 = SetTransparencies(one, t, 1), n2 = SetTransparencies(two, t, 2);
  EXPECT_EQ(n1, n2);
  EXPECT_EQ(n1, BlocksWith(one, {0, 2, 3}));
  EXPECT_EQ(one.opacity, two.opacity);
  EXPECT_EQ(one.opacity_t, two.opacity_t);
}

// The single-piece pass (the least work of a compose, measured by superz_bench) gives every piece
// that is a group of one what composing gives it, bit for bit, and differs in groups of two or
// more, where it leaves out the group weights.
TEST(LaneOpacities, SinglePiecesAreComposedAsGroupsOfOne) {
  const int materials = 3;
  const std::vector<float> t = {0.4f, 1.0f, 0.0f};
  for (const testing::Overlap overlap : {testing::Overlap::kNone, testing::Overlap::kSome}) {
    const SuperZBuffer b =
        Buffer(37, 5, testing::RandomLists(37, 5, materials, 11, overlap), materials);
    LaneLists l;
    LayOutLanes(b, CompositeMode::kExact, l, t);
    std::vector<float> single(l.value.size(), -1.0f);
    SinglePieceOpacities(l, single);
    std::size_t grouped = 0, differ = 0;
    for (std::size_t s = 0; s < l.num_steps(); ++s)
      for (int k = 0; k < kLanes; ++k) {
        const std::size_t i = s * kLanes + k;
        // In a group: continued by the next piece of its lane, or continuing the previous one.
        const bool in_group = (l.material[i] & LaneLists::kGroupContinues) ||
                              (s > 0 && (l.material[i - kLanes] & LaneLists::kGroupContinues));
        grouped += in_group;
        if (in_group)
          differ += single[i] != l.opacity[i];
        else
          ASSERT_EQ(single[i], l.opacity[i]) << "step " << s << " lane " << k;
      }
    if (overlap == testing::Overlap::kNone) {
      EXPECT_EQ(grouped, 0u);
    } else {
      EXPECT_GT(grouped, 100u);
      EXPECT_GT(differ, grouped / 4);
    }
  }
}

// One group of coincident pieces at mixed transparencies: the pieces, composited one after the
// other, have the transmittance of the merged group e^−Στ' and add its opacity in proportion to
// their τ'; a hidden piece adds nothing. An opaque group goes to T = 0 over its visible opaque
// pieces, in proportion to their x; hidden opaque pieces do not make it opaque.
TEST(LaneOpacities, GroupsComposeToTheMergeRule) {
  std::vector<std::vector<Seg>> lists(16);
  // Pixel 3: three segments over [10, 12], τ 2, 4 and 1 (materials 0, 1, 2).
  lists[3] = {{10, 12, 2.0f, 0.5f, 0}, {10, 12, 4.0f, 0.5f, 1}, {10, 12, 1.0f, 0.5f, 2}};
  // Pixel 9: two opaque segments and a finite one over [0, 2] (materials 0, 1, 2).
  lists[9] = {{0, 2, kInf, 1.0f, 0}, {0, 2, kInf, 1.0f, 1}, {0, 2, 3.0f, 0.5f, 2}};
  const SuperZBuffer b = Buffer(16, 1, lists, 3);
  const std::vector<float> t = {0.25f, 0.5f, 0.0f};
  LaneLists l;
  LayOutLanes(b, CompositeMode::kExact, l, t);
  const auto piece = [&](int pixel, int j) {
    const std::size_t block = pixel / kLanes;
    return std::size_t(l.block_step[block] + j) * kLanes + pixel % kLanes;
  };
  ASSERT_EQ(l.pixel_offset[4] - l.pixel_offset[3], 3u);
  const double tau[3] = {0.25 * 2, 0.5 * 4, 0.0};  // τ' in the tidied order of the pieces
  double sum = 0;
  double expected_tau[3];
  for (int j = 0; j < 3; ++j) {
    const int m = l.material[piece(3, j)] & LaneLists::kMaterialMask;
    expected_tau[j] = tau[m];
    sum += tau[m];
  }
  double T = 1;
  for (int j = 0; j < 3; ++j) {
    const double a = l.opacity[piece(3, j)];
    EXPECT_NEAR(T * a, -std::expm1(-sum) * expected_tau[j] / sum, 1e-7) << "piece " << j;
    if (expected_tau[j] == 0) {
      EXPECT_EQ(a, 0.0) << "hidden piece " << j;
    }
    T *= 1 - a;
  }
  EXPECT_NEAR(T, std::exp(-sum), 1e-7);

  // The opaque group: its visible opaque pieces (materials 0 and 1, x 1 each) share it evenly.
  ASSERT_EQ(l.pixel_offset[10] - l.pixel_offset[9], 3u);
  T = 1;
  for (int j = 0; j < 3; ++j) {
    const double a = l.opacity[piece(9, j)];
    const int m = l.material[piece(9, j)] & LaneLists::kMaterialMask;
    EXPECT_NEAR(T * a, m < 2 ? 0.5 : 0.0, 1e-7) << "piece " << j;
    T *= 1 - a;
  }
  EXPECT_EQ(T, 0.0);
  // With material 1 hidden too, material 0's opaque piece alone makes it opaque; with both
  // hidden, the finite piece of material 2 (now shown) is the group.
  SetTransparencies(l, std::vector<float>{1.0f, 0.0f, 1.0f});
  T = 1;
  for (int j = 0; j < 3; ++j) T *= 1 - l.opacity[piece(9, j)];
  EXPECT_EQ(T, 0.0);
  SetTransparencies(l, std::vector<float>{0.0f, 0.0f, 1.0f});
  T = 1;
  for (int j = 0; j < 3; ++j) T *= 1 - l.opacity[piece(9, j)];
  EXPECT_NEAR(T, std::exp(-3.0), 1e-7);
}

// Extreme groups in float: near-opaque sums (1 − e^−70 rounds to 1), very thin pieces beside thick
// ones, and all pieces hidden: opacities in [0, 1], no NaN, and the group's transmittance.
TEST(LaneOpacities, ExtremeGroupsStayFiniteAndExact) {
  std::vector<std::vector<Seg>> lists(8);
  lists[0] = {{0, 1, 40.0f, 0.5f, 0}, {0, 1, 30.0f, 0.5f, 1}};
  lists[1] = {{0, 1, 1e-6f, 0.0f, 0}, {0, 1, 50.0f, 0.5f, 1}, {0, 1, 1e-7f, 0.0f, 2}};
  lists[2] = {{0, 1, 2.0f, 0.5f, 0}, {0, 1, 3.0f, 0.5f, 1}};
  lists[3] = {{0, 1, 1e-30f, 0.0f, 0}, {0, 1, 1e-30f, 0.0f, 1}};
  const SuperZBuffer b = Buffer(8, 1, lists, 3);
  for (const std::vector<float>& t :
       {std::vector<float>{1, 1, 1}, {0.5f, 0.01f, 1}, {0, 0, 0}, {1e-6f, 1, 0}}) {
    LaneLists l;
    LayOutLanes(b, CompositeMode::kExact, l, t);
    for (int p = 0; p < 4; ++p) {
      double sum = 0, T = 1;
      for (std::uint32_t j = 0; j < l.pixel_offset[p + 1] - l.pixel_offset[p]; ++j) {
        const std::size_t i = std::size_t(j) * kLanes + p;
        const float a = l.opacity[i];
        ASSERT_TRUE(a >= 0.0f && a <= 1.0f) << "pixel " << p << " piece " << j << ": " << a;
        sum += double(t[l.material[i] & LaneLists::kMaterialMask]) * l.value[i];
        T *= 1.0 - a;
      }
      const std::string where = "pixel " + std::to_string(p) + ", t " + std::to_string(t[0]) + " " +
                                std::to_string(t[1]) + " " + std::to_string(t[2]);
      EXPECT_NEAR(T, std::exp(-sum), 2e-7 + 1e-6 * std::exp(-sum)) << where;
    }
  }
}

}  // namespace
}  // namespace superz
