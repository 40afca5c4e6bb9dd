#include "superz/devices/haptic_device.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "superz/devices/velocity_estimator.h"

namespace superz {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// Moves at a constant velocity and spin and reports no velocity: the base class must estimate it.
class ConstantMotionDevice : public HapticDevice {
 public:
  ConstantMotionDevice(const Vector3d& v, const Vector3d& w,
                       const DevicePreset& preset = TouchPreset())
      : HapticDevice(preset.spec, SafetyLimits::FromPreset(preset)), v_(v), w_(w) {}
  Vector3d last_force = Vector3d::Zero();
  Vector3d last_torque = Vector3d::Zero();

 protected:
  bool DoStep(double T, const Vector3d& f_W, const Vector3d& tau_W, DeviceState* state,
              DeviceCounters*) override {
    last_force = f_W;
    last_torque = tau_W;
    state->p_WD += v_ * T;
    const double angle = w_.norm() * T;
    if (angle > 0) state->R_WD = Eigen::AngleAxisd(angle, w_.normalized()) * state->R_WD;
    return false;
  }

 private:
  Vector3d v_, w_;
};

TEST(HapticDevice, VelocityFromFiniteDifference) {
  ConstantMotionDevice device(Vector3d(10, -20, 5), Vector3d(0, 0, 2.0));
  device.Open();
  for (int i = 0; i < 20; ++i) device.Step(1e-3);
  EXPECT_NEAR(device.time(), 0.02, 1e-15);
  EXPECT_NEAR((device.linear_velocity() - Vector3d(10, -20, 5)).norm(), 0, 1e-9);
  EXPECT_NEAR((device.angular_velocity() - Vector3d(0, 0, 2.0)).norm(), 0, 1e-9);
  EXPECT_NEAR((device.position() - Vector3d(0.2, -0.4, 0.1)).norm(), 0, 1e-12);
}

TEST(HapticDevice, ClosedDeviceDoesNotStep) {
  ConstantMotionDevice device(Vector3d(1, 0, 0), Vector3d::Zero());
  device.Step(1e-3);
  EXPECT_EQ(device.time(), 0.0);
  device.Open();
  device.Step(1e-3);
  device.Step(std::numeric_limits<double>::quiet_NaN());
  device.Step(-1.0);
  EXPECT_EQ(device.counters().steps, 1u);
  device.Close();
  device.Step(1e-3);
  EXPECT_EQ(device.counters().steps, 1u);
}

TEST(HapticDevice, CommandsPassTheSafetyChecks) {
  ConstantMotionDevice device(Vector3d::Zero(), Vector3d::Zero());
  device.Open();
  // Above the Touch's 3.3 N from the first tick: the hold-off, the ramp, then saturated.
  device.CommandForce(Vector3d(0, 0, 10.0));
  device.Step(1e-3);
  EXPECT_EQ(device.output_force().norm(), 0.0);
  EXPECT_FALSE(device.safety().engaged());
  for (int i = 0; i < 200; ++i) device.Step(1e-3);
  EXPECT_TRUE(device.safety().engaged());
  EXPECT_EQ(device.output_force().norm(), 3.3);
  EXPECT_EQ(device.last_force, device.output_force());
  EXPECT_GT(device.counters().saturated, 0u);
  EXPECT_GT(device.counters().held_off, 0u);
  EXPECT_EQ(device.counters().errors(), 0u);
  device.CommandForce(Vector3d(std::nan(""), 0, 0));
  device.Step(1e-3);
  EXPECT_EQ(device.output_force().norm(), 0.0);
  EXPECT_EQ(device.counters().nan_commands, 1u);
  EXPECT_EQ(device.counters().errors(), 1u);
}

TEST(HapticDevice, MissedDeadlineZeroesTheNextTickAndCounts) {
  DevicePreset with_torque = TouchPreset();
  with_torque.spec.max_torque = 100;  // N·mm
  ConstantMotionDevice device(Vector3d::Zero(), Vector3d::Zero(), with_torque);
  device.MissedDeadline();  // closed: ignored
  device.Open();
  device.CommandForce(Vector3d(0, 1.0, 0), Vector3d(0, 0, 5));
  for (int i = 0; i < 200; ++i) device.Step(1e-3);
  EXPECT_NEAR(device.output_force().y(), 1.0, 1e-15);
  EXPECT_EQ(device.last_torque.z(), 5.0);
  device.MissedDeadline();
  EXPECT_EQ(device.counters().missed_deadlines, 1u);
  device.Step(1e-3);
  EXPECT_EQ(device.output_force().norm(), 0.0);
  EXPECT_EQ(device.last_force.norm(), 0.0);
  EXPECT_EQ(device.last_torque.norm(), 0.0);
  // One tick only: the force is back at the next (within the Touch's 1.65 N slew a tick).
  device.Step(1e-3);
  EXPECT_NEAR(device.output_force().y(), 1.0, 1e-15);
  EXPECT_EQ(device.last_torque.z(), 5.0);
  EXPECT_TRUE(device.safety().engaged());
  EXPECT_EQ(device.counters().missed_deadlines, 1u);
  EXPECT_EQ(device.counters().errors(), 1u);
}

// Reports a NaN position on the ticks listed, the constant pose otherwise.
class GlitchingDevice : public HapticDevice {
 public:
  GlitchingDevice() : HapticDevice(TouchPreset().spec, SafetyLimits::FromPreset(TouchPreset())) {}
  int tick = 0;
  int bad_tick = -1;
  Vector3d last_force = Vector3d::Zero();

 protected:
  bool DoStep(double, const Vector3d& f_W, const Vector3d&, DeviceState* state,
              DeviceCounters*) override {
    last_force = f_W;
    state->p_WD =
        tick == bad_tick ? Vector3d(std::nan(""), 0, 0) : Vector3d(1, 2, 3 + 0.001 * tick);
    ++tick;
    return false;
  }
};

TEST(HapticDevice, NanPoseKeepsTheLastGoodPoseAndZeroesTheNextTick) {
  GlitchingDevice device;
  device.bad_tick = 300;
  device.Open();
  device.CommandForce(Vector3d(0.5, 0, 0));
  for (int i = 0; i < 300; ++i) device.Step(1e-3);
  const Vector3d good = device.position();
  EXPECT_NEAR(device.output_force().x(), 0.5, 1e-15);
  device.Step(1e-3);  // senses NaN
  EXPECT_EQ(device.counters().nan_poses, 1u);
  EXPECT_EQ(device.position(), good);
  EXPECT_TRUE(device.linear_velocity().allFinite());
  EXPECT_EQ(device.tick_velocity(), Vector3d::Zero());
  device.Step(1e-3);  // the force computed from the kept pose is stale: zero
  EXPECT_EQ(device.last_force.norm(), 0.0);
  EXPECT_TRUE(device.position().allFinite());
  device.Step(1e-3);
  EXPECT_NEAR(device.last_force.x(), 0.5, 1e-15);
  EXPECT_EQ(device.counters().nan_poses, 1u);
  EXPECT_EQ(device.counters().errors(), 1u);
  EXPECT_TRUE(device.linear_velocity().allFinite());
}

TEST(HapticDevice, TickVelocityIsTheLastTicksMeanVelocity) {
  ConstantMotionDevice device(Vector3d(10, -20, 5), Vector3d::Zero());
  device.Open();
  EXPECT_EQ(device.tick_velocity(), Vector3d::Zero());
  device.Step(1e-3);
  EXPECT_NEAR((device.tick_velocity() - Vector3d(10, -20, 5)).norm(), 0, 1e-9);
}

TEST(DeviceCounters, ForEachNamesEveryCounter) {
  DeviceCounters counters;
  std::set<std::string> names;
  std::uint64_t sum = 0;
  int fields = 0;
  counters.ForEach([&](const char* name, std::uint64_t v) {
    EXPECT_EQ(v, 0u) << name;
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
    ++fields;
  });
  // Every std::uint64_t of the struct is listed: none added without a name.
  EXPECT_EQ(fields * sizeof(std::uint64_t), sizeof(DeviceCounters));
  counters.nan_commands = 1;
  counters.nan_poses = 2;
  counters.velocity_trips = 4;
  counters.missed_deadlines = 8;
  counters.saturated = 16;
  counters.slew_limited = 32;
  counters.thermal_limited = 64;
  counters.held_off = 128;
  counters.reengagements = 256;
  counters.workspace_contacts = 512;
  counters.bad_targets = 1024;
  counters.steps = 2048;
  counters.ForEach([&](const char*, std::uint64_t v) { sum += v; });
  EXPECT_EQ(sum, 4095u);
  EXPECT_EQ(counters.errors(), 15u);  // only the four real errors
  EXPECT_TRUE(names.count("saturated"));
  EXPECT_TRUE(names.count("missed_deadlines"));
}

TEST(NullDevice, StaysPutAndOutputsNothing) {
  NullDevice device;
  EXPECT_EQ(device.spec().name, "null");
  device.Open();
  EXPECT_TRUE(device.is_open());
  for (int i = 0; i < 10; ++i) {
    device.CommandForce(Vector3d(0, 0, 0.01 * i));
    device.Step(1e-3);
  }
  EXPECT_EQ(device.position(), Vector3d::Zero());
  EXPECT_TRUE(device.rotation().isApprox(Quaterniond::Identity()));
  EXPECT_EQ(device.linear_velocity(), Vector3d::Zero());
  EXPECT_EQ(device.buttons(), 0u);
  EXPECT_EQ(device.output_force(), Vector3d::Zero());
  EXPECT_EQ(device.counters().steps, 10u);
  device.Close();
  EXPECT_FALSE(device.is_open());
}

TEST(VelocityEstimator, WindowSmoothsQuantisation) {
  // Quantised positions of a constant 30 mm/s motion: a wider window is closer on average.
  const double q = 0.055, v = 30.0, T = 1e-3;
  double error1 = 0, error8 = 0;
  VelocityEstimator narrow(1), wide(8);
  for (int i = 0; i < 400; ++i) {
    const Vector3d p(std::round(v * i * T / q) * q, 0, 0);
    narrow.Push(i * T, p, Quaterniond::Identity());
    wide.Push(i * T, p, Quaterniond::Identity());
    if (i >= 8) {
      error1 += std::abs(narrow.linear().x() - v);
      error8 += std::abs(wide.linear().x() - v);
    }
  }
  EXPECT_LT(error8, 0.3 * error1);
}

TEST(VelocityEstimator, IgnoresNonIncreasingTimeAndResets) {
  VelocityEstimator estimator(4);
  estimator.Push(0.0, Vector3d::Zero(), Quaterniond::Identity());
  estimator.Push(0.1, Vector3d(1, 0, 0), Quaterniond::Identity());
  estimator.Push(0.1, Vector3d(100, 0, 0), Quaterniond::Identity());
  EXPECT_NEAR(estimator.linear().x(), 10.0, 1e-12);
  estimator.Reset();
  EXPECT_EQ(estimator.linear(), Vector3d::Zero());
}

}  // namespace
}  // namespace superz
