#include "superz/geometry/surface_extraction.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "superz/base/check.h"

namespace superz {
namespace {

using ::testing::HasSubstr;

// A ball of label 3 (radius r voxels, centre c) in an n³ grid of 0.8 mm voxels.
LabelVolume Ball(int n, double r, const Eigen::Vector3d& c) {
  GridGeometry g;
  g.dims = Eigen::Vector3i::Constant(n);
  g.spacing = Eigen::Vector3d::Constant(0.8);
  g.origin = {10, -5, 2};
  std::vector<std::uint16_t> labels(g.num_voxels(), 0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if ((Eigen::Vector3d(i, j, k) - c).norm() <= r) labels[g.Index(i, j, k)] = 3;
  return LabelVolume(g, std::move(labels), 8);
}

// Each undirected edge in exactly two triangles, once in each direction: closed, manifold at the
// edges and consistently oriented.
bool ClosedAndOriented(const Mesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& t : mesh.triangles())
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto twin = directed.find({edge.second, edge.first});
    if (twin == directed.end() || twin->second != 1) return false;
  }
  return !directed.empty();
}

// Signed volume by the divergence theorem: positive when triangles face outwards.
double SignedVolume(const Mesh& mesh) {
  double v = 0;
  for (const Eigen::Vector3i& t : mesh.triangles()) {
    const Eigen::Vector3d a = mesh.positions()[t.x()].cast<double>();
    const Eigen::Vector3d b = mesh.positions()[t.y()].cast<double>();
    const Eigen::Vector3d c = mesh.positions()[t.z()].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

TEST(SurfaceExtraction, LabelBallIsAClosedOutwardSphere) {
  const Eigen::Vector3d c(12.3, 11.6, 12.9);
  const double r = 8;  // voxels
  const LabelVolume volume = Ball(26, r, c);
  const Mesh mesh = ExtractLabelSurface(volume, 3);
  EXPECT_GT(mesh.num_triangles(), 1000u);
  EXPECT_TRUE(ClosedAndOriented(mesh));
  const Eigen::Vector3d centre_W = volume.geometry().origin + 0.8 * c;
  const double r_mm = 0.8 * r;
  double worst = 0;
  for (const Eigen::Vector3f& p : mesh.positions())
    worst = std::max(worst, std::abs((p.cast<double>() - centre_W).norm() - r_mm));
  EXPECT_LE(worst, 0.8) << "within a voxel of the sphere";
  const double ball = 4.0 / 3.0 * std::numbers::pi * std::pow(r_mm, 3);
  EXPECT_NEAR(SignedVolume(mesh), ball, 0.08 * ball);
}

TEST(SurfaceExtraction, DecimationKeepsAClosedSurfaceOfTheSameVolume) {
  const LabelVolume volume = Ball(26, 8, {12.3, 11.6, 12.9});
  const Mesh full = ExtractLabelSurface(volume, 3);
  SurfaceOptions options;
  options.target_triangles = 400;
  const Mesh coarse = ExtractLabelSurface(volume, 3, options);
  EXPECT_LE(coarse.num_triangles(), 400u);
  EXPECT_GE(coarse.num_triangles(), 300u);
  EXPECT_LT(coarse.num_triangles(), full.num_triangles() / 4);
  EXPECT_TRUE(ClosedAndOriented(coarse));
  EXPECT_NEAR(SignedVolume(coarse), SignedVolume(full), 0.05 * SignedVolume(full));
}

TEST(SurfaceExtraction, ScalarFieldTouchingTheBorderStillCloses) {
  GridGeometry g;
  g.dims = {6, 5, 4};
  ScalarVolume field(g, std::vector<float>(g.num_voxels(), 1.0f));  // all inside
  SurfaceOptions options;
  options.smoothing_passes = 0;
  const Mesh box = ExtractSurface(field, options);
  EXPECT_TRUE(ClosedAndOriented(box));
  // The iso-surface halfway to the outside value lies half a voxel beyond the centres.
  EXPECT_NEAR(SignedVolume(box), 6.0 * 5.0 * 4.0, 6.0 * 5.0 * 4.0 * 0.2);
  EXPECT_EQ(ExtractSurface(ScalarVolume(g, std::vector<float>(g.num_voxels(), 0.0f)), options)
                .num_triangles(),
            0u);
}

// Surface crossings of the ray along +y through (x, z): triangles whose projection on the x-z
// plane holds the point.
int CrossingsAlongY(const Mesh& mesh, double x, double z) {
  int n = 0;
  for (const Eigen::Vector3i& t : mesh.triangles()) {
    double side[3];
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3f& a = mesh.positions()[t[e]];
      const Eigen::Vector3f& b = mesh.positions()[t[(e + 1) % 3]];
      side[e] = (b.x() - a.x()) * (z - a.z()) - (b.z() - a.z()) * (x - a.x());
    }
    n += (side[0] >= 0 && side[1] >= 0 && side[2] >= 0) ||
         (side[0] <= 0 && side[1] <= 0 && side[2] <= 0);
  }
  return n;
}

// A cylindrical shell 4 voxels thick (the knee's skin), extracted in blocks of 3 voxels: it must
// keep its walls wherever they lie across the blocks. Smoothing the averaged grid instead of the
// fine one left holes through the wall where it was thinnest against the blocks.
TEST(SurfaceExtraction, DownsampledThinShellKeepsItsWalls) {
  SurfaceOptions options;
  options.downsample = 3;
  for (int shift = 0; shift < 3; ++shift) {
    GridGeometry g;
    g.dims = {100, 100, 10};
    std::vector<std::uint16_t> labels(g.num_voxels(), 0);
    const double cx = 49.5 + shift, cy = 49.5 + shift;
    for (int k = 0; k < g.dims.z(); ++k)
      for (int j = 0; j < g.dims.y(); ++j)
        for (int i = 0; i < g.dims.x(); ++i) {
          const double r = std::hypot(i - cx, j - cy);
          if (r > 40 && r <= 44) labels[g.Index(i, j, k)] = 6;
        }
    const Mesh mesh = ExtractLabelSurface(LabelVolume(g, std::move(labels), 8), 6, options);
    EXPECT_TRUE(ClosedAndOriented(mesh));
    // Four crossings (both walls) at least, more where the coarse wall is terraced.
    for (double dx = -20.37; dx < 20; dx += 1.3) {
      const int crossings = CrossingsAlongY(mesh, cx + dx, 4.71);
      EXPECT_GE(crossings, 4) << "shift " << shift << ", x " << cx + dx;
      EXPECT_EQ(crossings % 2, 0) << "shift " << shift << ", x " << cx + dx;
    }
  }
}

TEST(SurfaceExtraction, RejectsBadInput) {
  const LabelVolume volume = Ball(10, 3, {5, 5, 5});
  EXPECT_THAT([&] { ExtractLabelSurface(volume, 9); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("label 9 has no voxel in the volume (labels present: 0, 3)")));
  SurfaceOptions bad;
  bad.iso = 1.5;
  EXPECT_THAT([&] { ExtractLabelSurface(volume, 3, bad); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("iso must be in (0, 1); got 1.5")));
  EXPECT_THAT([&] { DecimateMesh(ExtractLabelSurface(volume, 3), 2); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("at least 4; got 2")));
  SurfaceOptions no_blocks;
  no_blocks.downsample = 0;
  EXPECT_THAT([&] { ExtractLabelSurface(volume, 3, no_blocks); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("downsample must be >= 1; got 0")));
}

}  // namespace
}  // namespace superz
