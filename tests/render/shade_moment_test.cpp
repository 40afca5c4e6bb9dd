#include "superz/render/shade_moment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "superz/render/compositor.h"
#include "superz/render/reference_renderer.h"
#include "superz/render/superz_builder.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

TEST(ShadeMoment, WeightsPickTheStoredTransparenciesAndVanishAtOne) {
  EXPECT_TRUE(MomentWeightsAt(1.0).none());
  for (std::size_t j = 0; j < kMomentTransparencies.size(); ++j) {
    const MomentWeights w = MomentWeightsAt(kMomentTransparencies[j]);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(w.w[i], i == j ? 1.0 : 0.0, 1e-12) << j;
  }
  // Below 1/10 the weights of 1/10; and a cubic reproduces a cubic in log2(1/t).
  const MomentWeights tenth = MomentWeightsAt(0.1), tiny = MomentWeightsAt(1e-6);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(tiny.w[i], tenth.w[i]);
  const auto cubic = [](double L) { return 0.3 - 0.2 * L + 0.05 * L * L * L; };
  for (double t : {0.9, 0.6, 0.3, 0.15, 0.1}) {
    const MomentWeights w = MomentWeightsAt(t);
    double k = cubic(0);
    for (std::size_t j = 0; j < 3; ++j) k += w.w[j] * (cubic(double(j + 1)) - cubic(0));
    EXPECT_NEAR(k, cubic(-std::log2(t)), 1e-12) << t;
  }
}

TEST(ShadeMoment, FixedPointRoundsSaturatesAndRefusesNaN) {
  EXPECT_EQ(ShadeMoment::Decode(ShadeMoment::Encode(0.25)), 0.25);
  EXPECT_NEAR(ShadeMoment::Decode(ShadeMoment::Encode(-0.123456)), -0.123456,
              ShadeMoment::kStep / 2);
  EXPECT_EQ(ShadeMoment::Encode(100.0), 32767);
  EXPECT_EQ(ShadeMoment::Encode(-100.0), -32767);
  EXPECT_EQ(ShadeMoment::Encode(std::nan("")), 0);
}

double MeanColourError(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
    if (i % 4 != 3) sum += std::abs(a.rgba[i] - b.rgba[i]);
  return sum / (3.0 * double(a.width) * a.height);
}

double MaxAlphaError(const Image& a, const Image& b) {
  double worst = 0;
  for (std::size_t i = 3; i < a.rgba.size(); i += 4)
    worst = std::max(worst, double(std::abs(a.rgba[i] - b.rgba[i])));
  return worst;
}

// Against the sample-by-sample reference, which applies t to every sample's opacity: a soft ball
// and a box with a shaded surface over an ambient interior, one segment a pixel (δ = 1), apart
// (the tidy of overlapping segments has an error of its own, at t = 1 too), no early
// termination, so that every difference is the segment colour's.
TEST(ShadeMoment, ExactModeColourFollowsTheReferenceAtEveryTransparency) {
  const Camera camera = testing::CubeCamera(24.0, 32);
  const std::vector<RenderMaterial> materials = {
      testing::Material("ball", testing::Ball(24, 1.0, {15, 12, 12}, 6.0, 2.0), {0.9f, 0.6f, 0.3f},
                        0.5),
      testing::Material("box", testing::Box(24, 1.0, {1, 3, 3}, {5, 20, 20}), {0.3f, 0.5f, 0.9f},
                        0.2)};
  RenderSettings settings;
  settings.early_termination = 1.0;
  settings.delta = 1.0;
  RenderSettings plain = settings;
  plain.color_moment = false;
  const SuperZBuffer with = SuperZBuilder(camera, settings).Build(materials);
  const SuperZBuffer without = SuperZBuilder(camera, plain).Build(materials);
  ASSERT_TRUE(with.shade_moments);
  ASSERT_FALSE(without.shade_moments);
  EXPECT_EQ(with.bytes() - without.bytes(), with.num_segments() * sizeof(ShadeMoment));
  ReferenceRenderer ref(camera, settings);
  Compositor fast, stored_only;
  for (double t : {1.0, 0.8, 0.5, 0.4, 0.25, 0.2, 0.125, 0.1, 0.05}) {
    std::vector<MaterialLook> looks = LooksOf(materials);
    for (MaterialLook& l : looks) l.transparency = t;
    Image im, old;
    fast.Composite(with, looks, settings, im);
    stored_only.Composite(without, looks, settings, old);
    const Image r = ref.Render(materials, looks, CompositeMode::kExact);
    const double error = MeanColourError(im, r), before = MeanColourError(old, r);
    EXPECT_LT(MaxAlphaError(im, r), 1e-4) << "t " << t;  // the moment leaves opacity alone
    if (t == 1.0) {
      EXPECT_EQ(im.rgba, old.rgba);  // the colour at t = 1 bit for bit
      continue;
    }
    // At the stored transparencies only the fixed point's rounding remains.
    const bool stored = t == 0.5 || t == 0.25 || t == 0.125;
    EXPECT_LT(error, stored ? 5e-5 : 8e-4) << "t " << t;
    EXPECT_GT(before, 2e-3) << "t " << t;  // what the bounds above catch
    EXPECT_LT(error, 0.25 * before) << "t " << t;
  }
}

// A sub-object update casts the moments too: the buffer then equals a fresh build's.
TEST(ShadeMoment, SubObjectUpdateKeepsTheMoments) {
  const Camera camera = testing::CubeCamera(24.0, 24);
  std::vector<RenderMaterial> materials = testing::TwoBalls();
  RenderSettings settings;
  SuperZBuilder builder(camera, settings);
  SuperZBuffer buffer = builder.Build(materials);
  materials[1].field = testing::Ball(24, 1.0, {13, 11, 12}, 5.0);
  builder.Update(buffer, materials, 1);
  const SuperZBuffer fresh = builder.Build(materials);
  ASSERT_EQ(buffer.num_segments(), fresh.num_segments());
  ASSERT_EQ(buffer.moment.size(), fresh.moment.size());
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < fresh.num_segments(); ++i) {
    EXPECT_EQ(buffer.moment[i], fresh.moment[i]) << i;
    nonzero += !(fresh.moment[i] == ShadeMoment{});
  }
  EXPECT_GT(nonzero, fresh.num_segments() / 4);  // the moments are not all empty
}

// A layout's colours follow its transparency changes, as a layout made afresh at them.
TEST(ShadeMoment, CachedLayoutRecomposesColoursOnATransparencyChange) {
  const Camera camera = testing::CubeCamera(24.0, 24);
  const std::vector<RenderMaterial> materials = testing::TwoBalls();
  RenderSettings settings;
  const SuperZBuffer buffer = SuperZBuilder(camera, settings).Build(materials);
  Compositor cached;
  std::vector<MaterialLook> looks = LooksOf(materials);
  Image im;
  cached.Composite(buffer, looks, settings, im);
  for (double t : {0.3, 0.7, 0.15}) {
    looks[0].transparency = t;
    Image fresh_image;
    cached.Composite(buffer, looks, settings, im);
    Compositor().Composite(buffer, looks, settings, fresh_image);
    EXPECT_EQ(im.rgba, fresh_image.rgba) << "t " << t;
  }
}

}  // namespace
}  // namespace superz
