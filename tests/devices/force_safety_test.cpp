#include "superz/devices/force_safety.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace superz {
namespace {

using Eigen::Vector3d;

constexpr double kT = 1e-3;
const Vector3d kAtRest = Vector3d::Zero();

SafetyLimits TestLimits() {
  SafetyLimits limits;
  limits.max_force = 3.0;
  limits.max_force_step = 1.0;
  limits.max_velocity = 500.0;
  limits.engage_hold_off = 0.005;  // five ticks
  limits.ramp_time = 0.01;         // ten ticks
  limits.max_continuous_force = 0;
  return limits;
}

// Runs the hold-off and the ramp with a zero command: full gain afterwards.
void Engage(ForceSafety* safety, DeviceCounters* counters) {
  Vector3d tau = Vector3d::Zero();
  for (int i = 0; i < 20; ++i) safety->Filter(Vector3d::Zero(), &tau, kAtRest, kT, counters);
  ASSERT_TRUE(safety->engaged());
  ASSERT_DOUBLE_EQ(safety->ramp_gain(), 1.0);
}

// Holds the command f for n ticks at rest; returns the last output.
Vector3d Hold(ForceSafety* safety, const Vector3d& f, int n, DeviceCounters* counters) {
  Vector3d tau = Vector3d::Zero();
  Vector3d out = Vector3d::Zero();
  for (int i = 0; i < n; ++i) out = safety->Filter(f, &tau, kAtRest, kT, counters);
  return out;
}

TEST(ForceSafety, HoldsOffThenRampsWhileTheCommandIsLarge) {
  // Start in contact: the command is large from the first tick and never falls. The force must
  // still come, after the hold-off, through the ramp.
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Vector3d tau = Vector3d::Zero();
  for (int i = 0; i < 5; ++i) {
    EXPECT_FALSE(safety.engaged());
    EXPECT_EQ(safety.Filter(Vector3d(0, 0, 2.0), &tau, kAtRest, kT, &counters).norm(), 0.0) << i;
  }
  EXPECT_EQ(counters.held_off, 5u);
  // The hold-off is over: the ramp starts at zero and rises by T / ramp_time a tick.
  double previous = 0;
  for (int i = 0; i <= 12; ++i) {
    const Vector3d out = safety.Filter(Vector3d(0, 0, 2.0), &tau, kAtRest, kT, &counters);
    EXPECT_TRUE(safety.engaged());
    EXPECT_NEAR(out.z(), 2.0 * std::min(1.0, 0.1 * i), 1e-12) << i;
    EXPECT_GE(out.z(), previous);
    previous = out.z();
  }
  EXPECT_EQ(Hold(&safety, Vector3d(0, 0, 2.0), 1, &counters).z(), 2.0);
  EXPECT_EQ(counters.held_off, 5u);
  EXPECT_EQ(counters.reengagements, 0u);  // the first engagement is no re-engagement
  EXPECT_EQ(counters.slew_limited, 0u);   // the ramp is gentler than the slew limit
  EXPECT_EQ(counters.errors(), 0u);
}

TEST(ForceSafety, SaturatesAtTheLimitExactly) {
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Engage(&safety, &counters);
  // Below the limit passes unchanged (small steps, so the slew limit stays quiet).
  for (double f = 0; f <= 2.9; f += 0.1) {
    EXPECT_NEAR(Hold(&safety, Vector3d(f, 0, 0), 1, &counters).x(), f, 1e-12);
  }
  EXPECT_EQ(counters.saturated, 0u);
  // Ten times the limit: never refused, saturated to exactly max_force.
  const Vector3d out = Hold(&safety, Vector3d(30.0, 0, 0), 3, &counters);
  EXPECT_EQ(out.norm(), 3.0);
  EXPECT_EQ(out.x(), 3.0);
  EXPECT_EQ(counters.saturated, 3u);
  EXPECT_TRUE(safety.engaged());
  EXPECT_EQ(counters.errors(), 0u);
  // In any direction: the norm is at the limit, never one rounding step above it.
  const Vector3d oblique = Hold(&safety, Vector3d(0, 30, 40), 10, &counters);
  EXPECT_LE(oblique.norm(), 3.0);
  EXPECT_NEAR(oblique.norm(), 3.0, 1e-14);
  EXPECT_NEAR(oblique.y() / oblique.z(), 0.75, 1e-12);
  EXPECT_EQ(counters.errors(), 0u);
}

TEST(SaturateForce, NormNeverAboveTheLimit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_real_distribution<double> log_scale(0, 12);
  int at_limit = 0;
  for (double max_force : {3.3, 8.0, 12.0, 0.1, 1.0 / 3.0}) {
    for (int i = 0; i < 20000; ++i) {
      const Vector3d f = Vector3d(unit(rng), unit(rng), unit(rng)).normalized() * max_force *
                         std::pow(10.0, log_scale(rng) / 4);  // 1× to 1000× the limit
      const Vector3d out = SaturateForce(f, max_force);
      ASSERT_LE(out.norm(), max_force) << f.transpose();
      ASSERT_GE(out.norm(), max_force * (1 - 1e-14)) << f.transpose();
      ASSERT_NEAR(out.normalized().dot(f.normalized()), 1.0, 1e-14);
      if (out.norm() == max_force) ++at_limit;
    }
  }
  EXPECT_GT(at_limit, 50000);  // most land on it exactly
  // Below the limit: unchanged. Components whose squares overflow: still the direction.
  EXPECT_EQ(SaturateForce(Vector3d(1, 2, 0), 3.3), Vector3d(1, 2, 0));
  const Vector3d huge = SaturateForce(Vector3d(1e300, 1e300, 0), 2.0);
  EXPECT_LE(huge.norm(), 2.0);
  EXPECT_NEAR(huge.x(), std::sqrt(2.0), 1e-12);
}

TEST(ForceSafety, SlewLimitsAStiffnessJumpWithoutATrip) {
  // In contact at 0.5 mm, the wall's stiffness jumps from 0.1 to 5 N/mm: 0.05 N to 2.5 N.
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Engage(&safety, &counters);
  EXPECT_NEAR(Hold(&safety, Vector3d(0, 0.05, 0), 5, &counters).y(), 0.05, 1e-15);
  Vector3d tau = Vector3d::Zero();
  const double expected[] = {1.05, 2.05, 2.5, 2.5};
  for (double e : expected) {
    const Vector3d out = safety.Filter(Vector3d(0, 2.5, 0), &tau, kAtRest, kT, &counters);
    EXPECT_NEAR(out.y(), e, 1e-12);
    EXPECT_TRUE(safety.engaged());
  }
  EXPECT_EQ(counters.slew_limited, 2u);
  EXPECT_EQ(counters.velocity_trips, 0u);
  EXPECT_EQ(counters.errors(), 0u);
  // Down again is slewed too: a release is not a step either.
  EXPECT_NEAR(Hold(&safety, Vector3d::Zero(), 1, &counters).y(), 1.5, 1e-12);
  EXPECT_EQ(counters.slew_limited, 3u);
}

TEST(ForceSafety, VelocityTripThenReengagesWithTheRamp) {
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Engage(&safety, &counters);
  Vector3d tau(1, 1, 1);
  EXPECT_NEAR(Hold(&safety, Vector3d(1, 0, 0), 3, &counters).x(), 1.0, 1e-15);
  // Zero force while fast is no trip.
  const Vector3d fast(600, 0, 0);
  EXPECT_EQ(safety.Filter(Vector3d::Zero(), &tau, fast, kT, &counters).norm(), 0.0);
  EXPECT_EQ(counters.velocity_trips, 0u);
  // A force while fast trips: zero at once (no slew), torque too, and a hold-off.
  EXPECT_EQ(safety.Filter(Vector3d(1, 0, 0), &tau, fast, kT, &counters).norm(), 0.0);
  EXPECT_EQ(tau.norm(), 0.0);
  EXPECT_EQ(counters.velocity_trips, 1u);
  EXPECT_FALSE(safety.engaged());
  // Slow again: four more ticks of hold-off (the trip's tick was the first), then the ramp.
  const std::uint64_t held = counters.held_off;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(Hold(&safety, Vector3d(1, 0, 0), 1, &counters).norm(), 0.0) << i;
  }
  EXPECT_EQ(counters.held_off, held + 4);
  EXPECT_EQ(counters.reengagements, 0u);
  for (int i = 0; i <= 10; ++i) {
    EXPECT_NEAR(Hold(&safety, Vector3d(1, 0, 0), 1, &counters).x(), 0.1 * i, 1e-12) << i;
  }
  EXPECT_EQ(counters.reengagements, 1u);
  EXPECT_EQ(counters.slew_limited, 0u);
  // Still fast when the hold-off ends: it trips again, and re-engages again afterwards.
  safety.Filter(Vector3d(1, 0, 0), &tau, fast, kT, &counters);
  for (int i = 0; i < 5; ++i) safety.Filter(Vector3d(1, 0, 0), &tau, fast, kT, &counters);
  EXPECT_EQ(counters.velocity_trips, 3u);
  EXPECT_EQ(counters.reengagements, 2u);
  EXPECT_EQ(counters.errors(), 3u);
}

TEST(ForceSafety, NanCommandIsZeroForOneTickThenReturnsSmoothly) {
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Engage(&safety, &counters);
  EXPECT_NEAR(Hold(&safety, Vector3d(0, 0, 2.5), 5, &counters).z(), 2.5, 1e-15);
  Vector3d tau(1, 2, 3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(safety.Filter(Vector3d(nan, 0, 0), &tau, kAtRest, kT, &counters).norm(), 0.0);
  EXPECT_EQ(tau.norm(), 0.0);
  EXPECT_EQ(counters.nan_commands, 1u);
  EXPECT_TRUE(safety.engaged());  // no trip, no hold-off
  // Back at the slew rate from zero, not at once.
  EXPECT_NEAR(Hold(&safety, Vector3d(0, 0, 2.5), 1, &counters).z(), 1.0, 1e-12);
  EXPECT_NEAR(Hold(&safety, Vector3d(0, 0, 2.5), 1, &counters).z(), 2.0, 1e-12);
  EXPECT_NEAR(Hold(&safety, Vector3d(0, 0, 2.5), 1, &counters).z(), 2.5, 1e-12);
  // An infinite torque is a bad command as well.
  tau = Vector3d(std::numeric_limits<double>::infinity(), 0, 0);
  EXPECT_EQ(safety.Filter(Vector3d(0, 0, 2.5), &tau, kAtRest, kT, &counters).norm(), 0.0);
  EXPECT_EQ(counters.nan_commands, 2u);
  EXPECT_EQ(counters.errors(), 2u);
  EXPECT_EQ(counters.velocity_trips + counters.reengagements, 0u);
}

TEST(ForceSafety, ZeroTickKeepsTheSlewMemory) {
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Engage(&safety, &counters);
  EXPECT_NEAR(Hold(&safety, Vector3d(2.5, 0, 0), 5, &counters).x(), 2.5, 1e-15);
  safety.ZeroTick(kT);
  EXPECT_EQ(safety.last_output().norm(), 0.0);
  EXPECT_NEAR(Hold(&safety, Vector3d(2.5, 0, 0), 1, &counters).x(), 1.0, 1e-12);
  EXPECT_EQ(counters.errors(), 0u);  // the caller counts why it zeroed the tick
}

TEST(ForceSafety, TorqueZeroedWithoutTorqueOutputAndScaledWithIt) {
  ForceSafety safety(TestLimits());  // max_torque 0
  DeviceCounters counters;
  Engage(&safety, &counters);
  Vector3d tau(5, 0, 0);
  safety.Filter(Vector3d::Zero(), &tau, kAtRest, kT, &counters);
  EXPECT_EQ(tau.norm(), 0.0);

  SafetyLimits limits = TestLimits();
  limits.max_torque = 20.0;
  ForceSafety with_torque(limits);
  Engage(&with_torque, &counters);
  tau = Vector3d(0, 30, 40);
  with_torque.Filter(Vector3d::Zero(), &tau, kAtRest, kT, &counters);
  EXPECT_LE(tau.norm(), 20.0);
  EXPECT_NEAR(tau.y(), 12.0, 1e-12);
}

TEST(ForceSafety, ThermalLimitIsSmoothAndReachesTheContinuousForce) {
  SafetyLimits limits = TestLimits();
  limits.max_continuous_force = 1.0;
  limits.thermal_time_constant = 0.5;
  limits.thermal_gain_time_constant = 0.5;
  ForceSafety safety(limits);
  DeviceCounters counters;
  Engage(&safety, &counters);
  Vector3d out;
  // Ramp the command to 2.5 N: peaks pass at first.
  for (int i = 0; i <= 25; ++i) out = Hold(&safety, Vector3d(0.1 * i, 0, 0), 1, &counters);
  EXPECT_NEAR(out.x(), 2.5, 1e-12);
  // Hold it for 10 s: the output falls to the continuous force, never by more than 1% a tick
  // and never below it (no undershoot), and stays there.
  double previous = out.x();
  double largest_drop = 0, lowest = previous;
  for (int i = 0; i < 10000; ++i) {
    out = Hold(&safety, Vector3d(2.5, 0, 0), 1, &counters);
    largest_drop = std::max(largest_drop, (previous - out.x()) / previous);
    lowest = std::min(lowest, out.x());
    previous = out.x();
  }
  EXPECT_LT(largest_drop, 0.01);
  EXPECT_GT(lowest, 1.0 - 1e-6);
  EXPECT_NEAR(out.x(), 1.0, 1e-4);
  EXPECT_NEAR(safety.thermal_gain(), 0.4, 1e-4);
  EXPECT_GT(counters.thermal_limited, 9000u);
  EXPECT_EQ(counters.errors(), 0u);
  // Resting at zero force cools it: the gain comes back to 1 and full force with it.
  Hold(&safety, Vector3d::Zero(), 3, &counters);  // slewed down to zero
  Hold(&safety, Vector3d::Zero(), 8000, &counters);
  EXPECT_EQ(safety.thermal_gain(), 1.0);
  const std::uint64_t limited = counters.thermal_limited;
  for (int i = 0; i <= 25; ++i) out = Hold(&safety, Vector3d(0.1 * i, 0, 0), 1, &counters);
  EXPECT_NEAR(out.x(), 2.5, 1e-12);
  EXPECT_EQ(counters.thermal_limited, limited);
}

TEST(ForceSafety, TouchThermalLimitNoLongerCutsInOneTick) {
  // The Touch's figures: 2.22 N held against its 0.88 N continuous force (5 s window).
  SafetyLimits limits = SafetyLimits::FromPreset(TouchPreset());
  ForceSafety safety(limits);
  DeviceCounters counters;
  Hold(&safety, Vector3d(0, 0, 2.22), 200, &counters);  // hold-off and ramp
  double previous = Hold(&safety, Vector3d(0, 0, 2.22), 1, &counters).z();
  EXPECT_NEAR(previous, 2.22, 1e-12);
  double largest_drop = 0;
  Vector3d out;
  for (int i = 0; i < 60000; ++i) {
    out = Hold(&safety, Vector3d(0, 0, 2.22), 1, &counters);
    largest_drop = std::max(largest_drop, previous - out.z());
    previous = out.z();
  }
  EXPECT_LT(largest_drop, 0.01 * 2.22);
  EXPECT_NEAR(out.z(), 0.88, 0.01);
  EXPECT_GT(counters.thermal_limited, 0u);
  EXPECT_EQ(counters.errors(), 0u);
}

TEST(ForceSafety, NoneChecksNothing) {
  ForceSafety safety(SafetyLimits::None());
  DeviceCounters counters;
  Vector3d tau(1e6, 0, 0);
  const Vector3d out = safety.Filter(Vector3d(1e6, 0, 0), &tau, Vector3d(1e9, 0, 0), kT, &counters);
  EXPECT_EQ(out.x(), 1e6);  // from the first tick: no hold-off, no ramp
  EXPECT_EQ(tau.x(), 1e6);
  EXPECT_EQ(counters.held_off + counters.saturated + counters.errors(), 0u);
}

TEST(ForceSafety, ResetHoldsOffAgain) {
  ForceSafety safety(TestLimits());
  DeviceCounters counters;
  Engage(&safety, &counters);
  EXPECT_NEAR(Hold(&safety, Vector3d(1, 0, 0), 1, &counters).x(), 1.0, 1e-15);
  safety.Reset();
  EXPECT_FALSE(safety.engaged());
  EXPECT_EQ(safety.ramp_gain(), 0.0);
  EXPECT_EQ(Hold(&safety, Vector3d(1, 0, 0), 1, &counters).norm(), 0.0);
}

}  // namespace
}  // namespace superz
