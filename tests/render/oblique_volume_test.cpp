// An oblique (turned) label volume, written as an LPS NRRD and read through superz's reader,
// renders where its analytic box lies in the RAS world: the lists' silhouette and front depth, and
// the reference renderer's silhouette, against the box's own formula.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "superz/geometry/volume_io.h"
#include "superz/render/compositor.h"
#include "superz/render/reference_renderer.h"
#include "superz/render/superz_builder.h"
#include "tests/support/analytic_volumes.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

constexpr double kTurn = M_PI / 6;  // 30° about the superior axis
constexpr int kN = 24, kDepth = 8;  // voxels along i, j and k; 1 mm each
// Label 1 fills voxels i 4..19, j 8..15, k 2..5: its 0.5-isosurface is the index box below.
constexpr double kI0 = 3.5, kI1 = 19.5, kJ0 = 7.5, kJ1 = 15.5, kTop = 5.5;
const Eigen::Vector3d kOriginLps(5.0, -7.0, 0.0);

std::filesystem::path WriteObliqueNrrd(const std::filesystem::path& dir) {
  std::string data(std::size_t(kN) * kN * kDepth, '\0');
  for (int k = 2; k <= 5; ++k)
    for (int j = 8; j <= 15; ++j)
      for (int i = 4; i <= 19; ++i) data[(std::size_t(k) * kN + j) * kN + i] = 1;
  char header[512];
  std::snprintf(header, sizeof header,
                "NRRD0004\ntype: uchar\ndimension: 3\nsizes: %d %d %d\n"
                "space: left-posterior-superior\nspace directions: (%.17g,%.17g,0) "
                "(%.17g,%.17g,0) (0,0,1)\nspace origin: (%g,%g,%g)\nencoding: raw\n\n",
                kN, kN, kDepth, std::cos(kTurn), std::sin(kTurn), -std::sin(kTurn), std::cos(kTurn),
                kOriginLps.x(), kOriginLps.y(), kOriginLps.z());
  const std::filesystem::path path = dir / "oblique.nrrd";
  testing::WriteBytes(path, std::string(header) + data);
  return path;
}

/** Index coordinates (i, j) of a RAS world point, by hand: RAS → LPS negates x and y, then the
 * LPS offset from the origin along the file's two turned axes. */
Eigen::Vector2d BoxCoordinates(const Eigen::Vector3d& p_ras) {
  const Eigen::Vector3d u = Eigen::Vector3d(-p_ras.x(), -p_ras.y(), p_ras.z()) - kOriginLps;
  const double c = std::cos(kTurn), s = std::sin(kTurn);
  return {u.x() * c + u.y() * s, -u.x() * s + u.y() * c};
}

/** +1 well inside the box's outline seen from above, −1 well outside, 0 near its edge. */
int Side(const Eigen::Vector3d& p_ras, double margin) {
  const Eigen::Vector2d q = BoxCoordinates(p_ras);
  if (q.x() > kI0 + margin && q.x() < kI1 - margin && q.y() > kJ0 + margin && q.y() < kJ1 - margin)
    return 1;
  if (q.x() < kI0 - margin || q.x() > kI1 + margin || q.y() < kJ0 - margin || q.y() > kJ1 + margin)
    return -1;
  return 0;
}

TEST(ObliqueVolume, ListsAndReferenceShowTheTurnedBoxWhereItLiesInRas) {
  testing::TempDir dir;
  const LabelVolume labels = LoadLabelVolume(WriteObliqueNrrd(dir.path()));
  ASSERT_FALSE(labels.geometry().axis_aligned());
  const std::vector<RenderMaterial> materials = {testing::Material(
      "box", std::make_shared<ScalarVolume>(LabelIndicator(labels, 1)), {1, 1, 1}, 0.5)};
  // From above (superior), looking down −z at the box's centre, computed by hand in LPS.
  const double c = std::cos(kTurn), s = std::sin(kTurn);
  const Eigen::Vector3d centre_lps =
      kOriginLps + 11.5 * Eigen::Vector3d(c, s, 0) + 11.5 * Eigen::Vector3d(-s, c, 0);
  const Eigen::Vector3d centre(-centre_lps.x(), -centre_lps.y(), 3.5);
  CameraSpec spec;
  spec.from = centre + Eigen::Vector3d(0, 0, 50);
  spec.at = centre;
  spec.up = Eigen::Vector3d(0, 1, 0);
  spec.view_width = 40.0;
  spec.width = spec.height = 80;
  spec.far = 200.0;
  const Camera camera(spec);
  RenderSettings settings;
  settings.step = 0.25;
  const SuperZBuffer buffer = SuperZBuilder(camera, settings).Build(materials);
  Image image;
  Compositor().Composite(buffer, LooksOf(materials), settings, image);
  const Image reference = ReferenceRenderer(camera, settings).Render(materials);

  // 4 mm of opacity 0.5 per mm, 0.25 mm steps.
  const double full = 1.0 - std::pow(0.5, 4.0);
  int inside = 0, outside = 0;
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      const Ray ray = camera.PixelCentreRay(x, y);
      const int side = Side(ray.origin, 1.0);
      if (side == 0) continue;
      const std::size_t p = std::size_t(y) * spec.width + x;
      if (side > 0) {
        ++inside;
        EXPECT_NEAR(image.pixel(x, y)[3], full, 0.02) << x << "," << y;
        EXPECT_NEAR(reference.pixel(x, y)[3], full, 0.02) << x << "," << y;
        // The first segment starts where the top face's occupancy ramp begins: above z = 5.5
        // (occupancy 1/2) and below z = 6 (occupancy 0), a step's rounding either way.
        ASSERT_LT(buffer.offset[p], buffer.offset[p + 1]) << x << "," << y;
        const double z_front = buffer.z_front[buffer.offset[p]];
        const double depth_of = 50.0 + 3.5 - spec.near;  // depth of z = 0
        EXPECT_GE(z_front, depth_of - 6.0 - settings.step - 1e-3) << x << "," << y;
        EXPECT_LE(z_front, depth_of - kTop + 1e-3) << x << "," << y;
      } else {
        ++outside;
        EXPECT_EQ(image.pixel(x, y)[3], 0.0f) << x << "," << y;
        EXPECT_EQ(reference.pixel(x, y)[3], 0.0f) << x << "," << y;
      }
    }
  // 14 x 6 mm well inside, at 0.5 mm pixels; most of the 40 mm square is outside.
  EXPECT_GT(inside, 250);
  EXPECT_GT(outside, 3000);
}

}  // namespace
}  // namespace superz
