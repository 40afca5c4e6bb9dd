#include "devices/force_safety.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace superz {
namespace {

using Eigen::Vector3d;

constexpr double kT = 1e-3;

SafetyLimits TestLimits() {
  SafetyLimits limits;
  limits.max_force = 3.0;
  limits.max_force_step = 1.0;
  limits.max_velocity = 500.0;
  limits.engage_threshold = 0.1;
  limits.ramp_time = 0.01;  // ten ticks
  limits.max_continuous_force = 0;
  return limits;
}

// Engages with a zero command and runs the ramp to full gain.
void Engage(ForceSafety* safety, DeviceCounters* counters) {
  Vector3d tau = Vector3d::Zero();
  for (int i = 0; i < 20; ++i)
    safety->Filter(Vector3d::Zero(), &tau, Vector3d::Zero(), kT, counters);
  ASSERT_TRUE(safety->engaged());
  ASSERT_DOUBLE_EQ(safety->ramp_gain(), 1.0);
}

TEST(ForceSafety, WaitsForSmallCommandThenRamps) {
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Vector3d tau = Vector3d::Zero();
  // A large command at start-up is held at zero, as a device API holds forces on enable.
  for (int i = 0; i < 5; ++i) {
    const Vector3d out = safety.Filter(Vector3d(0, 0, 2.0), &tau, Vector3d::Zero(), kT, &counters);
    EXPECT_EQ(out.norm(), 0.0);
  }
  EXPECT_FALSE(safety.engaged());
  EXPECT_EQ(counters.waiting_to_engage, 5u);
  // The command falls below the threshold: engaged, then each tick ramps by T / ramp_time.
  safety.Filter(Vector3d(0, 0, 0.05), &tau, Vector3d::Zero(), kT, &counters);
  EXPECT_TRUE(safety.engaged());
  double previous = 0;
  for (int i = 1; i <= 10; ++i) {
    const Vector3d out = safety.Filter(Vector3d(0, 0, 0.5), &tau, Vector3d::Zero(), kT, &counters);
    EXPECT_NEAR(out.z(), 0.5 * std::min(1.0, i * 0.1), 1e-12) << i;
    EXPECT_GE(out.z(), previous);
    previous = out.z();
  }
  const Vector3d out = safety.Filter(Vector3d(0, 0, 0.5), &tau, Vector3d::Zero(), kT, &counters);
  EXPECT_DOUBLE_EQ(out.z(), 0.5);
  EXPECT_EQ(counters.errors(), 0u);
}

TEST(ForceSafety, RefusesForceAboveLimitAndReengages) {
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Engage(&safety, &counters);
  Vector3d tau = Vector3d::Zero();
  // Below the limit passes unchanged (small steps so the impulse check stays quiet).
  for (double f = 0; f <= 2.9; f += 0.1) {
    EXPECT_NEAR(safety.Filter(Vector3d(f, 0, 0), &tau, Vector3d::Zero(), kT, &counters).x(), f,
                1e-12);
  }
  const Vector3d out = safety.Filter(Vector3d(3.05, 0, 0), &tau, Vector3d::Zero(), kT, &counters);
  EXPECT_EQ(out.norm(), 0.0);
  EXPECT_EQ(counters.exceeded_max_force, 1u);
  EXPECT_FALSE(safety.engaged());
  // Back under the limit but above the threshold: still zero until the command gets small.
  EXPECT_EQ(safety.Filter(Vector3d(1, 0, 0), &tau, Vector3d::Zero(), kT, &counters).norm(), 0.0);
  safety.Filter(Vector3d::Zero(), &tau, Vector3d::Zero(), kT, &counters);
  EXPECT_TRUE(safety.engaged());
}

TEST(ForceSafety, ClampModeScalesInstead) {
  SafetyLimits limits = TestLimits();
  limits.clamp_max_force = true;
  limits.max_force_step = 0;
  ForceSafety safety(limits);
  DeviceCounters counters;
  Engage(&safety, &counters);
  Vector3d tau = Vector3d::Zero();
  const Vector3d out = safety.Filter(Vector3d(0, 30, 40), &tau, Vector3d::Zero(), kT, &counters);
  EXPECT_NEAR(out.norm(), 3.0, 1e-12);
  EXPECT_NEAR(out.y() / out.z(), 0.75, 1e-12);
  EXPECT_EQ(counters.clamped_force, 1u);
  EXPECT_EQ(counters.errors(), 0u);
}

TEST(ForceSafety, RefusesImpulseAndFastMotion) {
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Engage(&safety, &counters);
  Vector3d tau = Vector3d::Zero();
  EXPECT_EQ(safety.Filter(Vector3d(0, 0, 1.5), &tau, Vector3d::Zero(), kT, &counters).norm(), 0.0);
  EXPECT_EQ(counters.exceeded_force_impulse, 1u);

  Engage(&safety, &counters);
  safety.Filter(Vector3d(0, 0, 0.05), &tau, Vector3d::Zero(), kT, &counters);
  const Vector3d fast(600, 0, 0);
  EXPECT_EQ(safety.Filter(Vector3d(0, 0, 0.05), &tau, fast, kT, &counters).norm(), 0.0);
  EXPECT_EQ(counters.exceeded_max_velocity, 1u);
  // Zero force while fast is no violation.
  Engage(&safety, &counters);
  safety.Filter(Vector3d::Zero(), &tau, fast, kT, &counters);
  EXPECT_EQ(counters.exceeded_max_velocity, 1u);
}

TEST(ForceSafety, NanOrInfZeroesAndCounts) {
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Engage(&safety, &counters);
  Vector3d tau(1, 2, 3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(safety.Filter(Vector3d(nan, 0, 0), &tau, Vector3d::Zero(), kT, &counters).norm(), 0.0);
  EXPECT_EQ(tau.norm(), 0.0);
  tau = Vector3d(std::numeric_limits<double>::infinity(), 0, 0);
  EXPECT_EQ(safety.Filter(Vector3d::Zero(), &tau, Vector3d::Zero(), kT, &counters).norm(), 0.0);
  EXPECT_EQ(counters.nan_commands, 2u);
}

TEST(ForceSafety, TorqueZeroedWithoutTorqueOutput) {
  ForceSafety safety(TestLimits());  // max_torque 0
  DeviceCounters counters;
  Engage(&safety, &counters);
  Vector3d tau(5, 0, 0);
  safety.Filter(Vector3d::Zero(), &tau, Vector3d::Zero(), kT, &counters);
  EXPECT_EQ(tau.norm(), 0.0);
}

TEST(ForceSafety, ContinuousForceHeldByThermalLimit) {
  SafetyLimits limits = TestLimits();
  limits.max_continuous_force = 1.0;
  limits.thermal_time_constant = 0.5;
  ForceSafety safety(limits);
  DeviceCounters counters;
  Engage(&safety, &counters);
  Vector3d tau = Vector3d::Zero();
  Vector3d out;
  // Ramp the command to 2.5 N and hold it for 3 s: peaks pass at first, then the RMS is held.
  for (int i = 0; i <= 25; ++i) {
    out = safety.Filter(Vector3d(0.1 * i, 0, 0), &tau, Vector3d::Zero(), kT, &counters);
  }
  EXPECT_NEAR(out.x(), 2.5, 1e-12);
  for (int i = 0; i < 3000; ++i) {
    out = safety.Filter(Vector3d(2.5, 0, 0), &tau, Vector3d::Zero(), kT, &counters);
  }
  EXPECT_NEAR(out.x(), 1.0, 1e-6);
  EXPECT_GT(counters.thermal_limited, 0u);
  EXPECT_EQ(counters.errors(), 0u);
  // Resting at zero force (here: refused, then disengaged) cools it: full force is back.
  safety.Filter(Vector3d(5, 0, 0), &tau, Vector3d::Zero(), kT, &counters);
  for (int i = 0; i < 5000; ++i)
    safety.Filter(Vector3d::Zero(), &tau, Vector3d::Zero(), kT, &counters);
  for (int i = 0; i <= 25; ++i) {
    out = safety.Filter(Vector3d(0.1 * i, 0, 0), &tau, Vector3d::Zero(), kT, &counters);
  }
  EXPECT_NEAR(out.x(), 2.5, 1e-12);
}

}  // namespace
}  // namespace superz
