#include "devices/haptic_device.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "devices/velocity_estimator.h"

namespace superz {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// Moves at a constant velocity and spin and reports no velocity: the base class must estimate it.
class ConstantMotionDevice : public HapticDevice {
 public:
  ConstantMotionDevice(const Vector3d& v, const Vector3d& w)
      : HapticDevice(TouchPreset().spec, SafetyLimits::FromPreset(TouchPreset())), v_(v), w_(w) {}
  Vector3d last_force = Vector3d::Zero();

 protected:
  bool DoStep(double T, const Vector3d& f_W, const Vector3d&, DeviceState* state,
              DeviceCounters*) override {
    last_force = f_W;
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
  device.CommandForce(Vector3d(0, 0, 0.05));
  device.Step(1e-3);
  EXPECT_TRUE(device.safety().engaged());
  device.CommandForce(Vector3d(0, 0, 10.0));  // above Touch's 3.3 N
  device.Step(1e-3);
  EXPECT_EQ(device.last_force.norm(), 0.0);
  EXPECT_EQ(device.output_force().norm(), 0.0);
  EXPECT_EQ(device.counters().exceeded_max_force, 1u);
  device.CommandForce(Vector3d(std::nan(""), 0, 0));
  device.Step(1e-3);
  EXPECT_EQ(device.counters().nan_commands, 1u);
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
