#include "sim/haptic_step.h"

#include <gtest/gtest.h>

#include <limits>

namespace superz {
namespace {

std::vector<SceneMaterial> Materials(double stiffness) {
  SceneMaterial m;
  m.haptics.stiffness = stiffness;
  return {m};
}

Contact Inside(double penetration, Eigen::Vector3d normal) {
  Contact c;
  c.inside = true;
  c.material = 0;
  c.penetration = penetration;
  c.normal_W = normal;
  return c;
}

TEST(PenaltyForce, PushesOutAlongTheNormal) {
  const Eigen::Vector3d f = PenaltyForce(Inside(2.0, {0, -1, 0}), Materials(0.5), 10.0);
  EXPECT_NEAR(f.x(), 0.0, 1e-12);
  EXPECT_NEAR(f.y(), -1.0, 1e-12);  // 0.5 N/mm × 2 mm
}

TEST(PenaltyForce, IsClampedToTheDeviceLimit) {
  const Eigen::Vector3d f = PenaltyForce(Inside(100.0, {0, 0, 1}), Materials(0.8), 3.3);
  EXPECT_NEAR(f.norm(), 3.3, 1e-12);
  EXPECT_GT(f.z(), 0.0);
}

TEST(PenaltyForce, NoContactOrNonFiniteGivesZero) {
  Contact outside;
  EXPECT_EQ(PenaltyForce(outside, Materials(0.8), 3.3), Eigen::Vector3d::Zero());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(PenaltyForce(Inside(nan, {0, 0, 1}), Materials(0.8), 3.3), Eigen::Vector3d::Zero());
  EXPECT_EQ(PenaltyForce(Inside(1.0, {nan, 0, 0}), Materials(0.8), 0.0), Eigen::Vector3d::Zero());
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(PenaltyForce(Inside(inf, {0, 0, 1}), Materials(0.8), 3.3), Eigen::Vector3d::Zero());
  Contact unknown = Inside(1.0, {0, 0, 1});
  unknown.material = 5;  // no such material
  EXPECT_EQ(PenaltyForce(unknown, Materials(0.8), 3.3), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace superz
