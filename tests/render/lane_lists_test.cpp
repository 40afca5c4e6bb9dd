#include "superz/render/internal/lane_lists.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "list_buffers.h"
#include "superz/base/check.h"
#include "superz/render/compositor.h"

namespace superz {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kLanes = LaneLists::kLanes;

using Seg = testing::ListSegment;
using testing::Overlap;
using testing::RandomLists;

// A width × height buffer from row-major pixel lists, with a revision of its own.
SuperZBuffer Buffer(int width, int height, const std::vector<std::vector<Seg>>& lists,
                    int materials) {
  SuperZBuffer b = testing::BufferOfLists(width, height, lists, materials);
  b.revision = NewBufferRevision();
  return b;
}

SuperZBuffer RandomBuffer(int width, int height, int materials, unsigned seed,
                          Overlap overlap = Overlap::kSome) {
  return Buffer(width, height, RandomLists(width, height, materials, seed, overlap), materials);
}

// Which transparencies: all 1 (exact mode's pieces keep the opacities composed at layout), some 0
// (hidden pieces, composed to opacity 0), some in between as well (composed again at them).
enum class Transparencies { kAllOne, kSomeHidden, kSomePartial };

std::vector<MaterialLook> Looks(int materials, Transparencies kind) {
  std::vector<MaterialLook> looks(materials);
  for (int m = 0; m < materials; ++m) {
    looks[m].color = {0.2f + 0.03f * m, 0.9f - 0.02f * m, 0.5f};
    looks[m].specular_color = {1.0f, 0.8f, 0.1f * (m % 7)};
    if (kind != Transparencies::kAllOne && m % 5 == 0) looks[m].transparency = 0.0;
    if (kind == Transparencies::kSomePartial && m % 2) looks[m].transparency = 0.35;
  }
  return looks;
}

// Paper mode (Eqs. 9-11) in double: a → t·a, c → t·c, in z_front order.
PixelRgba PaperPixel(const SuperZBuffer& b, std::span<const MaterialLook> looks, int x, int y) {
  const std::size_t p = std::size_t(y) * b.width + x;
  double T = 1, r = 0, g = 0, bl = 0;
  for (std::uint32_t i = b.offset[p]; i < b.offset[p + 1]; ++i) {
    const MaterialLook& l = looks[b.material[i]];
    const double t = l.transparency, a = -std::expm1(-double(b.tau[i]));
    const double d = b.shade_diffuse[i], s = b.shade_specular[i];
    r += T * t * (l.color.x() * d + l.specular_color.x() * s);
    g += T * t * (l.color.y() * d + l.specular_color.y() * s);
    bl += T * t * (l.color.z() * d + l.specular_color.z() * s);
    T *= 1.0 - t * a;
  }
  return {r, g, bl, 1.0 - T};
}

TEST(LaneLists, InterleavesEightPixelsWithPaddingThatIsZero) {
  // Ten pixels in a row: a full block and a block of two; pixel 1 has three segments, the
  // longest of block 0; pixel 9 one.
  std::vector<std::vector<Seg>> lists(10);
  lists[0] = {{0, 1, 0.5f, 0.1f, 0}};
  lists[1] = {{0, 1, 0.5f, 0.2f, 1}, {2, 3, 1.0f, 0.3f, 0}, {4, 5, 2.0f, 0.4f, 1}};
  lists[9] = {{1, 2, 0.25f, 0.5f, 1}};
  const SuperZBuffer b = Buffer(10, 1, lists, 2);
  LaneLists l;
  LayOutLanes(b, CompositeMode::kPaper, l);
  EXPECT_EQ(l.revision, b.revision);
  ASSERT_EQ(l.blocks_per_row, 2);
  ASSERT_EQ(l.block_step.size(), 3u);
  EXPECT_EQ(l.block_step[1], 3u);  // the longest list of block 0
  EXPECT_EQ(l.block_step[2], 4u);
  ASSERT_EQ(l.value.size(), 4u * kLanes);
  // Step 1 of block 0: pixel 1's second segment in lane 1, padding elsewhere.
  EXPECT_FLOAT_EQ(l.value[1 * kLanes + 1], float(-std::expm1(-1.0)));
  EXPECT_FLOAT_EQ(l.diffuse[1 * kLanes + 1], 0.3f);
  EXPECT_EQ(l.material[2 * kLanes + 1], 1);
  for (int k = 0; k < kLanes; ++k) {
    if (k == 1) continue;
    EXPECT_EQ(l.value[1 * kLanes + k], 0.0f) << "lane " << k;
    EXPECT_EQ(l.diffuse[1 * kLanes + k], 0.0f) << "lane " << k;
  }
  // Block 1: pixel 9 is lane 1; lanes past the image's edge are padding.
  EXPECT_FLOAT_EQ(l.value[3 * kLanes + 1], float(-std::expm1(-0.25)));
  EXPECT_EQ(l.value[3 * kLanes + 0], 0.0f);
  EXPECT_EQ(l.pixel_offset.back(), 5u);
  EXPECT_EQ(l.pixel_offset[2], 4u);
  EXPECT_EQ(l.num_materials, 2);
}

TEST(LaneLists, ExactLayoutMarksGroupsAndOpaquePieces) {
  // Block 0 (pixels 0-7): an overlap gives a group; block 1: an opaque segment alone.
  std::vector<std::vector<Seg>> lists(16);
  lists[3] = {{10, 12, 2.0f, 0.5f, 0}, {11, 13, 4.0f, 0.9f, 1}};
  lists[12] = {{0, 1, kInf, 1.0f, 1}};
  const SuperZBuffer b = Buffer(16, 1, lists, 2);
  LaneLists l;
  LayOutLanes(b, CompositeMode::kExact, l);
  ASSERT_EQ(l.block_kind.size(), 2u);
  EXPECT_EQ(l.block_kind[0], LaneLists::kHasGroups);
  EXPECT_EQ(l.block_kind[1], LaneLists::kHasInfinite);
  EXPECT_EQ(l.block_step[1], 4u);  // the four tidied pieces of pixel 3
  EXPECT_TRUE(l.material[1 * kLanes + 3] & LaneLists::kGroupContinues);
  EXPECT_FALSE(l.material[2 * kLanes + 3] & LaneLists::kGroupContinues);
  EXPECT_FLOAT_EQ(l.value[l.block_step[1] * kLanes + 4], -1.0f);  // −x for the opaque piece
  // The pieces at t = 1: a single one has the opacity of its τ; the group's two, composited one
  // after the other, have the group's transmittance e^−(1 + 2) and add its opacity in proportion
  // to their τ (1 and 2).
  EXPECT_FLOAT_EQ(l.opacity[3], float(-std::expm1(-1.0)));
  const double a1 = l.opacity[1 * kLanes + 3], a2 = l.opacity[2 * kLanes + 3];
  EXPECT_NEAR((1 - a1) * (1 - a2), std::exp(-3.0), 1e-7);
  EXPECT_NEAR(a1, -std::expm1(-3.0) / 3, 1e-7);
  EXPECT_NEAR((1 - a1) * a2, -std::expm1(-3.0) * 2 / 3, 1e-7);
  EXPECT_EQ(l.opacity[l.block_step[1] * kLanes + 4], 1.0f);
  EXPECT_EQ(l.overlapping_pixels, 1u);
}

TEST(LaneLists, SubnormalShadesAreFlushedToZero) {
  const float tiny = 1e-40f;
  ASSERT_LT(tiny, std::numeric_limits<float>::min());
  const SuperZBuffer b = Buffer(1, 1, {{{0, 1, 1.0f, 0.5f, 0, tiny}}}, 1);
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    LaneLists l;
    LayOutLanes(b, mode, l);
    EXPECT_EQ(l.specular[0], 0.0f) << ToString(mode);
    EXPECT_GT(l.diffuse[0], 0.0f) << ToString(mode);
  }
}

TEST(LaneLists, AFailedLayoutLeavesNoValidRevision) {
  SuperZBuffer b = Buffer(2, 1, {{{0, 1, 1.0f, 0.5f, 0}}, {}}, 1);
  LaneLists l;
  LayOutLanes(b, CompositeMode::kExact, l);
  EXPECT_EQ(l.revision, b.revision);
  b.material[0] = 0x8001;  // above the group bit: exact mode cannot hold it
  b.material_rects.resize(0x8002);
  b.revision = NewBufferRevision();
  EXPECT_THROW(LayOutLanes(b, CompositeMode::kExact, l), InputError);
  EXPECT_EQ(l.revision, 0u);
  b.offset.pop_back();
  EXPECT_THROW(LayOutLanes(b, CompositeMode::kPaper, l), InputError);
  EXPECT_EQ(l.revision, 0u);
}

// Both modes against their double-precision definitions, with one lookup table (3 materials)
// and several (20), for each kind of transparencies, with and without groups of coincident
// pieces, on an image whose width is not a multiple of eight.
TEST(LaneLists, CompositeMatchesTheDoublePrecisionDefinitions) {
  for (auto [materials, overlap] : {std::pair{3, Overlap::kSome},
                                    {20, Overlap::kSome},
                                    {3, Overlap::kNone},
                                    {20, Overlap::kNone}}) {
    const SuperZBuffer b = RandomBuffer(37, 3, materials, 11 + materials, overlap);
    if (overlap == Overlap::kNone) {
      LaneLists lanes;
      LayOutLanes(b, CompositeMode::kExact, lanes);
      ASSERT_EQ(lanes.overlapping_pixels, 0u);
    }
    for (Transparencies kind :
         {Transparencies::kAllOne, Transparencies::kSomeHidden, Transparencies::kSomePartial}) {
      const std::vector<MaterialLook> looks = Looks(materials, kind);
      RenderSettings st;
      st.early_termination = 1.0;
      Compositor c;
      std::vector<LookedSegment> looked;
      PixelScratch scratch;
      for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
        st.mode = mode;
        Image im;
        c.Composite(b, looks, st, im);
        for (int y = 0; y < b.height; ++y) {
          for (int x = 0; x < b.width; ++x) {
            PixelRgba p;
            if (mode == CompositeMode::kExact) {
              Compositor::LookSegments(b, looks, x, y, looked);
              p = CompositeExactPixel(looked, {}, 1.0, scratch);
            } else {
              p = PaperPixel(b, looks, x, y);
            }
            const float* q = im.pixel(x, y);
            const std::string where = ToString(mode) + " materials " + std::to_string(materials) +
                                      (overlap == Overlap::kNone ? " disjoint" : "") + " looks " +
                                      std::to_string(int(kind)) + " pixel (" + std::to_string(x) +
                                      ", " + std::to_string(y) + ")";
            EXPECT_NEAR(q[0], p.r, 2e-6) << where;
            EXPECT_NEAR(q[1], p.g, 2e-6) << where;
            EXPECT_NEAR(q[2], p.b, 2e-6) << where;
            EXPECT_NEAR(q[3], p.a, 2e-6) << where;
          }
        }
      }
    }
  }
}

// Exact mode's early termination: the definition stops after the piece or group of coincident
// pieces that brings T to 1 − early_termination or below; the pieces composite one at a time with
// their opacities composed per group, so a lane may stop inside a group: within
// 1 − early_termination of the definition, at any looks. A pixel that the definition does not
// stop is not stopped either. (No material is hidden here: the definition drops hidden segments,
// and with them the boundaries at which it stops.)
TEST(LaneLists, ExactEarlyTerminationStopsWithinItsBound) {
  const SuperZBuffer b = RandomBuffer(37, 3, 3, 14);
  const double et = 0.7;
  for (double odd_t : {1.0, 0.35}) {
    std::vector<MaterialLook> looks = Looks(3, Transparencies::kAllOne);
    for (int m = 1; m < 3; m += 2) looks[m].transparency = odd_t;
    RenderSettings st;
    st.mode = CompositeMode::kExact;
    st.early_termination = et;
    Compositor c;
    Image im;
    c.Composite(b, looks, st, im);
    std::vector<LookedSegment> looked;
    PixelScratch scratch;
    for (int y = 0; y < b.height; ++y) {
      for (int x = 0; x < b.width; ++x) {
        Compositor::LookSegments(b, looks, x, y, looked);
        const PixelRgba p = CompositeExactPixel(looked, {}, et, scratch);
        const float* q = im.pixel(x, y);
        const std::string where = "odd materials at t = " + std::to_string(odd_t) + ", pixel (" +
                                  std::to_string(x) + ", " + std::to_string(y) + ")";
        const double tolerance = p.a < et - 1e-4 ? 2e-6 : 1.0 - et;
        EXPECT_NEAR(q[0], p.r, tolerance) << where;
        EXPECT_NEAR(q[1], p.g, tolerance) << where;
        EXPECT_NEAR(q[2], p.b, tolerance) << where;
        EXPECT_NEAR(q[3], p.a, tolerance) << where;
      }
    }
  }
}

TEST(LaneLists, RectangleCutsBlocksAndLeavesTheRestUntouched) {
  const SuperZBuffer b = RandomBuffer(29, 4, 4, 5);
  const std::vector<MaterialLook> looks = Looks(4, Transparencies::kSomePartial);
  RenderSettings st;
  const PixelRect rect{3, 1, 19, 3};  // starts and ends inside blocks
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    st.mode = mode;
    Compositor c;
    Image full, part(b.width, b.height);
    c.Composite(b, looks, st, full);
    std::fill(part.rgba.begin(), part.rgba.end(), -7.0f);
    const CompositeStats stats = c.Composite(b, looks, st, rect, part);
    EXPECT_EQ(stats.rect, rect);
    for (int y = 0; y < b.height; ++y) {
      for (int x = 0; x < b.width; ++x) {
        for (int ch = 0; ch < 4; ++ch) {
          const float want = rect.Contains(x, y) ? full.pixel(x, y)[ch] : -7.0f;
          EXPECT_EQ(part.pixel(x, y)[ch], want)
              << ToString(mode) << " pixel (" << x << ", " << y << ") channel " << ch;
        }
      }
    }
  }
}

TEST(LaneLists, ImagesBeyondTheCachesAreWrittenTheSameWithStreamingStores) {
  // 400 × 360 pixels (2.3 MB of RGBA floats) are written with streaming stores when composited
  // whole, with ordinary ones in bands of 40 rows: the pixels must be the same.
  const SuperZBuffer b = RandomBuffer(400, 360, 6, 3);
  const std::vector<MaterialLook> looks = Looks(6, Transparencies::kSomeHidden);
  RenderSettings st;
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    st.mode = mode;
    Compositor c;
    Image whole, bands(b.width, b.height);
    c.Composite(b, looks, st, whole);
    for (int y = 0; y < b.height; y += 40)
      c.Composite(b, looks, st, {0, y, b.width, y + 40}, bands);
    EXPECT_EQ(whole.rgba, bands.rgba) << ToString(mode);
  }
}

void ExpectSameLayout(const LaneLists& a, const LaneLists& b, const std::string& where) {
  EXPECT_EQ(a.mode, b.mode) << where;
  EXPECT_EQ(a.width, b.width) << where;
  EXPECT_EQ(a.height, b.height) << where;
  EXPECT_EQ(a.blocks_per_row, b.blocks_per_row) << where;
  EXPECT_EQ(a.revision, b.revision) << where;
  EXPECT_EQ(a.num_materials, b.num_materials) << where;
  EXPECT_EQ(a.overlapping_pixels, b.overlapping_pixels) << where;
  EXPECT_EQ(a.pixel_offset, b.pixel_offset) << where;
  EXPECT_EQ(a.block_step, b.block_step) << where;
  EXPECT_EQ(a.block_kind, b.block_kind) << where;
  EXPECT_EQ(a.block_materials, b.block_materials) << where;
  EXPECT_EQ(a.value, b.value) << where;
  EXPECT_EQ(a.diffuse, b.diffuse) << where;
  EXPECT_EQ(a.specular, b.specular) << where;
  EXPECT_EQ(a.material, b.material) << where;
  EXPECT_EQ(a.opacity, b.opacity) << where;
}

// A buffer edited in rows [y0, y1) (new lists there, with one material more) laid out again in
// those rows from the old layout equals its own full layout, in both modes.
TEST(LaneLists, RelayingOutEditedRowsEqualsAFullLayout) {
  const int width = 37, height = 11, materials = 4;
  const std::vector<std::vector<Seg>> before = RandomLists(width, height, materials, 21),
                                      other = RandomLists(width, height, materials + 1, 22);
  const SuperZBuffer old_buffer = Buffer(width, height, before, materials);
  for (auto [y0, y1] : {std::pair{0, 0}, {0, 3}, {4, 7}, {9, 11}, {0, 11}, {5, 6}}) {
    std::vector<std::vector<Seg>> after = before;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < width; ++x)
        after[std::size_t(y) * width + x] = other[std::size_t(y) * width + x];
    const SuperZBuffer edited = Buffer(width, height, after, materials + 1);
    for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
      const std::string where =
          ToString(mode) + " rows [" + std::to_string(y0) + ", " + std::to_string(y1) + ")";
      LaneLists relaid, full;
      LayOutLanes(old_buffer, mode, relaid);
      RelayOutRows(edited, y0, y1, relaid);
      LayOutLanes(edited, mode, full);
      ExpectSameLayout(relaid, full, where);
    }
  }
}

TEST(LaneLists, RelayOutRowsRejectsWhatItCannotPatch) {
  const SuperZBuffer b = RandomBuffer(20, 6, 3, 8);
  LaneLists lanes;
  LayOutLanes(b, CompositeMode::kExact, lanes);
  auto expect_error = [&](LaneLists from, int y0, int y1, const std::string& what) {
    const LaneLists before = from;
    try {
      RelayOutRows(b, y0, y1, from);
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
    ExpectSameLayout(from, before, what);  // left as it was
  };
  expect_error(lanes, -1, 2, "rows [-1, 2) are outside [0, 6]");
  expect_error(lanes, 3, 7, "rows [3, 7) are outside [0, 6]");
  expect_error(lanes, 4, 3, "rows [4, 3)");
  LaneLists smaller;
  LayOutLanes(RandomBuffer(20, 5, 3, 8), CompositeMode::kExact, smaller);
  expect_error(smaller, 0, 1, "of a 20x6 buffer, got one of 20x5");
  LaneLists incomplete = lanes;
  incomplete.revision = 0;
  expect_error(incomplete, 0, 1, "(incomplete)");
}

}  // namespace
}  // namespace superz
