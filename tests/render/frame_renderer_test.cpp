#include "superz/render/frame_renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>

#include "superz/base/check.h"
#include "superz/geometry/mesh.h"
#include "superz/geometry/surface_extraction.h"
#include "superz/render/compositor.h"
#include "superz/render/gl_context.h"
#include "superz/render/mesh_reference.h"
#include "superz/render/superz_builder.h"
#include "tests/allocation_counter.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

struct Scene {
  Camera camera{testing::FrontSpec(40, 80, 64)};
  RenderSettings settings;
  std::vector<RenderMaterial> materials;
  SuperZBuffer buffer;

  explicit Scene(MergeMethod merge) {
    settings.merge = merge;
    materials = {
        testing::BoneMaterial(testing::BoneField({0, 0, 0}, 6, 12, 40, {-20, -20, -20}), 0.4)};
    buffer = SuperZBuilder(camera, settings, {.threads = 2}).Build(materials);
  }
};

MeshObject Probe(double opacity) {
  MeshObject o;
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
  Scene scene(MergeMethod::kExact);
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

#ifndef SUPERZ_HAS_OSMESA
TEST(FrameRenderer, GeometryWithoutOsmesaFailsClearly) {
  Scene scene(MergeMethod::kExact);
  EXPECT_THAT(
      [&] {
        FrameRenderer f(scene.camera, scene.settings, scene.buffer, LooksOf(scene.materials),
                        {Probe(1.0)});
      },
      ::testing::ThrowsMessage<NotCompiledError>(HasSubstr("without OSMesa")));
}
#else
class FrameRendererMoving : public ::testing::TestWithParam<std::tuple<MergeMethod, double> > {};

TEST_P(FrameRendererMoving, DirtyRectangleFrameEqualsAFullFrame) {
  const auto [merge, opacity] = GetParam();
  Scene scene(merge);
  // A static surface model too: the probe passes over it.
  MeshObject plate;
  plate.name = "plate";
  plate.moving = false;
  plate.mesh = std::make_shared<Mesh>(MakeSphereMesh(4, 200));
  plate.X_WB = Eigen::Translation3d(-8, -12, -6) * Eigen::Isometry3d::Identity();
  plate.material.color = {0.9f, 0.2f, 0.2f};
  plate.material.opacity = 0.7;
  const std::vector<MeshObject> objects = {Probe(opacity), plate};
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
      for (int x = 0; x < 80; ++x) {
        if (!s.rect.Contains(x, y)) {
          ASSERT_TRUE(BitEqual(frames.image().pixel(x, y), previous.pixel(x, y))) << x << "," << y;
        }
      }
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
                         ::testing::Combine(::testing::Values(MergeMethod::kExact,
                                                              MergeMethod::kPaper),
                                            ::testing::Values(1.0, 0.5)));

TEST(FrameRenderer, MovedProbeLeavesNoTrail) {
  Scene scene(MergeMethod::kExact);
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

TEST(FrameRenderer, FramesAfterTheFirstAllocateNothing) {
  Scene scene(MergeMethod::kExact);
  for (MergeMethod merge : {MergeMethod::kExact, MergeMethod::kPaper}) {
    scene.settings.merge = merge;
    const long at_start = superz::testing::Allocations();
    FrameRenderer frames(scene.camera, scene.settings, scene.buffer, LooksOf(scene.materials),
                         {Probe(0.5)});
    EXPECT_GT(superz::testing::Allocations(), at_start) << "the counter counts";
    frames.RenderFrame(ProbePose(-10, -5, -5));
    frames.RenderFrame(ProbePose(-9, -5, -5));
    const long before = superz::testing::Allocations();
    for (int f = 0; f < 20; ++f) frames.RenderFrame(ProbePose(-8 + f, -5, -5 + 0.5 * f));
    EXPECT_EQ(superz::testing::Allocations() - before, 0) << ToString(merge);
  }
}

// The paper's Fig. 17e/f: a label replaced by its surface model, semi-transparent over a bone.
TEST(FrameRenderer, LabelReplacedBySurfaceModelMatchesTheReference) {
  Scene scene(MergeMethod::kExact);
  GridGeometry g;
  g.dims = Eigen::Vector3i::Constant(40);
  g.origin = Eigen::Vector3d::Constant(-19.5);
  std::vector<std::uint16_t> labels(g.num_voxels(), 0);
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i)
        if (g.VoxelCentre(i, j, k).norm() <= 14.0) labels[g.Index(i, j, k)] = 6;
  const LabelVolume skin(g, std::move(labels), 8);
  SurfaceOptions options;
  options.target_triangles = 3000;
  MeshObject surface;
  surface.name = "skin";
  surface.moving = false;
  surface.mesh = std::make_shared<Mesh>(ExtractLabelSurface(skin, 6, options));
  surface.material.color = {0.9f, 0.7f, 0.6f};
  surface.material.opacity = 0.4;
  EXPECT_LE(surface.mesh->num_triangles(), 3000u);
  FrameRenderer frames(scene.camera, scene.settings, scene.buffer, LooksOf(scene.materials),
                       {surface});
  EXPECT_EQ(frames.num_moving(), 0);
  const FrameStats& s = frames.RenderFrame();
  EXPECT_EQ(s.layers, 2) << "front and back of the closed skin";
  const MeshReference meshes(scene.camera, scene.settings.light_direction, {surface});
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  const Image reference = RenderReferenceWithGeometry(
      scene.camera, scene.settings, scene.materials, LooksOf(scene.materials), scene.settings.mode,
      meshes, std::span(&identity, 1), {.apply_alpha_min = true, .threads = 2},
      PixelRect::Full(80, 64));
  double sum = 0;
  for (std::size_t i = 0; i < reference.rgba.size(); ++i)
    sum += std::abs(double(frames.image().rgba[i]) - reference.rgba[i]);
  EXPECT_LE(sum / double(reference.rgba.size()), 1e-3);
  // The skin shows in front of the bone: the centre is tinted by it.
  Image volume;
  Compositor().Composite(scene.buffer, LooksOf(scene.materials), scene.settings, volume);
  EXPECT_GT(std::abs(frames.image().pixel(40, 32)[0] - volume.pixel(40, 32)[0]), 0.02);
  // Nothing moves: later frames touch no pixel.
  EXPECT_EQ(frames.RenderFrame().pixels, 0u);
}

TEST(FrameRenderer, RejectsBadPosesAndSizes) {
  Scene scene(MergeMethod::kExact);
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
