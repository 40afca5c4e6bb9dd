// Numerical stability of compositing on extreme inputs (issue 3): no NaN or Inf, results within
// stated tolerances of double-precision references.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "superz/render/compositor.h"
#include "superz/render/reference_renderer.h"
#include "superz/render/superz_builder.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

bool AllFinite(const Image& im) {
  for (float v : im.rgba)
    if (!std::isfinite(v)) return false;
  return true;
}

double MaxDiff(const Image& a, const Image& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
    d = std::max(d, double(std::abs(a.rgba[i] - b.rgba[i])));
  return d;
}

// One slab of homogeneous material filling x, z and y in [y0, y1] (mm) of a 16 mm cube.
RenderMaterial Slab(double y0, double y1, double opacity, Eigen::Vector3f colour) {
  return testing::Material("slab", testing::Box(17, 1.0, {-1, y0, -1}, {17, y1, 17}), colour,
                           opacity);
}

TEST(CompositorStability, LongNearOpaqueSegmentMatchesReference) {
  // 0.5 per mm over 14 mm at 0.05 mm steps: α per step is small but the run's opacity rounds to
  // 1 in float after ~25 opacity units; τ (additive) keeps the information.
  std::vector<RenderMaterial> mats = {Slab(1, 15, 0.5, {1, 0.5f, 0.25f}),
                                      Slab(2, 14, 0.99, {0.1f, 0.9f, 0.1f})};
  mats[1].field = testing::Box(17, 1.0, {6, 2, 6}, {10, 14, 10});
  const Camera camera = testing::CubeCamera(16.0, 8);
  RenderSettings st;
  st.step = 0.05;
  st.early_termination = 1.0;
  st.delta = 1.0;
  const SuperZBuffer b = SuperZBuilder(camera, st).Build(mats);
  Compositor c;
  ReferenceRenderer ref(camera, st);
  for (double t : {0.0, 1e-4, 0.02, 0.5, 1.0}) {
    std::vector<MaterialLook> looks = LooksOf(mats);
    looks[0].transparency = t;
    looks[1].transparency = 1.0 - t;
    for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
      RenderSettings s2 = st;
      s2.mode = mode;
      Image im;
      c.Composite(b, looks, s2, im);
      ASSERT_TRUE(AllFinite(im)) << "t " << t;
      if (mode == CompositeMode::kExact) {
        const Image r = ref.Render(mats, looks, mode);
        double da = 0;
        for (std::size_t i = 3; i < im.rgba.size(); i += 4)
          da = std::max(da, double(std::abs(im.rgba[i] - r.rgba[i])));
        EXPECT_LT(da, 1e-5) << "t " << t;
      }
    }
  }
}

TEST(CompositorStability, AlphaJustAboveAlphaMinMatchesReference) {
  RenderSettings st;
  st.step = 1.0;
  st.alpha_min = 0.005;
  st.delta = 0.0;
  st.early_termination = 1.0;
  std::vector<RenderMaterial> mats = {Slab(2, 14, 0.0050001, {1, 1, 1})};
  const Camera camera = testing::CubeCamera(16.0, 4);
  const SuperZBuffer b = SuperZBuilder(camera, st).Build(mats);
  EXPECT_GT(b.num_segments(), 0u);
  Compositor c;
  Image im;
  c.Composite(b, LooksOf(mats), st, im);
  const Image r = ReferenceRenderer(camera, st).Render(mats);
  EXPECT_TRUE(AllFinite(im));
  EXPECT_LT(MaxDiff(im, r), 1e-6);
}

TEST(CompositorStability, ThinLongAndCoincidentSegments) {
  PixelScratch scratch;
  // A very thin segment (1e-3 mm) inside a very long one (1e4 mm) with a fragment beside it.
  const double tau_long = -std::log1p(-0.5);
  std::vector<LookedSegment> segs = {{0.0f, 1e4f, tau_long, 1, 0, 0},
                                     {5000.0f, 5000.001f, 2.0, 0, 1, 0}};
  const PixelRgba p = CompositeExactPixel(segs, {}, 1.0, scratch);
  ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.a));
  const double expect_a = 1 - 0.5 * std::exp(-2.0);
  EXPECT_NEAR(p.a, expect_a, 1e-6);
  // The thin one sits halfway: seen through √.5 of the long one.
  EXPECT_NEAR(p.g, std::sqrt(0.5) * (1 - std::exp(-2.0)), 1e-4);
  // 1000 coincident segments of α = 0.001: α = 1 − 0.999^1000, colour the mean.
  std::vector<LookedSegment> many(1000);
  for (int i = 0; i < 1000; ++i)
    many[i] = {3.0f, 4.0f, -std::log1p(-0.001), float(i % 2), 0, float(1 - i % 2)};
  const PixelRgba q = CompositeExactPixel(many, {}, 1.0, scratch);
  const double a = 1 - std::pow(0.999, 1000);
  EXPECT_NEAR(q.a, a, 1e-9);
  EXPECT_NEAR(q.r, 0.5 * a, 1e-6);
  EXPECT_NEAR(q.b, 0.5 * a, 1e-6);
}

TEST(CompositorStability, NearOpaqueSplitKeepsTheRemainder) {
  // 0.5 per unit over 50 units: α = 1 − 2^-50 (1 in float). A fragment at 25 must still show
  // through with weight 2^-25 ≈ 3e-8, which float opacity arithmetic would lose entirely.
  PixelScratch scratch;
  std::vector<LookedSegment> segs = {{0.0f, 50.0f, 50 * std::log(2.0), 1, 0, 0}};
  std::vector<Fragment> frag = {{25.0f, 0, 0, 1, 1}};
  const PixelRgba p = CompositeExactPixel(segs, frag, 1.0, scratch);
  EXPECT_NEAR(p.b / std::pow(2.0, -25), 1.0, 1e-6);
  EXPECT_NEAR(p.r, 1 - std::pow(2.0, -25), 1e-12);
  EXPECT_DOUBLE_EQ(p.a, 1.0);
}

TEST(CompositorStability, FullyOpaqueInfiniteDepthSegments) {
  PixelScratch scratch;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<LookedSegment> segs = {
      {1, 3, inf, 1, 0, 0}, {2, 4, inf, 0, 1, 0}, {0, 5, 0.1, 0, 0, 1}};
  std::vector<Fragment> frag = {{2.5f, 0.3f, 0.3f, 0.3f, 0.3f}};
  const PixelRgba p = CompositeExactPixel(segs, frag, 1.0, scratch);
  ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b));
  EXPECT_DOUBLE_EQ(p.a, 1.0);
  // [0,1] of the blue haze, then [1,2] fully opaque red: blue 1 − e^-0.02, red the rest.
  const double blue = 1 - std::exp(-0.1 / 5);
  EXPECT_NEAR(p.b, blue, 1e-9);
  EXPECT_NEAR(p.r, 1 - blue, 1e-9);
  EXPECT_NEAR(p.g, 0.0, 1e-12);
}

TEST(CompositorStability, TransparencyZeroAndOneExactly) {
  std::vector<RenderMaterial> mats = testing::TwoBalls();
  const Camera camera = testing::CubeCamera(24.0, 12);
  RenderSettings st;
  const SuperZBuffer b = SuperZBuilder(camera, st).Build(mats);
  Compositor c;
  std::vector<MaterialLook> looks = LooksOf(mats);
  looks[0].transparency = 0.0;
  looks[1].transparency = 0.0;
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    st.mode = mode;
    Image im;
    c.Composite(b, looks, st, im);
    for (float v : im.rgba) EXPECT_EQ(v, 0.0f);
  }
  // t = 1 in exact mode equals paper mode when no segments overlap (one material).
  looks = LooksOf(mats);
  looks[1].transparency = 0.0;
  Image e, p;
  st.mode = CompositeMode::kExact;
  c.Composite(b, looks, st, e);
  st.mode = CompositeMode::kPaper;
  c.Composite(b, looks, st, p);
  EXPECT_LT(MaxDiff(e, p), 1e-7);
  EXPECT_GT(*std::max_element(e.rgba.begin(), e.rgba.end()), 0.1f);
}

}  // namespace
}  // namespace superz
