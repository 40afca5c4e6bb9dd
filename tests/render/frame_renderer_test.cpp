#include "render/frame_renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

#include "geometry/check.h"
#include "geometry/mesh.h"
#include "render/compositor.h"
#include "render/gl_context.h"
#include "render/superz_builder.h"
#include "tests/render/test_volumes.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

struct Scene {
  Camera camera{[] {
    CameraSpec s;
    s.from = {0, -100, 0};
    s.at = {0, 0, 0};
    s.up = {0, 0, 1};
    s.view_width = 40;
    s.width = 80;
    s.height = 64;
    return s;
  }()};
  RenderSettings settings;
  std::vector<RenderMaterial> materials;
  SuperZBuffer buffer;

  explicit Scene(CompositeMode merge) {
    settings.merge = merge;
    materials = {
        testing::BoneMaterial(testing::BoneField({0, 0, 0}, 6, 12, 40, {-20, -20, -20}), 0.4)};
    buffer = SuperZBuilder(camera, settings, {.threads = 2}).Build(materials);
  }
};

GeometryObject Probe(double opacity) {
  GeometryObject o;
  o.name = "probe";
  o.mesh = std::make_shared<Mesh>(MakeProbeMesh());
  o.material.opacity = opacity;
  return o;
}

// The probe tip at p, the shaft tilted back towards the viewer and up.
Eigen::Isometry3d ProbePose(double x, double y, double z) {
  return Eigen::Translation3d(x, y, z) *
         Eigen::AngleAxisd(-2.0, Eigen::Vector3d(1, 0.3, 0).normalized());
}

bool BitEqual(const float* a, const float* b) { return std::memcmp(a, b, 4 * sizeof(float)) == 0; }

TEST(FrameRenderer, NoGeometryMakesNoGlContext) {
  Scene scene(CompositeMode::kExact);
  const int before = GlContext::contexts_created();
  FrameRenderer frames(scene.camera, scene.settings, scene.buffer, LooksOf(scene.materials), {});
  EXPECT_FALSE(frames.has_geometry());
  const FrameStats& first = frames.RenderFrame();
  EXPECT_EQ(first.rect, PixelRect::Full(80, 64));
  EXPECT_EQ(first.segments, scene.buffer.num_segments());
  EXPECT_EQ(frames.RenderFrame().pixels, 0u) << "nothing moved, nothing re-composited";
  EXPECT_EQ(GlContext::contexts_created(), before);
  // It is the compositor's image.
  Image expected;
  Compositor().Composite(scene.buffer, LooksOf(scene.materials), scene.settings, expected);
  EXPECT_EQ(frames.image().rgba, expected.rgba);
  // A look change re-composites only that material's rectangle.
  std::vector<MaterialLook> looks = LooksOf(scene.materials);
  looks[0].transparency = 0.5;
  frames.SetLooks(looks);
  EXPECT_EQ(frames.RenderFrame().rect, scene.buffer.material_rects[0]);
}

#ifdef SUPERZ_HAS_OSMESA
class FrameRendererMoving : public ::testing::TestWithParam<std::tuple<CompositeMode, double>> {};

TEST_P(FrameRendererMoving, DirtyRectangleFrameEqualsAFullFrame) {
  const auto [merge, opacity] = GetParam();
  Scene scene(merge);
  // A static surface model too: the probe passes over it.
  GeometryObject plate;
  plate.name = "plate";
  plate.moving = false;
  plate.mesh = std::make_shared<Mesh>(MakeSphereMesh(4, 200));
  plate.X_WB = Eigen::Translation3d(-8, -12, -6) * Eigen::Isometry3d::Identity();
  plate.material.color = {0.9f, 0.2f, 0.2f};
  plate.material.opacity = 0.7;
  const std::vector<GeometryObject> objects = {Probe(opacity), plate};
  const int before = GlContext::contexts_created();
  FrameRenderer frames(scene.camera, scene.settings, scene.buffer, LooksOf(scene.materials),
                       objects);
  EXPECT_EQ(GlContext::contexts_created(), before + 1);
  EXPECT_EQ(frames.num_moving(), 1);
  const FrameStats& first = frames.RenderFrame(ProbePose(-12, -4, -8));
  EXPECT_EQ(first.rect, PixelRect::Full(80, 64));
  EXPECT_GT(first.fragments, 0u);
  Image previous = frames.image();
  for (int step = 1; step <= 6; ++step) {
    const Eigen::Isometry3d pose = ProbePose(-12 + 4.0 * step, -4, -8 + 3.0 * step);
    const FrameStats s = frames.RenderFrame(pose);
    EXPECT_EQ(s.frame, step);
    EXPECT_LT(s.pixels, 80u * 64u / 2) << "only the probe's rectangle";
    EXPECT_EQ(s.pixels, std::size_t(s.rect.area()));
    EXPECT_GT(s.fragments, 0u);
    EXPECT_GT(s.segments, 0u);
    // Outside the dirty rectangle: bit-identical to the previous frame.
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 80; ++x)
        if (!s.rect.Contains(x, y))
          ASSERT_TRUE(BitEqual(frames.image().pixel(x, y), previous.pixel(x, y))) << x << "," << y;
    // The whole frame equals a full-frame render at this pose: no trail, nothing missing.
    FrameRenderer fresh(scene.camera, scene.settings, scene.buffer, LooksOf(scene.materials),
                        objects);
    fresh.RenderFrame(pose);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 80; ++x)
        ASSERT_TRUE(BitEqual(frames.image().pixel(x, y), fresh.image().pixel(x, y)))
            << "step " << step << " pixel " << x << "," << y;
    previous = frames.image();
  }
}

INSTANTIATE_TEST_SUITE_P(Merges, FrameRendererMoving,
                         ::testing::Combine(::testing::Values(CompositeMode::kExact,
                                                              CompositeMode::kPaper),
                                            ::testing::Values(1.0, 0.5)));

TEST(FrameRenderer, MovedProbeLeavesNoTrail) {
  Scene scene(CompositeMode::kExact);
  FrameRenderer frames(scene.camera, scene.settings, scene.buffer, LooksOf(scene.materials),
                       {Probe(1.0)});
  frames.RenderFrame(ProbePose(0, -10, 0));
  const float* at_tip = frames.image().pixel(40, 32);
  const Eigen::Vector3f probe_colour(at_tip[0], at_tip[1], at_tip[2]);
  frames.RenderFrame(ProbePose(15, -10, 12));  // far away: the old rectangle is re-merged
  Image volume;
  Compositor().Composite(scene.buffer, LooksOf(scene.materials), scene.settings, volume);
  for (int c = 0; c < 4; ++c)
    EXPECT_NEAR(frames.image().pixel(40, 32)[c], volume.pixel(40, 32)[c], 1e-5) << c;
  EXPECT_GT((probe_colour - Eigen::Vector3f(volume.pixel(40, 32))).norm(), 0.05f)
      << "the probe was visible there";
}

TEST(FrameRenderer, RejectsBadPosesAndSizes) {
  Scene scene(CompositeMode::kExact);
  FrameRenderer frames(scene.camera, scene.settings, scene.buffer, LooksOf(scene.materials),
                       {Probe(1.0)});
  EXPECT_THAT([&] { frames.RenderFrame(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("0 poses for 1 moving objects")));
  CameraSpec other = scene.camera.spec();
  other.width = 10;
  EXPECT_THAT(
      [&] { FrameRenderer f(Camera(other), scene.settings, scene.buffer, {}, {Probe(1.0)}); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("buffer is 80x64, the camera 10x64")));
}
#endif

}  // namespace
}  // namespace superz
