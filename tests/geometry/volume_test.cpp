#include "superz/geometry/volume.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace superz {
namespace {

/** f(i, j, k) = 1 + 2i - 3j + 0.5k on a 4 x 5 x 6 grid with spacing (0.5, 1, 2), origin (1, 2, 3).
 */
ScalarVolume LinearField() {
  GridGeometry g;
  g.dims = Eigen::Vector3i(4, 5, 6);
  g.spacing = Eigen::Vector3d(0.5, 1.0, 2.0);
  g.origin = Eigen::Vector3d(1.0, 2.0, 3.0);
  std::vector<float> values(g.num_voxels());
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 4; ++i) values[g.Index(i, j, k)] = float(1 + 2 * i - 3 * j + 0.5 * k);
  return ScalarVolume(g, values);
}

TEST(GridGeometry, IndexAndWorldAgree) {
  const ScalarVolume v = LinearField();
  const GridGeometry& g = v.geometry();
  EXPECT_EQ(g.Index(1, 2, 3), std::size_t((3 * 5 + 2) * 4 + 1));
  const Eigen::Vector3d c = g.VoxelCentre(1, 2, 3);
  EXPECT_TRUE(c.isApprox(Eigen::Vector3d(1.5, 4.0, 9.0)));
  EXPECT_TRUE(g.ToIndex(c).isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(g.Bounds().min().isApprox(Eigen::Vector3d(0.75, 1.5, 2.0)));
  EXPECT_TRUE(g.Bounds().max().isApprox(Eigen::Vector3d(2.75, 6.5, 14.0)));
}

/** Turned 30° about z, then mirrored in z (a rotation with a flip), written out by hand. */
Eigen::Matrix3d TurnedDirection() {
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  Eigen::Matrix3d d;
  d << c, -s, 0, s, c, 0, 0, 0, -1;
  return d;
}

TEST(GridGeometry, TurnedGridPlacesVoxelsAlongItsDirection) {
  GridGeometry g;
  g.dims = Eigen::Vector3i(4, 5, 6);
  g.spacing = Eigen::Vector3d(0.5, 1.0, 2.0);
  g.origin = Eigen::Vector3d(1.0, 2.0, 3.0);
  g.direction = TurnedDirection();
  EXPECT_FALSE(g.axis_aligned());
  // Voxel (2, 0, 1): 1 mm along i = (cos 30°, sin 30°, 0), 2 mm along k = (0, 0, −1).
  const Eigen::Vector3d expected(1.0 + std::sqrt(3.0) / 2, 2.0 + 0.5, 3.0 - 2.0);
  EXPECT_TRUE(g.VoxelCentre(2, 0, 1).isApprox(expected, 1e-12)) << g.VoxelCentre(2, 0, 1);
  EXPECT_TRUE(g.ToIndex(expected).isApprox(Eigen::Vector3d(2, 0, 1), 1e-12));
  // The world box holds every corner of the voxels' box and touches the extreme ones.
  const Eigen::AlignedBox3d box = g.Bounds();
  double max_x = -1e9, min_z = 1e9;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d q(c & 1 ? 3.5 : -0.5, c & 2 ? 4.5 : -0.5, c & 4 ? 5.5 : -0.5);
    const Eigen::Vector3d p = g.origin + g.direction * g.spacing.cwiseProduct(q);
    EXPECT_TRUE(box.exteriorDistance(p) < 1e-12);
    max_x = std::max(max_x, p.x());
    min_z = std::min(min_z, p.z());
  }
  EXPECT_NEAR(box.max().x(), max_x, 1e-12);
  EXPECT_NEAR(box.min().z(), min_z, 1e-12);
  EXPECT_NEAR(box.min().z(), 3.0 - 5.5 * 2.0, 1e-12);
}

TEST(ScalarVolume, GradientOfATurnedGridIsInTheWorld) {
  // f = i on a grid whose i axis points along world (cos 30°, sin 30°, 0), 0.5 mm voxels:
  // ∇f = 2 per mm along that axis.
  GridGeometry g;
  g.dims = Eigen::Vector3i(6, 6, 6);
  g.spacing = Eigen::Vector3d(0.5, 1.0, 2.0);
  g.direction = TurnedDirection();
  std::vector<float> values(g.num_voxels());
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) values[g.Index(i, j, k)] = float(i);
  const ScalarVolume v(g, values);
  const Eigen::Vector3d p = g.VoxelCentre(2, 3, 3) + Eigen::Vector3d(0.1, 0.05, -0.2);
  EXPECT_NEAR(v.Sample(p), 2.0 + (std::sqrt(3.0) / 2 * 0.1 + 0.5 * 0.05) / 0.5, 1e-5);
  EXPECT_TRUE(v.Gradient(p).isApprox(2.0 * g.direction.col(0), 1e-5)) << v.Gradient(p);
  // A crop keeps the direction: the indicator samples the same world field.
  std::vector<std::uint16_t> labels(g.num_voxels(), 0);
  labels[g.Index(3, 3, 3)] = 1;
  const ScalarVolume ind = LabelIndicator(LabelVolume(g, labels, 8), 1);
  EXPECT_EQ(ind.geometry().direction, g.direction);
  EXPECT_FLOAT_EQ(ind.Sample(g.VoxelCentre(3, 3, 3)), 1.0f);
  EXPECT_NEAR(ind.Sample(0.5 * (g.VoxelCentre(3, 3, 3) + g.VoxelCentre(3, 4, 3))), 0.5, 1e-6);
}

TEST(DirectionProblem, RefusesShearedDegenerateAndNonFiniteMatrices) {
  EXPECT_EQ(DirectionProblem(TurnedDirection()), "");
  Eigen::Matrix3d sheared = Eigen::Matrix3d::Identity();
  sheared(0, 1) = 0.2;
  EXPECT_NE(DirectionProblem(sheared).find("not orthonormal"), std::string::npos);
  EXPECT_NE(DirectionProblem(Eigen::Matrix3d::Zero()).find("not orthonormal"), std::string::npos);
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(2, 2) = std::nan("");
  EXPECT_EQ(DirectionProblem(nan), "it is not finite");
  EXPECT_EQ(MatrixText(sheared), "[[1, 0.2, 0], [0, 1, 0], [0, 0, 1]]");
}

TEST(ScalarVolume, SampleIsTrilinearInside) {
  const ScalarVolume v = LinearField();
  const GridGeometry& g = v.geometry();
  // A linear field is reproduced exactly by trilinear interpolation.
  for (const Eigen::Vector3d& q :
       {Eigen::Vector3d(0.3, 1.7, 2.2), Eigen::Vector3d(2.9, 3.1, 4.5), Eigen::Vector3d(1, 2, 3)}) {
    const Eigen::Vector3d p = g.origin + g.spacing.cwiseProduct(q);
    EXPECT_NEAR(v.Sample(p), 1 + 2 * q.x() - 3 * q.y() + 0.5 * q.z(), 1e-5) << q.transpose();
  }
  EXPECT_FLOAT_EQ(v.Sample(g.VoxelCentre(3, 4, 5)), v.at(3, 4, 5));
}

TEST(ScalarVolume, SampleBlendsToOutsideBeyondTheGrid) {
  GridGeometry g;
  g.dims = Eigen::Vector3i(1, 1, 1);
  const ScalarVolume one(g, {1.0f});
  EXPECT_FLOAT_EQ(one.Sample(Eigen::Vector3d(0, 0, 0)), 1.0f);
  EXPECT_FLOAT_EQ(one.Sample(Eigen::Vector3d(0.5, 0, 0)), 0.5f);
  EXPECT_FLOAT_EQ(one.Sample(Eigen::Vector3d(-0.25, 0.5, 0)), 0.375f);
  EXPECT_FLOAT_EQ(one.Sample(Eigen::Vector3d(1.0, 0, 0)), 0.0f);
  EXPECT_FLOAT_EQ(one.Sample(Eigen::Vector3d(0, 0, -7)), 0.0f);
  const ScalarVolume other(g, {1.0f}, 3.0f);
  EXPECT_FLOAT_EQ(other.Sample(Eigen::Vector3d(0, 0, 7)), 3.0f);
  EXPECT_FLOAT_EQ(other.Sample(Eigen::Vector3d(0, 0, 0.5)), 2.0f);
}

TEST(ScalarVolume, SamplesStayWithinTheirCornersJustBelowTheGrid) {
  // q − floor(q) rounds to 1 just below 0: taken as a fraction, the blend of a far outside value
  // with the voxel's cancels to 0, below both (the macro cells' bounds rely on never leaving them).
  GridGeometry g;
  g.dims = Eigen::Vector3i(2, 2, 2);
  const float voxel = std::ldexp(1.0f, -30), outside = std::ldexp(1.0f, 30);
  const ScalarVolume v(g, std::vector<float>(8, voxel), outside);
  for (const double tiny : {-1e-17, -1e-300, -std::ldexp(1.0, -60)}) {
    const float s = v.SampleIndex(Eigen::Vector3d(tiny, 0.5, 0.5));
    EXPECT_GE(s, voxel) << tiny;
    EXPECT_LE(s, outside) << tiny;
  }
}

TEST(ScalarVolume, GradientOfLinearFieldPerMm) {
  const ScalarVolume v = LinearField();
  const GridGeometry& g = v.geometry();
  const Eigen::Vector3d p = g.origin + g.spacing.cwiseProduct(Eigen::Vector3d(1.6, 2.3, 2.7));
  const Eigen::Vector3d grad = v.Gradient(p);
  // d/dx = 2 per voxel / 0.5 mm, d/dy = -3 / 1 mm, d/dz = 0.5 / 2 mm.
  EXPECT_NEAR(grad.x(), 4.0, 1e-4);
  EXPECT_NEAR(grad.y(), -3.0, 1e-4);
  EXPECT_NEAR(grad.z(), 0.25, 1e-4);
}

TEST(ScalarVolume, GradientIsTheCentralDifferenceOfTheTrilinearField) {
  // A random field on an anisotropic grid: the gradient's shared-neighbourhood evaluation must
  // equal its definition, (S(q + ½e_a) − S(q − ½e_a)) / spacing_a with S the trilinear sample, at
  // points inside, next to the faces (where it falls back to six samples) and outside.
  GridGeometry g;
  g.dims = {9, 7, 6};
  g.spacing = {0.5, 1.0, 2.0};
  g.origin = {-3, 1, 2};
  std::vector<float> values(g.num_voxels());
  std::uint32_t state = 12345;
  for (float& v : values) v = float((state = state * 1664525u + 1013904223u) >> 8) / float(1 << 24);
  const ScalarVolume field(g, values, 0.25f);
  for (int t = 0; t < 4000; ++t) {
    Eigen::Vector3d q;
    for (int a = 0; a < 3; ++a)
      q[a] = -1.5 + (g.dims[a] + 2.0) * double((state = state * 1664525u + 1013904223u) >> 8) /
                        double(1 << 24);
    const Eigen::Vector3d grad = field.GradientIndex(q);
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d h = Eigen::Vector3d::Zero();
      h[a] = 0.5;
      const double expected =
          (double(field.SampleIndex(q + h)) - double(field.SampleIndex(q - h))) / g.spacing[a];
      ASSERT_NEAR(grad[a], expected, 1e-6) << "axis " << a << " at " << q.transpose();
    }
    // The world-space call is the same field.
    EXPECT_NEAR((field.Gradient(g.origin + g.spacing.cwiseProduct(q)) - grad).norm(), 0.0, 1e-6);
  }
}

TEST(ScalarVolume, RangeHoldsExtremes) {
  const ScalarVolume v = LinearField();
  const auto [lo, hi] = v.Range();
  EXPECT_FLOAT_EQ(lo, 1 - 12);
  EXPECT_FLOAT_EQ(hi, 1 + 6 + 2.5f);
  EXPECT_EQ(ScalarVolume().Range(), std::make_pair(0.0f, 0.0f));
}

TEST(LabelVolume, CountsLabels) {
  GridGeometry g;
  g.dims = Eigen::Vector3i(3, 2, 1);
  const LabelVolume v(g, {0, 2, 2, 7, 0, 2}, 8);
  const auto counts = v.LabelCounts();
  ASSERT_EQ(counts.size(), 3u);
  EXPECT_EQ(counts.at(0), 2u);
  EXPECT_EQ(counts.at(2), 3u);
  EXPECT_EQ(counts.at(7), 1u);
}

TEST(LabelIndicator, CropsToTheLabelWithOneVoxelMargin) {
  GridGeometry g;
  g.dims = Eigen::Vector3i(8, 8, 8);
  g.spacing = Eigen::Vector3d(1.0, 2.0, 0.5);
  g.origin = Eigen::Vector3d(-1, 0, 1);
  std::vector<std::uint16_t> labels(g.num_voxels(), 0);
  for (int k = 3; k <= 4; ++k)
    for (int j = 2; j <= 5; ++j)
      for (int i = 0; i <= 1; ++i) labels[g.Index(i, j, k)] = 3;
  labels[g.Index(6, 6, 6)] = 1;
  const LabelVolume volume(g, labels, 8);
  const ScalarVolume ind = LabelIndicator(volume, 3);
  // x: voxels -1..2, y: 1..6, z: 2..5.
  EXPECT_EQ(ind.geometry().dims, Eigen::Vector3i(4, 6, 4));
  EXPECT_TRUE(ind.geometry().origin.isApprox(g.VoxelCentre(-1, 1, 2)));
  double sum = 0;
  for (float x : ind.values()) sum += x;
  EXPECT_EQ(sum, 2 * 4 * 2);
  EXPECT_FLOAT_EQ(ind.Sample(g.VoxelCentre(1, 3, 4)), 1.0f);
  EXPECT_FLOAT_EQ(ind.Sample(g.VoxelCentre(2, 3, 4)), 0.0f);
  // Half way between a labelled voxel and its neighbour outside: the partial-volume 1/2.
  EXPECT_FLOAT_EQ(ind.Sample(0.5 * (g.VoxelCentre(1, 3, 4) + g.VoxelCentre(2, 3, 4))), 0.5f);
  EXPECT_FLOAT_EQ(ind.Sample(g.VoxelCentre(6, 6, 6)), 0.0f);
  // The gradient points into the label (-x) at its +x face.
  const Eigen::Vector3d grad =
      ind.Gradient(0.5 * (g.VoxelCentre(1, 3, 4) + g.VoxelCentre(2, 3, 4)));
  EXPECT_NEAR(grad.x(), -1.0, 1e-6);
  EXPECT_NEAR(grad.y(), 0.0, 1e-6);
  EXPECT_TRUE(LabelIndicator(volume, 9).values().empty());
}

}  // namespace
}  // namespace superz
