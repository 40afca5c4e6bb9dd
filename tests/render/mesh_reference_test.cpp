#include "superz/render/mesh_reference.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "superz/geometry/mesh.h"
#include "superz/render/rasterizer.h"
#include "superz/render/reference_renderer.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

CameraSpec Spec(int size) {
  CameraSpec s = testing::FrontSpec(40, size, size);
  s.far = 300;
  return s;
}

MeshObject Sphere(double radius, double opacity) {
  MeshObject o;
  o.name = "sphere";
  o.mesh = std::make_shared<Mesh>(MakeSphereMesh(radius, 1200));
  o.material.opacity = opacity;
  return o;
}

TEST(MeshReference, RayThroughAVertexHitsOncePerSurface) {
  // 65 px: the middle pixel's ray runs through the image centre, and through the sphere's pole
  // once the pole faces the camera, where many triangles meet.
  const Camera camera(Spec(65));
  MeshReference ref(camera, {0, 1, 0}, {Sphere(10, 0.5)});
  const Eigen::Isometry3d X_WB(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  std::vector<SurfaceHit> hits;
  ref.Hits(32, 32, std::span(&X_WB, 1), &hits);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].depth, 90.0, 1e-5);  // vertices lie on the sphere
  EXPECT_NEAR(hits[1].depth, 110.0, 1e-5);
  EXPECT_NEAR(hits[0].rgba[3], 0.5f, 1e-7);
  ref.Hits(0, 0, std::span(&X_WB, 1), &hits);
  EXPECT_TRUE(hits.empty());
}

TEST(MeshReference, SplitsASampleAtAHit) {
  // DESIGN §5 vector: α 0.5 over [20, 21] split at 20.5 gives 0.29289 a half.
  VolumeSample s;
  s.z_front = 20;
  s.z_back = 21;
  s.alpha = 0.5;
  s.color = {0.5, 0, 0};
  SurfaceHit hit;
  hit.depth = 20.5;
  hit.rgba = {0, 0.5f, 0, 0.5f};
  const Eigen::Vector4d c = CompositeSamplesAndHits(std::span(&s, 1), std::span(&hit, 1), 1.0);
  const double half = 1 - std::sqrt(0.5);
  EXPECT_NEAR(c[0], half + (1 - half) * 0.5 * half, 1e-12);  // front half, then back half
  EXPECT_NEAR(c[1], (1 - half) * 0.5, 1e-12);
  const double a = half + (1 - half) * 0.5;
  EXPECT_NEAR(c[3], a + (1 - a) * half, 1e-12);
  // A hit behind everything composites last; one at z_front goes in front.
  hit.depth = 30;
  const Eigen::Vector4d behind = CompositeSamplesAndHits(std::span(&s, 1), std::span(&hit, 1), 1);
  EXPECT_NEAR(behind[0], 0.5, 1e-12);
  EXPECT_NEAR(behind[1], 0.25, 1e-12);
  hit.depth = 20;
  const Eigen::Vector4d front = CompositeSamplesAndHits(std::span(&s, 1), std::span(&hit, 1), 1);
  EXPECT_NEAR(front[1], 0.5, 1e-12);
  EXPECT_NEAR(front[0], 0.25, 1e-12);
}

TEST(MeshReference, WithoutGeometryEqualsTheReferenceRenderer) {
  const Camera camera(Spec(24));
  RenderSettings settings;
  const std::vector<RenderMaterial> materials = {
      testing::BoneMaterial(testing::BoneField({0, 0, 0}, 6, 8, 32, {-16, -16, -16}), 0.3)};
  const std::vector<MaterialLook> looks = LooksOf(materials);
  MeshReference none(camera, settings.light_direction, {});
  for (CompositeMode mode : {CompositeMode::kExact, CompositeMode::kPaper}) {
    ReferenceRenderer reference(camera, settings, {.apply_alpha_min = true, .threads = 2});
    const Image expected = reference.Render(materials, looks, mode);
    const Image got = RenderReferenceWithGeometry(camera, settings, materials, looks, mode, none,
                                                  {}, {}, PixelRect::Full(24, 24));
    double max_err = 0, max_alpha = 0;
    for (std::size_t i = 0; i < got.rgba.size(); ++i) {
      max_err = std::max(max_err, double(std::abs(got.rgba[i] - expected.rgba[i])));
      if (i % 4 == 3) max_alpha = std::max(max_alpha, double(expected.rgba[i]));
    }
    EXPECT_LE(max_err, 1e-5) << ToString(mode);
    EXPECT_GT(max_alpha, 0.5) << "the bone is seen";
  }
}

#ifdef SUPERZ_HAS_OSMESA
TEST(MeshReference, RasterizedFragmentsMatchExactHits) {
  for (Projection projection : {Projection::kOrthographic, Projection::kPerspective}) {
    CameraSpec spec = Spec(48);
    spec.projection = projection;
    spec.near = 20;
    const Camera camera(spec);
    const Eigen::Vector3d light(-0.3, 1, -0.5);
    const std::vector<MeshObject> objects = {Sphere(9, 0.4)};
    Rasterizer raster(camera, light, objects);
    MeshReference ref(camera, light, objects);
    const Eigen::Isometry3d X_WB = Eigen::Translation3d(1, 3, -2) *
                                   Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
    FragmentLayers f;
    raster.Rasterize(std::span(&X_WB, 1), PixelRect::Full(48, 48), &f);
    std::vector<SurfaceHit> hits;
    double max_depth = 0, max_rgba = 0;
    int compared = 0;
    for (int y = 1; y < 47; ++y)
      for (int x = 1; x < 47; ++x) {
        ref.Hits(x, y, std::span(&X_WB, 1), &hits);
        // Skip the silhouette, where a neighbour ray misses: coverage may differ by a pixel.
        std::vector<SurfaceHit> n;
        bool interior = hits.size() == 2;
        for (int d = 0; d < 4 && interior; ++d) {
          ref.Hits(x + (d == 0) - (d == 1), y + (d == 2) - (d == 3), std::span(&X_WB, 1), &n);
          interior = n.size() == 2;
        }
        if (!interior) continue;
        ASSERT_GE(f.layers, 2);
        for (int l = 0; l < 2; ++l) {
          const std::size_t q = f.Index(l, x, y);
          max_depth = std::max(max_depth, std::abs(double(f.depth[q]) - hits[l].depth));
          for (int c = 0; c < 4; ++c)
            max_rgba = std::max(max_rgba, double(std::abs(f.rgba[4 * q + c] - hits[l].rgba[c])));
        }
        ++compared;
      }
    EXPECT_GT(compared, 100);
    EXPECT_LE(max_depth, 2e-3) << ToString(projection);
    EXPECT_LE(max_rgba, 2e-3) << ToString(projection);
  }
}
#endif

}  // namespace
}  // namespace superz
