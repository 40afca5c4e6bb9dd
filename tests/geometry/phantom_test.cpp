#include "geometry/phantom.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "geometry/check.h"

namespace superz {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

double OccupiedVolume(const PhantomMaterial& m) {
  double sum = 0.0;
  for (float v : m.occupancy.values()) sum += v;
  return sum * m.occupancy.geometry().spacing.prod();
}

const PhantomMaterial& Find(const Phantom& p, const std::string& name) {
  for (const PhantomMaterial& m : p.materials)
    if (m.name == name) return m;
  throw std::runtime_error("no material " + name);
}

void ExpectVolumesMatch(const Phantom& phantom, double tolerance = 0.01) {
  for (const PhantomMaterial& m : phantom.materials) {
    ASSERT_GT(m.analytic_volume, 0.0) << m.name;
    const double occupied = OccupiedVolume(m);
    EXPECT_NEAR(occupied / m.analytic_volume, 1.0, tolerance)
        << m.name << ": occupancy " << occupied << " mm^3, analytic " << m.analytic_volume;
    for (float v : m.occupancy.values()) ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << m.name;
  }
}

PhantomSpec Spec(PhantomKind kind, int size, Eigen::Vector3d spacing = Eigen::Vector3d::Ones()) {
  PhantomSpec spec;
  spec.kind = kind;
  spec.size = Eigen::Vector3i::Constant(size);
  spec.spacing = spacing;
  return spec;
}

TEST(Phantom, ParsesAndPrintsKinds) {
  for (const std::string name : {"sphere", "cone", "bar", "spheres", "solids", "knee"})
    EXPECT_EQ(ToString(ParsePhantomKind(name)), name);
  EXPECT_THAT(
      [] { ParsePhantomKind("torus"); },
      ThrowsMessage<InputError>(HasSubstr(
          "phantom: found 'torus', expected one of sphere, cone, bar, spheres, solids, knee")));
}

TEST(Phantom, RejectsBadSpecs) {
  PhantomSpec spec;
  spec.size = Eigen::Vector3i(16, 0, 16);
  EXPECT_THAT([&] { MakePhantom(spec); },
              ThrowsMessage<InputError>(HasSubstr("phantom size: found 16  0 16")));
  spec.size = Eigen::Vector3i::Constant(8);
  spec.spacing = Eigen::Vector3d(1, -1, 1);
  EXPECT_THAT([&] { MakePhantom(spec); },
              ThrowsMessage<InputError>(HasSubstr("phantom spacing: found  1 -1  1")));
}

TEST(Phantom, SingleSolidsMatchAnalyticVolumes) {
  const std::map<PhantomKind, std::string> names = {
      {PhantomKind::kSphere, "sphere"}, {PhantomKind::kCone, "cone"}, {PhantomKind::kBar, "bar"}};
  for (const auto& [kind, name] : names) {
    const Phantom p = MakePhantom(Spec(kind, 40, Eigen::Vector3d(0.5, 0.5, 0.5)));
    ASSERT_EQ(p.materials.size(), 1u);
    EXPECT_EQ(p.materials[0].name, name);
    EXPECT_EQ(p.materials[0].label, 1);
    ExpectVolumesMatch(p);
  }
  // 20 mm extent: sphere radius 6 mm.
  const Phantom sphere =
      MakePhantom(Spec(PhantomKind::kSphere, 40, Eigen::Vector3d::Constant(0.5)));
  EXPECT_NEAR(sphere.materials[0].analytic_volume, 4.0 / 3.0 * M_PI * 216.0, 1e-9);
}

TEST(Phantom, AnisotropicGridKeepsVolumes) {
  PhantomSpec spec = Spec(PhantomKind::kCone, 0, Eigen::Vector3d(0.8, 1.0, 1.25));
  spec.size = Eigen::Vector3i(50, 48, 30);
  const Phantom p = MakePhantom(spec);
  ExpectVolumesMatch(p);
  EXPECT_EQ(p.labels.geometry().dims, spec.size);
  EXPECT_TRUE(p.labels.geometry().spacing.isApprox(spec.spacing));
}

TEST(Phantom, SpheresAreDisjointShellsThatAddUp) {
  const Phantom p = MakePhantom(Spec(PhantomKind::kSpheres, 48));
  ASSERT_EQ(p.materials.size(), 3u);
  EXPECT_EQ(Find(p, "inner").label, 1);
  EXPECT_EQ(Find(p, "middle").label, 2);
  EXPECT_EQ(Find(p, "outer").label, 3);
  ExpectVolumesMatch(p);
  // The shells tile the outer sphere: occupancies sum to <= 1 everywhere.
  const Eigen::Vector3d c = Eigen::Vector3d::Constant(23.5);
  for (double r = 0.0; r < 24.0; r += 0.37) {
    const Eigen::Vector3d q = c + Eigen::Vector3d(r, 0.3 * r, -0.2 * r);
    double total = 0.0;
    for (const PhantomMaterial& m : p.materials) total += m.occupancy.Sample(q);
    EXPECT_LE(total, 1.0 + 1e-5) << r;
  }
  EXPECT_NEAR(Find(p, "inner").occupancy.Sample(c), 1.0, 1e-6);
  EXPECT_NEAR(Find(p, "middle").occupancy.Sample(c + Eigen::Vector3d(0.215 * 48, 0, 0)), 1.0, 1e-6);
  EXPECT_NEAR(Find(p, "outer").occupancy.Sample(c + Eigen::Vector3d(0, 0.34 * 48, 0)), 1.0, 1e-6);
  EXPECT_EQ(p.labels.at(23, 23, 23), 1);
  EXPECT_EQ(p.labels.at(23, 23 + 10, 23), 2);
  EXPECT_EQ(p.labels.at(23 + 16, 23, 23), 3);
  EXPECT_EQ(p.labels.at(0, 0, 0), 0);
}

TEST(Phantom, DefaultSpheresAt128MatchToATenthOfAPercent) {
  const Phantom p = MakePhantom(PhantomSpec{});
  EXPECT_EQ(p.labels.geometry().dims, Eigen::Vector3i::Constant(128));
  ExpectVolumesMatch(p, 0.001);
  // Cropping: the inner sphere's occupancy covers only its box (r = 19.2 voxels) plus margin.
  const GridGeometry& inner = Find(p, "inner").occupancy.geometry();
  EXPECT_LE(inner.dims.maxCoeff(), 2 * 20 + 4);
  EXPECT_GT(inner.origin.minCoeff(), 40.0);
}

TEST(Phantom, SolidsInterpenetrate) {
  const Phantom p = MakePhantom(Spec(PhantomKind::kSolids, 64));
  ASSERT_EQ(p.materials.size(), 3u);
  EXPECT_EQ(p.materials[0].name, "sphere");
  EXPECT_EQ(p.materials[1].name, "cone");
  EXPECT_EQ(p.materials[2].name, "bar");
  ExpectVolumesMatch(p);
  // Each pair of solids shares voxels that are fully inside both.
  auto overlap = [&](const PhantomMaterial& a, const PhantomMaterial& b) {
    int both = 0;
    const GridGeometry& g = p.labels.geometry();
    for (int k = 0; k < g.dims.z(); ++k)
      for (int j = 0; j < g.dims.y(); ++j)
        for (int i = 0; i < g.dims.x(); ++i) {
          const Eigen::Vector3d q = g.VoxelCentre(i, j, k);
          both += a.occupancy.Sample(q) > 0.99f && b.occupancy.Sample(q) > 0.99f;
        }
    return both;
  };
  EXPECT_GT(overlap(p.materials[0], p.materials[1]), 0);
  EXPECT_GT(overlap(p.materials[0], p.materials[2]), 0);
  EXPECT_GT(overlap(p.materials[1], p.materials[2]), 0);
  // Labels: every label is present.
  EXPECT_EQ(p.labels.LabelCounts().size(), 4u);
}

TEST(Phantom, KneeLayout) {
  const Phantom p = MakePhantom(Spec(PhantomKind::kKnee, 64, Eigen::Vector3d::Constant(2.0)));
  const std::vector<std::string> names = {
      "femur", "tibia", "femoral_cartilage", "tibial_cartilage", "patella", "skin"};
  ASSERT_EQ(p.materials.size(), names.size());
  for (std::size_t m = 0; m < names.size(); ++m) {
    EXPECT_EQ(p.materials[m].name, names[m]);
    EXPECT_EQ(p.materials[m].label, m + 1);
  }
  ExpectVolumesMatch(p);
  // 128 mm at 2 mm: the same millimetre layout as the default, centre 63 mm.
  const Eigen::Vector3d c = Eigen::Vector3d::Constant(63.0);
  auto occ = [&](const std::string& name, double x, double y, double z) {
    return Find(p, name).occupancy.Sample(c + Eigen::Vector3d(x, y, z));
  };
  EXPECT_FLOAT_EQ(occ("femur", 0, 0, 30), 1.0f);
  EXPECT_FLOAT_EQ(occ("tibia", 0, 0, -30), 1.0f);
  EXPECT_FLOAT_EQ(occ("patella", 0, -27, 18), 1.0f);
  EXPECT_GT(occ("femoral_cartilage", 0, 0, 4.5), 0.5f);
  EXPECT_GT(occ("tibial_cartilage", 0, 0, -2.5), 0.5f);
  EXPECT_NEAR(occ("skin", 42, 0, 0), 1.0f, 0.01);  // the voxel corners bulge out
  EXPECT_FLOAT_EQ(occ("skin", 0, 0, 56), 1.0f);
  // The joint gap (z -1..+3) near the centre is empty.
  for (const PhantomMaterial& m : p.materials)
    EXPECT_FLOAT_EQ(m.occupancy.Sample(c + Eigen::Vector3d(0, 0, 1)), 0.0f) << m.name;
  // Nested parts are disjoint: no voxel is more than full.
  const GridGeometry& g = p.labels.geometry();
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i) {
        double total = 0.0;
        for (const PhantomMaterial& m : p.materials)
          total += m.occupancy.Sample(g.VoxelCentre(i, j, k));
        ASSERT_LE(total, 1.0 + 1e-5) << i << " " << j << " " << k;
      }
  // Skin 4 mm thick at 1 mm spacing: 2 voxels at 2 mm.
  EXPECT_EQ(p.labels.at(31 + 21, 31, 31), 6);
  EXPECT_EQ(p.labels.at(31 + 19, 31, 31), 0);
}

TEST(Phantom, KneeAt32VoxelsStillMatches) {
  ExpectVolumesMatch(MakePhantom(Spec(PhantomKind::kKnee, 32)), 0.01);
}

TEST(Phantom, OccupancyIsCroppedAndLabelsFollowIt) {
  const Phantom p = MakePhantom(Spec(PhantomKind::kBar, 32));
  const PhantomMaterial& bar = p.materials[0];
  const GridGeometry& crop = bar.occupancy.geometry();
  // Radius 0.12 * 32 = 3.84 voxels: x and y crops are about 8 + 2 margins + 2 voxels.
  EXPECT_LT(crop.dims.x(), 16);
  EXPECT_LT(crop.dims.y(), 16);
  EXPECT_GT(crop.origin.x(), 5.0);
  const GridGeometry& g = p.labels.geometry();
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i) {
        const float occ = bar.occupancy.Sample(g.VoxelCentre(i, j, k));
        ASSERT_EQ(p.labels.at(i, j, k), occ >= 0.5f ? 1 : 0) << i << " " << j << " " << k;
      }
}

}  // namespace
}  // namespace superz
