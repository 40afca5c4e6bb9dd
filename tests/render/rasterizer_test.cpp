#include "superz/render/rasterizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <random>

#include "superz/base/check.h"
#include "superz/geometry/mesh.h"
#include "superz/render/camera.h"
#include "superz/render/gl_context.h"
#include "superz/render/mesh_object.h"
#include "tests/support/test_cameras.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

CameraSpec OrthoSpec() {
  CameraSpec s = testing::FrontSpec(40, 64, 48);
  s.near = 0;
  s.far = 300;
  return s;
}

CameraSpec PerspectiveSpec() {
  CameraSpec s = OrthoSpec();
  s.projection = Projection::kPerspective;
  s.fov_deg = 30;
  s.near = 10;
  s.from = {5, -90, 8};
  return s;
}

MeshObject Sphere(double radius, double opacity) {
  MeshObject o;
  o.name = "sphere";
  o.mesh = std::make_shared<Mesh>(MakeSphereMesh(radius, 1200));
  o.material.opacity = opacity;
  return o;
}

// Ray parameter range where pixel (i, j)'s centre ray is inside the analytic sphere.
std::optional<std::pair<double, double>> SphereDepths(const Camera& camera, int i, int j,
                                                      const Eigen::Vector3d& c, double r,
                                                      double* axis_distance) {
  const Ray ray = camera.PixelCentreRay(i, j);
  const Eigen::Vector3d oc = ray.origin - c;
  const double b = ray.direction.dot(oc);
  const double q = oc.squaredNorm() - b * b;  // squared distance of the ray to the centre
  *axis_distance = std::sqrt(std::max(0.0, q));
  if (q >= r * r) return std::nullopt;
  const double h = std::sqrt(r * r - q);
  return std::make_pair((-b - h) * ray.depth_per_unit_length, (-b + h) * ray.depth_per_unit_length);
}

#ifndef SUPERZ_HAS_OSMESA
TEST(Rasterizer, NotCompiledThrowsWithReason) {
  const Camera camera(OrthoSpec());
  try {
    Rasterizer r(camera, {0, 1, 0}, {});
    FAIL() << "expected NotCompiledError";
  } catch (const NotCompiledError& e) {
    EXPECT_THAT(e.what(), HasSubstr("without OSMesa"));
  }
  GTEST_SKIP() << "superz was built without OSMesa";
}
#else

TEST(Camera, GlMatricesMatchProject) {
  for (const CameraSpec& spec : {OrthoSpec(), PerspectiveSpec()}) {
    const Camera camera(spec);
    const Eigen::Matrix4d vp = camera.ProjectionMatrix() * camera.ViewMatrix();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-15, 15);
    for (int n = 0; n < 50; ++n) {
      const Eigen::Vector3d p(u(rng), u(rng) * 2, u(rng));
      const Eigen::Vector4d clip = vp * p.homogeneous();
      const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
      const double wx = 0.5 * (ndc.x() + 1) * spec.width;
      const double wy = 0.5 * (ndc.y() + 1) * spec.height;
      const Eigen::Vector3d q = camera.Project(p);
      EXPECT_NEAR(wx, q.x(), 1e-9);
      EXPECT_NEAR(spec.height - wy, q.y(), 1e-9);  // window rows count from the bottom
      EXPECT_NEAR(camera.DepthFromWindowDepth(0.5 * (ndc.z() + 1)), q.z(), 1e-6);
    }
  }
}

void ExpectSphereDepth(const CameraSpec& spec) {
  const Camera camera(spec);
  const Eigen::Vector3d c(2, 5, -1);
  const double r = 9;
  Rasterizer raster(camera, {-0.3, 1, -0.5}, {Sphere(r, 0.5)});
  EXPECT_EQ(raster.layers_needed(), 4);
  FragmentLayers f;
  const Eigen::Isometry3d X_WB{Eigen::Translation3d(c)};
  raster.Rasterize(std::span(&X_WB, 1), PixelRect::Full(spec.width, spec.height), &f);
  ASSERT_EQ(f.layers, 2) << "front and back of a sphere";
  double max_front = 0, max_back = 0;
  int checked = 0;
  for (int j = 0; j < spec.height; ++j) {
    for (int i = 0; i < spec.width; ++i) {
      double axis = 0;
      const auto depths = SphereDepths(camera, i, j, c, r, &axis);
      const float front = f.depth[f.Index(0, i, j)], back = f.depth[f.Index(1, i, j)];
      if (!depths) {
        EXPECT_EQ(front, FragmentLayers::kNone) << i << "," << j << " is outside the sphere";
        continue;
      }
      if (axis > 0.95 * r) continue;  // the polygon silhouette lies inside the circle
      ASSERT_LT(front, FragmentLayers::kNone) << i << "," << j;
      ASSERT_LT(back, FragmentLayers::kNone) << i << "," << j;
      EXPECT_NEAR(f.rgba[4 * f.Index(0, i, j) + 3], 0.5f, 1e-6);
      if (axis > 0.9 * r) continue;  // grazing: depth changes fast across the pixel
      max_front = std::max(max_front, std::abs(front - depths->first));
      max_back = std::max(max_back, std::abs(back - depths->second));
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
  EXPECT_LE(max_front, 0.5) << "half a 1 mm voxel";
  EXPECT_LE(max_back, 0.5);
  // A 1200-triangle sphere of radius 9 lies within 0.15 mm of the true one.
  EXPECT_LE(max_front, 0.15);
}

TEST(Rasterizer, SphereDepthMatchesAnalyticOrthographic) { ExpectSphereDepth(OrthoSpec()); }
TEST(Rasterizer, SphereDepthMatchesAnalyticPerspective) { ExpectSphereDepth(PerspectiveSpec()); }

TEST(Rasterizer, OpaqueIsOneLayerWithShadedColour) {
  const Camera camera(OrthoSpec());
  const Eigen::Vector3d light(0, 1, 0);  // travels along the view: the centre faces the light
  Rasterizer raster(camera, light, {Sphere(10, 1.0)});
  EXPECT_EQ(raster.layers_needed(), 1);
  FragmentLayers f;
  const Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  raster.Rasterize(std::span(&X_WB, 1), PixelRect::Full(64, 48), &f);
  EXPECT_EQ(f.layers, 1);
  // Centre pixel: normal towards the eye and the light: ambient + diffuse + specular.
  const MeshMaterial& m = raster.object(0).material;
  const Eigen::Vector4f expected =
      ShadeSurface(m, Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 1, 0), light);
  const float* c = &f.rgba[4 * f.Index(0, 32, 24)];
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(c[k], expected[k], 0.02) << k;
  EXPECT_NEAR(f.depth[f.Index(0, 32, 24)], 90.0, 0.2);
}

TEST(Rasterizer, ScissoredRectangleEqualsFullImageInside) {
  const Camera camera(PerspectiveSpec());
  Rasterizer raster(camera, {-0.3, 1, -0.5}, {Sphere(9, 0.6)});
  const Eigen::Isometry3d X_WB(Eigen::Translation3d(1, 0, 2));
  FragmentLayers full, part;
  raster.Rasterize(std::span(&X_WB, 1), PixelRect::Full(64, 48), &full);
  const PixelRect rect{20, 10, 37, 31};
  raster.Rasterize(std::span(&X_WB, 1), rect, &part);
  EXPECT_EQ(part.rect, rect);
  ASSERT_EQ(part.layers, full.layers);
  const float* storage = part.depth.data();
  for (int l = 0; l < part.layers; ++l)
    for (int y = rect.y0; y < rect.y1; ++y)
      for (int x = rect.x0; x < rect.x1; ++x) {
        ASSERT_EQ(part.depth[part.Index(l, x, y)], full.depth[full.Index(l, x, y)]);
        for (int k = 0; k < 4; ++k)
          ASSERT_EQ(part.rgba[4 * part.Index(l, x, y) + k], full.rgba[4 * full.Index(l, x, y) + k]);
      }
  // Another rectangle reuses the storage.
  raster.Rasterize(std::span(&X_WB, 1), PixelRect{0, 0, 64, 30}, &part);
  EXPECT_EQ(part.depth.data(), storage);
  // Pixels far from the sphere have no fragment even inside the rectangle.
  raster.Rasterize(std::span(&X_WB, 1), PixelRect{0, 0, 4, 4}, &part);
  EXPECT_EQ(part.fragments, 0);
  EXPECT_EQ(part.layers, 0);
}

// The frames' case: the probe's own screen rectangle (partly off the image for some poses),
// rasterized alone, equals the full image there bit for bit, and holds all of its fragments.
TEST(Rasterizer, ProbeRectangleEqualsTheFullImageAtEveryPose) {
  MeshObject probe;
  probe.name = "probe";
  probe.mesh = std::make_shared<Mesh>(MakeProbeMesh({.radius = 2.5, .length = 45.0}));
  const Eigen::AngleAxisd tilt(0.25 * M_PI, Eigen::Vector3d::UnitX());
  const Eigen::AngleAxisd side(0.4 * M_PI, Eigen::Vector3d::UnitY());
  const Eigen::Isometry3d poses[] = {
      Eigen::Translation3d(0, 0, -10) * tilt,        // inside, shaft leaving at the top
      Eigen::Translation3d(-18, 5, 0) * side,        // across the left edge
      Eigen::Translation3d(15, -20, 14) * tilt,      // near the eye, off the top right
      Eigen::Translation3d(3, 10, -2) * side * tilt  // oblique
  };
  int compared = 0;
  for (const CameraSpec& spec : {OrthoSpec(), PerspectiveSpec()}) {
    const Camera camera(spec);
    for (const double opacity : {1.0, 0.6}) {
      probe.material.opacity = opacity;
      Rasterizer raster(camera, {-0.3, 1, -0.5}, {probe});
      for (const Eigen::Isometry3d& X_WP : poses) {
        FragmentLayers full, part;
        raster.Rasterize(std::span(&X_WP, 1), PixelRect::Full(spec.width, spec.height), &full);
        const PixelRect rect = ScreenRect(camera, *probe.mesh, X_WP);
        raster.Rasterize(std::span(&X_WP, 1), rect, &part);
        ASSERT_EQ(part.rect, rect);
        EXPECT_EQ(part.layers, full.layers);
        EXPECT_EQ(part.fragments, full.fragments) << "every fragment inside the rectangle";
        for (int l = 0; l < part.layers; ++l)
          for (int y = rect.y0; y < rect.y1; ++y)
            for (int x = rect.x0; x < rect.x1; ++x) {
              ASSERT_EQ(part.depth[part.Index(l, x, y)], full.depth[full.Index(l, x, y)])
                  << l << ": " << x << "," << y;
              for (int k = 0; k < 4; ++k)
                ASSERT_EQ(part.rgba[4 * part.Index(l, x, y) + k],
                          full.rgba[4 * full.Index(l, x, y) + k]);
            }
        compared += part.fragments > 0;
      }
    }
  }
  EXPECT_EQ(compared, 16) << "every pose shows some of the probe";
}

// An opaque closed mesh drops its back faces (one layer): its nearest surface is the first layer
// of the same mesh peeled with every face.
TEST(Rasterizer, CulledOpaqueProbeIsTheFirstPeeledLayer) {
  MeshObject probe;
  probe.name = "probe";
  probe.mesh = std::make_shared<Mesh>(MakeProbeMesh({.radius = 2.5, .length = 45.0}));
  const Eigen::Isometry3d X_WP =
      Eigen::Translation3d(2, 0, -12) * Eigen::AngleAxisd(0.3 * M_PI, Eigen::Vector3d::UnitX());
  for (const CameraSpec& spec : {OrthoSpec(), PerspectiveSpec()}) {
    const Camera camera(spec);
    Rasterizer opaque(camera, {-0.3, 1, -0.5}, {probe});
    MeshObject translucent = probe;
    translucent.material.opacity = 0.5;
    Rasterizer peeled(camera, {-0.3, 1, -0.5}, {translucent});
    FragmentLayers culled, all;
    const PixelRect full = PixelRect::Full(spec.width, spec.height);
    opaque.Rasterize(std::span(&X_WP, 1), full, &culled);
    peeled.Rasterize(std::span(&X_WP, 1), full, &all);
    ASSERT_EQ(culled.layers, 1);
    ASSERT_GE(all.layers, 2);
    int differ = 0;
    for (int y = 0; y < spec.height; ++y)
      for (int x = 0; x < spec.width; ++x)
        differ += culled.depth[culled.Index(0, x, y)] != all.depth[all.Index(0, x, y)];
    EXPECT_EQ(differ, 0);
    EXPECT_GT(culled.fragments, 100);
  }
}

TEST(Rasterizer, WireframeCoversPartOfTheFilledSphere) {
  const Camera camera(OrthoSpec());
  MeshObject solid = Sphere(10, 1.0);
  solid.mesh = std::make_shared<Mesh>(MakeSphereMesh(10, 60));  // coarse: lines far apart
  MeshObject wire = solid;
  wire.material.wireframe = true;
  Rasterizer raster(camera, {0, 1, 0}, {solid});
  Rasterizer wired(camera, {0, 1, 0}, {wire});
  const Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  FragmentLayers filled, lines;
  raster.Rasterize(std::span(&X_WB, 1), PixelRect::Full(64, 48), &filled);
  wired.Rasterize(std::span(&X_WB, 1), PixelRect::Full(64, 48), &lines);
  EXPECT_GT(lines.fragments, 50);
  EXPECT_LT(lines.fragments, filled.fragments * 9 / 10);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x)
      if (lines.depth[lines.Index(0, x, y)] < FragmentLayers::kNone) {
        // Edge pixels of the silhouette lie at most one pixel outside the filled sphere.
        bool near_filled = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            near_filled |= filled.rect.Contains(x + dx, y + dy) &&
                           filled.depth[filled.Index(0, x + dx, y + dy)] < FragmentLayers::kNone;
        EXPECT_TRUE(near_filled) << x << "," << y;
      }
}

TEST(Rasterizer, SeveralObjectsOccludeByDepth) {
  const Camera camera(OrthoSpec());
  MeshObject near = Sphere(5, 1.0), far = Sphere(5, 1.0);
  far.material.color = {1, 0, 0};
  Rasterizer raster(camera, {0, 1, 0}, {near, far});
  const Eigen::Isometry3d poses[2] = {Eigen::Isometry3d(Eigen::Translation3d(0, -20, 0)),
                                      Eigen::Isometry3d(Eigen::Translation3d(0, 20, 0))};
  FragmentLayers f;
  raster.Rasterize(poses, PixelRect::Full(64, 48), &f);
  EXPECT_NEAR(f.depth[f.Index(0, 32, 24)], 75.0, 0.2);  // the nearer sphere wins
  raster.SetMaterial(0, [] {
    MeshMaterial m;
    m.opacity = 0.5;
    return m;
  }());
  raster.Rasterize(poses, PixelRect::Full(64, 48), &f);
  ASSERT_GE(f.layers, 4) << "front and back of both spheres";
  const float d[4] = {f.depth[f.Index(0, 32, 24)], f.depth[f.Index(1, 32, 24)],
                      f.depth[f.Index(2, 32, 24)], f.depth[f.Index(3, 32, 24)]};
  EXPECT_NEAR(d[0], 75.0, 0.2);
  EXPECT_NEAR(d[1], 85.0, 0.2);
  EXPECT_NEAR(d[2], 115.0, 0.3);
  EXPECT_NEAR(d[3], 125.0, 0.3);
}

TEST(Rasterizer, CountsItsContextAndRejectsBadInput) {
  const int before = GlContext::contexts_created();
  {
    Rasterizer raster(Camera(OrthoSpec()), {0, 1, 0}, {Sphere(3, 1.0)});
    EXPECT_EQ(GlContext::contexts_created(), before + 1);
    EXPECT_GE(GlContext::contexts_alive(), 1);
  }
  MeshObject bad = Sphere(3, 1.5);
  EXPECT_THAT(
      [&] {
        Rasterizer r(Camera(OrthoSpec()), {0, 1, 0}, {bad});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("opacity must be in [0, 1]; got 1.5")));
  MeshObject empty;
  empty.name = "nothing";
  EXPECT_THAT(
      [&] {
        Rasterizer r(Camera(OrthoSpec()), {0, 1, 0}, {empty});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("'nothing') has no mesh")));
}

#endif

}  // namespace
}  // namespace superz
