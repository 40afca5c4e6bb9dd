#include "superz/geometry/phantom.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "superz/base/check.h"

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

// Central differences of a signed distance function, per mm.
Eigen::Vector3d SdfGradient(const PhantomMaterial& m, const Eigen::Vector3d& p) {
  const double h = 1e-5;
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = h;
    g[a] = (m.signed_distance(p + e) - m.signed_distance(p - e)) / (2 * h);
  }
  return g;
}

// The 32^3 phantoms at 4 mm: the knee then has the default millimetre layout (k = 1).
Phantom Coarse(PhantomKind kind) {
  return MakePhantom(Spec(kind, 32, Eigen::Vector3d::Constant(4)));
}

TEST(PhantomSignedDistance, AgreesWithTheOccupancyAwayFromTheSurface) {
  for (PhantomKind kind : {PhantomKind::kSphere, PhantomKind::kCone, PhantomKind::kBar,
                           PhantomKind::kSpheres, PhantomKind::kSolids, PhantomKind::kKnee}) {
    const Phantom p = MakePhantom(Spec(kind, 48, Eigen::Vector3d::Constant(2.0)));
    int inside = 0;  // over all materials: the knee's thin shells have no voxel centre that deep
    for (const PhantomMaterial& m : p.materials) {
      ASSERT_TRUE(m.signed_distance) << m.name;
      const GridGeometry& g = m.occupancy.geometry();
      const double reach = 0.5 * g.spacing.norm() + 0.5;  // a half diagonal and the ramp, mm
      int outside = 0;
      for (int k = 0; k < g.dims.z(); ++k)
        for (int j = 0; j < g.dims.y(); ++j)
          for (int i = 0; i < g.dims.x(); ++i) {
            const double d = m.signed_distance(g.VoxelCentre(i, j, k));
            if (d < -reach) {
              ASSERT_EQ(m.occupancy.at(i, j, k), 1.0f)
                  << m.name << " " << i << " " << j << " " << k;
              ++inside;
            } else if (d > reach) {
              ASSERT_EQ(m.occupancy.at(i, j, k), 0.0f)
                  << m.name << " " << i << " " << j << " " << k;
              ++outside;
            }
          }
      EXPECT_GT(outside, 0) << ToString(kind) << " " << m.name;
    }
    EXPECT_GT(inside, 0) << ToString(kind);
  }
}

// Exact, not a bound: from a point p within 10 mm of the surface, p - d grad d is a surface point
// (|d| is at least the distance: a bound, as min/max combinations give, fails this inside a
// union or outside an intersection), and no surface point found is nearer than |d| (|d| is at most
// the distance).
TEST(PhantomSignedDistance, IsExactWithinTenMillimetres) {
  std::mt19937 rng(20240613);
  for (PhantomKind kind : {PhantomKind::kSphere, PhantomKind::kCone, PhantomKind::kBar,
                           PhantomKind::kSpheres, PhantomKind::kSolids, PhantomKind::kKnee}) {
    const Phantom p = Coarse(kind);
    for (const PhantomMaterial& m : p.materials) {
      const Eigen::AlignedBox3d box = m.occupancy.geometry().Bounds();
      std::uniform_real_distribution<double> x(box.min().x() - 10, box.max().x() + 10),
          y(box.min().y() - 10, box.max().y() + 10), z(box.min().z() - 10, box.max().z() + 10);
      std::vector<Eigen::Vector3d> points, surface;
      int medial = 0;
      while (points.size() < 3000) {
        const Eigen::Vector3d q(x(rng), y(rng), z(rng));
        const double d = m.signed_distance(q);
        if (std::abs(d) > 10.0) continue;
        points.push_back(q);
        const Eigen::Vector3d g = SdfGradient(m, q);
        // Within the differencing step of the medial surface the gradient is an average.
        if (std::abs(g.norm() - 1.0) > 1e-6) {
          ++medial;
          continue;
        }
        const Eigen::Vector3d c = q - d * g;
        ASSERT_NEAR(m.signed_distance(c), 0.0, 1e-6)
            << ToString(kind) << " " << m.name << " at " << q.transpose() << ": d " << d;
        surface.push_back(c);
      }
      EXPECT_LT(medial, 30) << ToString(kind) << " " << m.name;
      for (std::size_t i = 0; i < points.size(); i += 5) {
        double nearest = 1e300;
        for (const Eigen::Vector3d& c : surface)
          nearest = std::min(nearest, (points[i] - c).norm());
        // The cloud holds the point's own projection, |d| |grad d| from it.
        ASSERT_LE(std::abs(m.signed_distance(points[i])), nearest + 2e-5)
            << ToString(kind) << " " << m.name << " at " << points[i].transpose();
      }
    }
  }
}

// Where min/max combinations would only bound the distance, hand-computed values (mm, offsets
// from the grid centre; femur and cartilage around the hemisphere's centre at z = +20).
TEST(PhantomSignedDistance, KneeCompositesAtHandComputedPoints) {
  const Phantom p = Coarse(PhantomKind::kKnee);
  const Eigen::Vector3d c = Eigen::Vector3d::Constant(62.0);
  auto d = [&](const std::string& name, double x, double y, double z) {
    return Find(p, name).signed_distance(c + Eigen::Vector3d(x, y, z));
  };
  // Femur, inside above the hemisphere's centre: the side is nearest, not the shaft's bottom.
  EXPECT_NEAR(d("femur", 10, 0, 22), -4.0, 1e-12);  // min(shaft, sphere): -3.80
  EXPECT_NEAR(d("femur", 1, 0, 30), -13.0, 1e-12);  // min: -10
  EXPECT_NEAR(d("femur", 0, 5, 45), -5.0, 1e-12);   // the top, 5 below
  EXPECT_NEAR(d("femur", 10, 0, 18), std::hypot(10.0, 2.0) - 14.0, 1e-12);
  EXPECT_NEAR(d("femur", 20, 0, 10), std::hypot(20.0, 10.0) - 14.0, 1e-12);
  EXPECT_NEAR(d("femur", 0, -20, 30), 6.0, 1e-12);
  EXPECT_NEAR(d("femur", 0, 0, 55), 5.0, 1e-12);
  EXPECT_NEAR(d("femur", 17, 0, 54), 5.0, 1e-12);  // the top rim, (3, 4) away
  // Femoral cartilage (shell r 14..17 below z = 20): above the rim's plane, the rim's annulus.
  EXPECT_NEAR(d("femoral_cartilage", 20, 0, 25), std::hypot(3.0, 5.0), 1e-12);  // max: 5
  EXPECT_NEAR(d("femoral_cartilage", 0, 5, 21), std::hypot(9.0, 1.0), 1e-12);   // max: 8.90
  EXPECT_NEAR(d("femoral_cartilage", 15.5, 0, 25), 5.0, 1e-12);
  EXPECT_NEAR(d("femoral_cartilage", 0, 0, 2), 1.0, 1e-12);  // below, 18 from the centre
  EXPECT_NEAR(d("femoral_cartilage", 0, 0, 4.5), -1.5, 1e-12);
  EXPECT_NEAR(d("femoral_cartilage", 0, 0, 10), 4.0, 1e-12);  // in the hollow, from the inside
  EXPECT_NEAR(d("femoral_cartilage", 15.5, 0, 19.5), -0.5, 1e-12);  // below the rim's face
  // Skin: outer r 44 z +-58, inner r 40 z +-54.
  EXPECT_NEAR(d("skin", 0, -50, 0), 6.0, 1e-12);
  EXPECT_NEAR(d("skin", 0, -35, 0), 5.0, 1e-12);   // in the cavity
  EXPECT_NEAR(d("skin", 0, -41, 0), -1.0, 1e-12);  // in the shell, nearer the inner surface
  EXPECT_NEAR(d("skin", 5, 0, 50), 4.0, 1e-12);    // under the cavity's top
  EXPECT_NEAR(d("skin", 0, 0, 60), 2.0, 1e-12);
  EXPECT_NEAR(d("skin", 43, 0, 57), -1.0, 1e-12);
}

}  // namespace
}  // namespace superz
