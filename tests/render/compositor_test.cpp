#include "superz/render/compositor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "superz/base/check.h"
#include "superz/render/internal/lane_lists.h"
#include "superz/render/reference_renderer.h"
#include "superz/render/superz_builder.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

// A 1x1 buffer from hand-made segments (premultiplied colour = look colour × shade_diffuse).
struct Seg {
  float zf, zb;
  double alpha;
  double shade;
  std::uint16_t material;
};

SuperZBuffer OnePixel(const std::vector<Seg>& segs, int materials) {
  SuperZBuffer b;
  b.width = b.height = 1;
  b.offset = {0, std::uint32_t(segs.size())};
  for (const Seg& s : segs) {
    b.z_front.push_back(s.zf);
    b.z_back.push_back(s.zb);
    b.tau.push_back(float(-std::log1p(-s.alpha)));
    b.shade_diffuse.push_back(float(s.shade));
    b.shade_specular.push_back(0.0f);
    b.material.push_back(s.material);
    b.count.push_back(1);
  }
  b.material_rects.assign(materials, PixelRect{0, 0, 1, 1});
  return b;
}

MaterialLook Look(float r, float g, float b, double t = 1.0) {
  MaterialLook l;
  l.color = {r, g, b};
  l.specular_color = {0, 0, 0};
  l.transparency = t;
  return l;
}

RenderSettings Settings(CompositeMode mode) {
  RenderSettings s;
  s.mode = mode;
  s.early_termination = 1.0;
  return s;
}

TEST(Compositor, TidyVectorDiffersFromFrontZSorting) {
  // DESIGN.md §5 / OpenImageIO: A = [10,12] α .5 colour (.5, 0), B = [11,13] α .9 colour (0, .9).
  const SuperZBuffer b = OnePixel({{10, 12, 0.5, 0.5, 0}, {11, 13, 0.9, 0.9, 1}}, 2);
  const std::vector<MaterialLook> looks = {Look(1, 0, 0), Look(0, 1, 0)};
  Compositor c;
  Image exact, paper;
  const CompositeStats se = c.Composite(b, looks, Settings(CompositeMode::kExact), exact);
  EXPECT_EQ(se.mode, CompositeMode::kExact);
  EXPECT_EQ(se.tidied_pixels, 1u);
  EXPECT_NEAR(exact.rgba[3], 0.95, 1e-5);
  EXPECT_NEAR(exact.rgba[0], 0.41992, 1e-5);
  EXPECT_NEAR(exact.rgba[1], 0.53008, 1e-5);
  const CompositeStats sp = c.Composite(b, looks, Settings(CompositeMode::kPaper), paper);
  EXPECT_EQ(sp.mode, CompositeMode::kPaper);
  EXPECT_NEAR(paper.rgba[3], 0.95, 1e-6);
  EXPECT_NEAR(paper.rgba[0], 0.5, 1e-6);
  EXPECT_NEAR(paper.rgba[1], 0.45, 1e-6);
}

TEST(CompositeExactPixel, SplitHalvesOpacityByPowerRule) {
  // α = .5 over [20, 21] split at 20.5: the front half has α = 1 − √.5 = 0.29289. An opaque
  // fragment at 20.5 shows through (1 − α_front).
  std::vector<LookedSegment> segs = {{20, 21, -std::log1p(-0.5), 1, 0, 0}};
  std::vector<Fragment> frags = {{20.5f, 0, 0, 1, 1}};
  PixelScratch scratch;
  const PixelRgba p = CompositeExactPixel(segs, frags, 1.0, scratch);
  EXPECT_NEAR(p.r, 0.29289, 1e-5);  // k = 1 red over the front half
  EXPECT_NEAR(p.b, 1.0 - 0.29289, 1e-5);
  EXPECT_NEAR(p.a, 1.0, 1e-12);
  // Without the fragment the halves join back into the whole.
  const PixelRgba whole = CompositeExactPixel(segs, {}, 1.0, scratch);
  EXPECT_NEAR(whole.a, 0.5, 1e-12);
  EXPECT_NEAR(whole.r, 0.5, 1e-12);
}

TEST(CompositeExactPixel, MergeCoincidentByOpticalDepth) {
  // (α .5, R 0) merged with (α .5, R .1) → α .75, R .075.
  const double tau = -std::log1p(-0.5);
  std::vector<LookedSegment> segs = {{0, 1, tau, 0, 0, 0}, {0, 1, tau, 0.2f, 0, 0}};
  PixelScratch scratch;
  const PixelRgba p = CompositeExactPixel(segs, {}, 1.0, scratch);
  EXPECT_NEAR(p.a, 0.75, 1e-7);
  EXPECT_NEAR(p.r, 0.075, 1e-7);
}

TEST(CompositeExactPixel, FragmentAtSegmentEndsGoesOutside) {
  std::vector<LookedSegment> segs = {{1, 2, -std::log1p(-0.5), 1, 0, 0}};
  PixelScratch scratch;
  const std::vector<Fragment> front = {{1.0f, 0, 0, 0.5f, 0.5f}};
  const PixelRgba a = CompositeExactPixel(segs, front, 1.0, scratch);
  EXPECT_NEAR(a.b, 0.5, 1e-12);   // fragment first
  EXPECT_NEAR(a.r, 0.25, 1e-12);  // segment behind it
  const std::vector<Fragment> back = {{2.0f, 0, 0, 0.5f, 0.5f}};
  const PixelRgba b = CompositeExactPixel(segs, back, 1.0, scratch);
  EXPECT_NEAR(b.r, 0.5, 1e-12);
  EXPECT_NEAR(b.b, 0.25, 1e-12);
}

TEST(Compositor, OpaqueSegmentsStayFinite) {
  // τ = +inf (α = 1) alone, overlapping another, and with t < 1.
  SuperZBuffer b = OnePixel({{0, 4, 0.5, 0.5, 0}, {1, 2, 0.5, 1.0, 1}}, 2);
  b.tau[1] = std::numeric_limits<float>::infinity();
  for (double t : {0.0, 1e-6, 0.3, 1.0}) {
    for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
      const std::vector<MaterialLook> looks = {Look(1, 1, 1), Look(0, 1, 0, t)};
      Compositor c;
      Image im;
      c.Composite(b, looks, Settings(mode), im);
      for (float v : im.rgba) EXPECT_TRUE(std::isfinite(v)) << "t " << t;
      if (mode == CompositeMode::kExact && t > 0) {
        EXPECT_NEAR(im.rgba[3], 1.0, 1e-12);
      }
    }
  }
}

TEST(Compositor, RejectsBadTransparencyAndImage) {
  const SuperZBuffer b = OnePixel({{0, 1, 0.5, 0.5, 0}}, 1);
  Compositor c;
  Image im;
  for (double t : {-0.1, 1.5, std::nan("")}) {
    const std::vector<MaterialLook> looks = {Look(1, 1, 1, t)};
    try {
      c.Composite(b, looks, Settings(CompositeMode::kExact), im);
      ADD_FAILURE() << "accepted t = " << t;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("transparency"));
    }
  }
  Image wrong(3, 2);
  const std::vector<MaterialLook> looks = {Look(1, 1, 1)};
  try {
    c.Composite(b, looks, Settings(CompositeMode::kExact), wrong);
    ADD_FAILURE() << "accepted a 3x2 image";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("3x2"));
  }
  EXPECT_THROW(c.Composite(b, {}, Settings(CompositeMode::kExact), im), InputError);
}

// --- On a cast scene -------------------------------------------------------------------------

struct Scene {
  Camera camera = testing::CubeCamera(24.0, 24);
  std::vector<RenderMaterial> materials = testing::TwoBalls();
  RenderSettings settings;
  Scene() { settings.early_termination = 1.0; }
};

double MaxDiff(const Image& a, const Image& b, bool alpha_only = false) {
  double d = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
    if (!alpha_only || i % 4 == 3) d = std::max(d, double(std::abs(a.rgba[i] - b.rgba[i])));
  return d;
}

TEST(Compositor, DeltaZeroEqualsReferenceInBothModes) {
  Scene s;
  s.settings.delta = 0.0;
  SuperZBuilder builder(s.camera, s.settings);
  const SuperZBuffer buffer = builder.Build(s.materials);
  ASSERT_GT(buffer.num_segments(), 100u);
  ReferenceRenderer ref(s.camera, s.settings);
  Compositor c;
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    for (double t : {1.0, 0.5}) {
      std::vector<MaterialLook> looks = LooksOf(s.materials);
      looks[0].transparency = t;
      RenderSettings st = s.settings;
      st.mode = mode;
      Image im;
      c.Composite(buffer, looks, st, im);
      const Image r = ref.Render(s.materials, looks, mode);
      double max_alpha = 0;
      for (std::size_t i = 3; i < r.rgba.size(); i += 4)
        max_alpha = std::max<double>(max_alpha, r.rgba[i]);
      EXPECT_GT(max_alpha, 0.5);
      EXPECT_LT(MaxDiff(im, r), 1e-5) << ToString(mode) << " t " << t;
    }
  }
}

TEST(Compositor, ExactModeOpacityIsExactAtDeltaOne) {
  Scene s;
  s.settings.delta = 1.0;
  SuperZBuilder builder(s.camera, s.settings);
  const SuperZBuffer buffer = builder.Build(s.materials);
  RenderSettings fine = s.settings;
  fine.delta = 0.0;
  // δ = 1 really merged samples, so exactness is not that of a per-sample list.
  EXPECT_LT(3 * buffer.num_segments(),
            SuperZBuilder(s.camera, fine).Build(s.materials).num_segments());
  ReferenceRenderer ref(s.camera, s.settings);
  Compositor c;
  double colour_error = 0;
  for (int i = 1; i <= 10; ++i) {
    std::vector<MaterialLook> looks = LooksOf(s.materials);
    looks[0].transparency = looks[1].transparency = 0.1 * i;
    Image im;
    c.Composite(buffer, looks, s.settings, im);
    const Image r = ref.Render(s.materials, looks, CompositeMode::kExact);
    EXPECT_LT(MaxDiff(im, r, true), 1e-4) << "t " << 0.1 * i;
    colour_error = std::max(colour_error, MaxDiff(im, r));
  }
  EXPECT_GT(colour_error, 1e-4);  // colour is approximate at δ = 1; opacity is not
}

TEST(Compositor, RectangleEqualsFullInsideAndLeavesOutside) {
  Scene s;
  SuperZBuilder builder(s.camera, s.settings);
  const SuperZBuffer buffer = builder.Build(s.materials);
  std::vector<MaterialLook> looks = LooksOf(s.materials);
  Compositor c;
  Image full, part(24, 24);
  for (float& v : part.rgba) v = -7.0f;  // a marker no composite writes
  c.Composite(buffer, looks, s.settings, full);
  const PixelRect rect{5, 3, 17, 20};
  const CompositeStats st = c.Composite(buffer, looks, s.settings, rect, part);
  EXPECT_EQ(st.rect, rect);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      for (int ch = 0; ch < 4; ++ch) {
        if (rect.Contains(x, y)) {
          EXPECT_EQ(part.pixel(x, y)[ch], full.pixel(x, y)[ch]);
        } else {
          EXPECT_EQ(part.pixel(x, y)[ch], -7.0f);
        }
      }
}

TEST(Compositor, ParallelEqualsSerial) {
  Scene s;
  s.settings.delta = 0.0;
  const SuperZBuffer buffer = SuperZBuilder(s.camera, s.settings).Build(s.materials);
  const std::vector<MaterialLook> looks = LooksOf(s.materials);
  Compositor c;
  std::vector<Compositor> lanes(3);
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    s.settings.mode = mode;
    Image a, b;
    const CompositeStats sa = c.Composite(buffer, looks, s.settings, a);
    const CompositeStats sb =
        CompositeParallel(buffer, looks, s.settings, PixelRect::Full(24, 24), b, lanes, 0);
    EXPECT_EQ(sb.threads, 3);
    EXPECT_EQ(a.rgba, b.rgba);
    EXPECT_EQ(sa.segments, sb.segments);
    EXPECT_EQ(sa.tidied_pixels, sb.tidied_pixels);
    // By default a rectangle this small is not worth a second thread.
    Image d;
    EXPECT_EQ(
        CompositeParallel(buffer, looks, s.settings, PixelRect::Full(24, 24), d, lanes).threads, 1);
    EXPECT_EQ(a.rgba, d.rgba);
    // A buffer without a revision is laid out by each worker for itself, also by workers that
    // shared a layout just before.
    CompositeParallel(buffer, looks, s.settings, PixelRect::Full(24, 24), d, lanes, 0);
    SuperZBuffer unversioned = buffer;
    unversioned.revision = 0;
    Image e;
    EXPECT_EQ(
        CompositeParallel(unversioned, looks, s.settings, PixelRect::Full(24, 24), e, lanes, 0)
            .threads,
        3);
    EXPECT_EQ(a.rgba, e.rgba);
  }
}

// Blocks of eight pixels (LaneLists) that hold a segment of material m.
std::size_t BlocksWithMaterial(const SuperZBuffer& b, int m) {
  const int per_row = (b.width + LaneLists::kLanes - 1) / LaneLists::kLanes;
  std::vector<bool> with(std::size_t(per_row) * b.height, false);
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      const std::size_t p = std::size_t(y) * b.width + x;
      for (std::uint32_t i = b.offset[p]; i < b.offset[p + 1]; ++i)
        if (b.material[i] == m) with[std::size_t(y) * per_row + x / LaneLists::kLanes] = true;
    }
  return std::size_t(std::count(with.begin(), with.end(), true));
}

// Exact mode composes its pieces' opacities when it lays a buffer out, and again only in the
// blocks of a material whose transparency changed; a colour change composes nothing. Each image
// equals a fresh compositor's, on one thread and on several sharing one layout.
TEST(Compositor, TransparencyChangesComposeOnlyTheirBlocks) {
  Scene s;
  s.settings.mode = CompositeMode::kExact;
  const SuperZBuffer buffer = SuperZBuilder(s.camera, s.settings).Build(s.materials);
  const std::size_t all = 3 * 24, with_blue = BlocksWithMaterial(buffer, 1);
  ASSERT_GT(with_blue, 0u);
  ASSERT_LT(with_blue, all);
  std::vector<MaterialLook> looks = LooksOf(s.materials);
  const auto fresh = [&](const std::vector<MaterialLook>& l) {
    Compositor c;
    Image im;
    c.Composite(buffer, l, s.settings, im);
    return im;
  };
  Compositor c;
  Image im;
  EXPECT_EQ(c.Composite(buffer, looks, s.settings, im).composed_blocks, all);
  EXPECT_EQ(c.Composite(buffer, looks, s.settings, im).composed_blocks, 0u);
  looks[0].color = {0.1f, 0.7f, 0.2f};
  EXPECT_EQ(c.Composite(buffer, looks, s.settings, im).composed_blocks, 0u);
  EXPECT_EQ(im.rgba, fresh(looks).rgba);
  looks[1].transparency = 0.4;
  const CompositeStats changed = c.Composite(buffer, looks, s.settings, im);
  EXPECT_EQ(changed.composed_blocks, with_blue);
  EXPECT_THAT(changed.ToString(), HasSubstr(std::to_string(with_blue) + " blocks composed"));
  EXPECT_EQ(im.rgba, fresh(looks).rgba);

  std::vector<Compositor> workers(2);
  const PixelRect full = PixelRect::Full(24, 24);
  Image par;
  EXPECT_EQ(CompositeParallel(buffer, looks, s.settings, full, par, workers, 0).composed_blocks,
            all);
  looks[1].transparency = 0.7;
  const CompositeStats p = CompositeParallel(buffer, looks, s.settings, full, par, workers, 0);
  EXPECT_EQ(p.threads, 2);
  EXPECT_EQ(p.composed_blocks, with_blue);
  EXPECT_EQ(par.rgba, fresh(looks).rgba);
  // A worker on its own changes a copy of the layout the other one still holds.
  looks[1].transparency = 0.2;
  Image one, two;
  EXPECT_EQ(workers[0].Composite(buffer, looks, s.settings, one).composed_blocks, with_blue);
  EXPECT_EQ(one.rgba, fresh(looks).rgba);
  looks[1].transparency = 0.7;
  EXPECT_EQ(workers[1].Composite(buffer, looks, s.settings, two).composed_blocks, 0u);
  EXPECT_EQ(two.rgba, par.rgba);
}

TEST(Compositor, ZeroTransparencyEqualsCastWithoutMaterial) {
  Scene s;
  SuperZBuilder builder(s.camera, s.settings);
  const SuperZBuffer both = builder.Build(s.materials);
  std::vector<RenderMaterial> only_red = s.materials;
  only_red[1].transparency = 0.0;
  const SuperZBuffer red = builder.Build(only_red);
  EXPECT_LT(red.num_segments(), both.num_segments());
  EXPECT_TRUE(red.material_rects[1].empty());
  Compositor c;
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    RenderSettings st = s.settings;
    st.mode = mode;
    std::vector<MaterialLook> looks = LooksOf(s.materials);
    looks[1].transparency = 0.0;
    Image a, b;
    c.Composite(both, looks, st, a);
    c.Composite(red, looks, st, b);
    // Exact mode's tidy splits the red segments where hidden blue ones overlap them; the pieces
    // composite to the whole segment up to float rounding.
    EXPECT_LE(MaxDiff(a, b), mode == CompositeMode::kExact ? 3e-7 : 0.0) << ToString(mode);
  }
}

TEST(Compositor, ColourChangeEqualsRecastWithNewColour) {
  Scene s;
  SuperZBuilder builder(s.camera, s.settings);
  const SuperZBuffer buffer = builder.Build(s.materials);
  std::vector<RenderMaterial> recoloured = s.materials;
  recoloured[0].color = {0.1f, 0.3f, 0.95f};
  const SuperZBuffer recast = builder.Build(recoloured);
  Compositor c;
  Image a, b;
  c.Composite(buffer, LooksOf(recoloured), s.settings, a);
  c.Composite(recast, LooksOf(recoloured), s.settings, b);
  EXPECT_EQ(MaxDiff(a, b), 0.0);
  // And the change is visible: the old colour differs.
  Image old;
  c.Composite(buffer, LooksOf(s.materials), s.settings, old);
  EXPECT_GT(MaxDiff(a, old), 0.05);
  // Only the red ball's rectangle needs re-compositing.
  const PixelRect changed = ChangedRect(buffer, LooksOf(s.materials), LooksOf(recoloured));
  EXPECT_EQ(changed, buffer.material_rects[0]);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      if (!changed.Contains(x, y)) {
        for (int ch = 0; ch < 4; ++ch) EXPECT_EQ(a.pixel(x, y)[ch], old.pixel(x, y)[ch]);
      }
}

}  // namespace
}  // namespace superz
