#include "superz/render/classification.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "superz/base/check.h"
#include "superz/render/compositor.h"
#include "superz/render/reference_renderer.h"
#include "superz/render/superz_builder.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

TEST(Classification, StepCorrectionIsPowerOfStep) {
  EXPECT_NEAR(StepCorrectedAlpha(0.5, 2.0), 0.75, 1e-15);
  EXPECT_NEAR(StepCorrectedAlpha(0.2, 0.5), 1 - std::sqrt(0.8), 1e-15);
  EXPECT_EQ(StepCorrectedAlpha(1.0, 0.1), 1.0);
  EXPECT_EQ(StepCorrectedAlpha(0.0, 3.0), 0.0);
  EXPECT_NEAR(StepCorrectedAlpha(1e-12, 0.5), 0.5e-12, 1e-24);
}

TEST(Classification, LabelOpacityScalesWithOccupancyAndStep) {
  RenderMaterial m =
      testing::Material("m", testing::Ball(24, 1.0, {12, 12, 12}, 6), {1, 1, 1}, 0.4);
  RenderSettings st;
  st.step = 0.25;
  const MaterialClassifier c(m, st);
  EXPECT_NEAR(c.Alpha({12, 12, 12}), 1 - std::pow(0.6, 0.25), 1e-6);
  // Half occupancy at the surface: α₀ = 0.2.
  EXPECT_NEAR(c.Alpha({18, 12, 12}), 1 - std::pow(0.8, 0.25), 1e-6);
  EXPECT_EQ(c.Alpha({1, 1, 1}), 0.0);
  EXPECT_TRUE(c.bounds().contains(Eigen::Vector3d(12, 12, 19)));
  EXPECT_FALSE(c.bounds().contains(Eigen::Vector3d(12, 12, 21)));
}

TEST(Classification, PhongFromOccupancyGradient) {
  RenderMaterial m =
      testing::Material("m", testing::Ball(24, 1.0, {12, 12, 12}, 6), {1, 1, 1}, 0.4);
  m.shading = {0.1, 0.6, 0.5, 10.0};
  RenderSettings st;
  st.light_direction = {0, 1, 0};  // travels along +y: lights the surface facing −y
  const MaterialClassifier c(m, st);
  const Eigen::Vector3d view(0, 1, 0);
  SampleClass lit, dark, inside;
  c.Shade({12, 6, 12}, view, lit);  // normal −y, towards light and eye
  c.Shade({12, 18, 12}, view, dark);
  c.Shade({12, 12, 12}, view, inside);
  EXPECT_NEAR(lit.diffuse, 0.1 + 0.6, 1e-3);
  EXPECT_NEAR(lit.specular, 0.5, 1e-3);
  EXPECT_NEAR(dark.diffuse, 0.1, 1e-9);
  EXPECT_EQ(dark.specular, 0.0);
  EXPECT_EQ(inside.diffuse, 0.1);  // uniform interior: no gradient, ambient only
  // Side: normal +x, light along +y: n·l = 0.
  SampleClass side;
  c.Shade({18, 12, 12}, view, side);
  EXPECT_NEAR(side.diffuse, 0.1, 2e-2);
}

TEST(Classification, TransferFunctionOverScalarVolume) {
  // Intensity 100 inside a ball of radius 6, 0 outside; the TF maps 50..100 to 0..0.6 per mm.
  auto ball = testing::Ball(24, 1.0, {12, 12, 12}, 6);
  for (float& v : ball->mutable_values()) v *= 100.0f;
  RenderMaterial m = testing::Material("tf", ball, {0.2f, 0.9f, 0.4f}, 1.0);
  m.transfer.points = {{50.0f, 0.0f}, {100.0f, 0.6f}};
  RenderSettings st;
  st.step = 0.5;
  const MaterialClassifier c(m, st);
  EXPECT_NEAR(c.Alpha({12, 12, 12}), 1 - std::pow(0.4, 0.5), 1e-6);
  EXPECT_NEAR(c.Alpha({18, 12, 12}), 0.0, 1e-6);  // intensity 50 at the surface
  // Cast and composite equal the reference at δ = 0 for a TF material too.
  const Camera camera = testing::CubeCamera(24.0, 12);
  st.delta = 0;
  st.early_termination = 1;
  std::vector<RenderMaterial> mats = {m};
  const SuperZBuffer b = SuperZBuilder(camera, st).Build(mats);
  ASSERT_GT(b.num_segments(), 0u);
  Compositor comp;
  Image im;
  comp.Composite(b, LooksOf(mats), st, im);
  const Image ref = ReferenceRenderer(camera, st).Render(mats);
  for (std::size_t i = 0; i < im.rgba.size(); ++i) EXPECT_NEAR(im.rgba[i], ref.rgba[i], 1e-5);
}

TEST(Classification, RejectsMissingField) {
  RenderMaterial m;
  m.name = "empty";
  try {
    MaterialClassifier c(m, RenderSettings());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("empty"));
  }
}

TEST(Classification, SpecularIsPhongsPowerForWholeAndFractionalShininess) {
  // A linear ramp along x: the normal is −x everywhere, so n·h follows the half vector alone.
  const auto field = testing::Sampled(testing::Cube(8, 1.0, {0, 0, 0}),
                                      [](const Eigen::Vector3d& p) { return 0.1 * p.x(); });
  for (const double shininess : {20.0, 7.5, 1.0, 0.0, 64.0}) {
    RenderMaterial m = testing::Material("ramp", field, {1, 1, 1}, 0.5);
    m.shading.shininess = shininess;
    RenderSettings st;
    st.light_direction = Eigen::Vector3d(0.6, -0.8, 0.0);  // a highlight near the normal
    const MaterialClassifier cls(m, st);
    for (const Eigen::Vector3d& dir :
         {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.3, 0.9, 0.1).normalized()}) {
      SampleClass s;
      cls.Shade({3.3, 4.1, 2.7}, dir, s);
      const Eigen::Vector3d n(-1, 0, 0), h = (-st.light_direction - dir).normalized();
      const double expected = m.shading.specular * std::pow(std::max(0.0, n.dot(h)), shininess);
      ASSERT_GT(expected, 1e-6);  // a highlight to compare
      EXPECT_NEAR(s.specular, expected, 1e-12 + 1e-12 * expected) << shininess;
    }
  }
}

}  // namespace
}  // namespace superz
