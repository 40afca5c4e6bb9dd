#include "superz/devices/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace superz {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

Trajectory ThreeSamples() {
  Trajectory trajectory;
  TrajectorySample s;
  s.t = 0.0;
  s.p_WD = Vector3d(0, 0, 0);
  s.R_WD = Quaterniond::Identity();
  s.buttons = 0;
  s.f_W = Vector3d(0, 0, 0);
  trajectory.AddSample(s, true, true);
  s.t = 0.5;
  s.p_WD = Vector3d(10, -4, 2);
  s.R_WD = Quaterniond(AngleAxisd(1.0, Vector3d::UnitZ()));
  s.buttons = 1;
  s.f_W = Vector3d(1, 0, 0);
  trajectory.AddSample(s, true, true);
  s.t = 1.25;
  s.p_WD = Vector3d(10, 6, 2);
  s.R_WD = Quaterniond(AngleAxisd(0.4, Vector3d(1, 1, 0).normalized()));
  s.buttons = 3;
  s.f_W = Vector3d(1, 3, 0);
  trajectory.AddSample(s, true, true);
  return trajectory;
}

TEST(Trajectory, ExactAtSamples) {
  const Trajectory trajectory = ThreeSamples();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const TrajectorySample s = trajectory.SampleAt(trajectory.t[i]);
    EXPECT_EQ(s.t, trajectory.t[i]);
    EXPECT_EQ(s.p_WD, trajectory.p_WD[i]);
    EXPECT_EQ(s.R_WD.coeffs(), trajectory.R_WD[i].coeffs());
    EXPECT_EQ(s.buttons, trajectory.buttons[i]);
    EXPECT_EQ(s.f_W, trajectory.f_W[i]);
  }
}

TEST(Trajectory, LinearBetweenSamples) {
  const Trajectory trajectory = ThreeSamples();
  for (double u : {0.1, 0.25, 0.5, 0.9}) {
    const double t = 0.5 + u * 0.75;
    const TrajectorySample s = trajectory.SampleAt(t);
    const Vector3d expected = trajectory.p_WD[1] + u * (trajectory.p_WD[2] - trajectory.p_WD[1]);
    EXPECT_NEAR((s.p_WD - expected).norm(), 0, 1e-12) << u;
    EXPECT_NEAR((s.f_W - Vector3d(1, 3 * u, 0)).norm(), 0, 1e-12) << u;
    EXPECT_EQ(s.buttons, 1u);  // held from the sample before
  }
  // Halfway between samples 0 and 1, rotation about z by half the angle.
  const TrajectorySample mid = trajectory.SampleAt(0.25);
  EXPECT_NEAR(mid.R_WD.angularDistance(Quaterniond(AngleAxisd(0.5, Vector3d::UnitZ()))), 0, 1e-12);
}

TEST(Trajectory, ClampsOutsideItsTimeRange) {
  const Trajectory trajectory = ThreeSamples();
  EXPECT_EQ(trajectory.SampleAt(-3).p_WD, trajectory.p_WD.front());
  EXPECT_EQ(trajectory.SampleAt(99).p_WD, trajectory.p_WD.back());
  EXPECT_EQ(trajectory.SampleAt(std::nan("")).p_WD, trajectory.p_WD.front());
  EXPECT_DOUBLE_EQ(trajectory.duration(), 1.25);
}

TEST(Slerp, StaysUnitAndTakesTheShortArc) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    Quaterniond a(uniform(random), uniform(random), uniform(random), uniform(random));
    Quaterniond b(uniform(random), uniform(random), uniform(random), uniform(random));
    a.normalize();
    b.normalize();
    const double total = a.angularDistance(b);  // the short arc, <= pi
    for (double u : {0.0, 0.3, 0.5, 1.0}) {
      const Quaterniond q = SlerpShortArc(a, b, u);
      EXPECT_NEAR(q.norm(), 1.0, 1e-12);
      // On the short arc, the angles from a and to b add up to the total and split as u.
      EXPECT_NEAR(a.angularDistance(q), u * total, 1e-9);
      EXPECT_NEAR(q.angularDistance(b), (1 - u) * total, 1e-9);
    }
  }
}

TEST(Slerp, NegatedEndpointIsTheSameRotation) {
  const Quaterniond a(AngleAxisd(0.2, Vector3d::UnitX()));
  Quaterniond b(AngleAxisd(0.6, Vector3d::UnitX()));
  b.coeffs() = -b.coeffs();  // same rotation, other hemisphere
  const Quaterniond mid = SlerpShortArc(a, b, 0.5);
  EXPECT_NEAR(mid.angularDistance(Quaterniond(AngleAxisd(0.4, Vector3d::UnitX()))), 0, 1e-12);
}

}  // namespace
}  // namespace superz
