#include "devices/virtual_device.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace superz {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kT = 1e-3;

// A bare mechanism for stability tests: no hand, no end stop, exact encoders, no force limits.
DevicePreset BarePreset(double mass_kg, double damping) {
  DevicePreset preset;
  preset.spec.name = "bare";
  preset.spec.max_force = 1e9;
  preset.spec.damping = damping;
  preset.mass = mass_kg;
  return preset;
}

// Energy of a mass on a sampled spring K after 2 s, from 1 mm displacement, relative to the start.
double SpringEnergyGrowth(double K, double b) {
  VirtualDeviceOptions options;
  options.preset = BarePreset(0.05, b);
  VirtualDevice device(options, SafetyLimits::None());
  device.set_hand_attached(false);
  device.PlaceAt(Vector3d(1, 0, 0), Quaterniond::Identity());
  device.Open();
  const double m = 0.05 * kKilogram;
  auto energy = [&] {
    const DeviceDynamics& d = device.dynamics();
    return 0.5 * m * d.velocity().squaredNorm() + 0.5 * K * d.position().squaredNorm();
  };
  const double e0 = energy();
  for (int i = 0; i < 2000; ++i) {
    device.CommandForce(-K * device.position());  // penalty from the sensed position (ZOH)
    device.Step(kT);
  }
  return energy() / e0;
}

TEST(VirtualDevice, ColgateBoundaryOfSampledWall) {
  const double K = 1.0;  // N/mm
  const double critical = K * kT / 2;
  // Above b = K·T/2 the sampled spring loses energy; below it the zero-order hold pumps it in.
  EXPECT_LT(SpringEnergyGrowth(K, 2.0 * critical), 0.05);
  EXPECT_GT(SpringEnergyGrowth(K, 0.5 * critical), 20.0);
}

struct WallRun {
  double early_max_energy = 0;  // N·mm, first 0.5 s of the hold
  double late_max_energy = 0;   // N·mm, last 1 s
  double final_penetration = 0;
  double final_speed = 0;
  double max_output_force = 0;
  bool finite = true;
  DeviceCounters counters;
};

// The hand pushes the device into a wall y >= 0 of stiffness K (penalty force on the sensed
// position) to a target depth, then holds. Energy = kinetic + wall + hand spring.
WallRun PushIntoWall(const DevicePreset& preset, double K, double target_depth,
                     const SafetyLimits& limits) {
  VirtualDeviceOptions options;
  options.preset = preset;
  options.workspace_centre_W = Vector3d(0, -10, 0);
  VirtualDevice device(options, limits);
  device.PlaceAt(Vector3d(0, -5, 0), Quaterniond::Identity());
  device.Open();
  const double m = preset.mass * kKilogram;
  const double k_hand = options.hand.stiffness;
  WallRun run;
  const int approach = 1000, hold = 3000;
  for (int i = 0; i < approach + hold; ++i) {
    const double u = std::min(1.0, double(i) / approach);
    const double s = u * u * (3 - 2 * u);
    const Vector3d target(0, -5 + s * (5 + target_depth), 0);
    device.SetHandTarget(target);
    const double penetration_sensed = std::max(0.0, device.position().y());
    device.CommandForce(Vector3d(0, -K * penetration_sensed, 0));
    device.Step(kT);
    const DeviceDynamics& d = device.dynamics();
    const double pen = std::max(0.0, d.position().y());
    const double energy = 0.5 * m * d.velocity().squaredNorm() + 0.5 * K * pen * pen +
                          0.5 * k_hand * (target - d.position()).squaredNorm();
    run.finite = run.finite && std::isfinite(energy) && d.position().allFinite();
    run.max_output_force = std::max(run.max_output_force, device.output_force().norm());
    if (i >= approach && i < approach + 500) {
      run.early_max_energy = std::max(run.early_max_energy, energy);
    }
    if (i >= approach + hold - 1000) run.late_max_energy = std::max(run.late_max_energy, energy);
    run.final_penetration = pen;
    run.final_speed = d.velocity().norm();
  }
  run.counters = device.counters();
  return run;
}

TEST(VirtualDevice, WallAtMaxStiffnessStaysBounded) {
  for (const DevicePreset& preset : {TouchPreset(), FalconPreset(), Omega3Preset()}) {
    const double K = preset.spec.max_stiffness;
    const double depth = 2.0;
    const WallRun run = PushIntoWall(preset, K, depth, SafetyLimits::FromPreset(preset));
    const double k_hand = HandParams{}.stiffness;
    const double equilibrium = k_hand * depth / (K + k_hand);
    SCOPED_TRACE(preset.spec.name);
    EXPECT_TRUE(run.finite);
    EXPECT_LE(run.late_max_energy, run.early_max_energy + 1e-4);  // no growth
    EXPECT_NEAR(run.final_penetration, equilibrium, 2 * preset.encoder_resolution + 0.01);
    EXPECT_LT(run.final_speed, 5.0);
    EXPECT_EQ(run.counters.errors(), 0u);
    EXPECT_GT(run.max_output_force, 0.5 * K * equilibrium);  // the wall was really felt
  }
}

TEST(VirtualDevice, WallFarAboveTheLimitIsRefusedWithoutNan) {
  const DevicePreset touch = TouchPreset();
  const double K = 100 * touch.spec.max_stiffness;
  const WallRun refused = PushIntoWall(touch, K, 2.0, SafetyLimits::FromPreset(touch));
  EXPECT_TRUE(refused.finite);
  EXPECT_GT(refused.counters.errors(), 0u);
  EXPECT_LE(refused.max_output_force, touch.spec.max_force);

  SafetyLimits clamping = SafetyLimits::FromPreset(touch);
  clamping.clamp_max_force = true;
  const WallRun clamped = PushIntoWall(touch, K, 2.0, clamping);
  EXPECT_TRUE(clamped.finite);
  EXPECT_GT(clamped.counters.clamped_force + clamped.counters.errors(), 0u);
  EXPECT_LE(clamped.max_output_force, touch.spec.max_force * (1 + 1e-12));
}

TEST(VirtualDevice, EndStopHoldsTheWorkspace) {
  VirtualDeviceOptions options;
  options.preset = FalconPreset();
  options.workspace_centre_W = Vector3d(64, 64, 64);
  VirtualDevice device(options);
  device.Open();
  EXPECT_EQ(device.position(), Vector3d(64, 64, 64));
  device.SetHandTarget(Vector3d(64 + 100, 64, 64));
  for (int i = 0; i < 2000; ++i) device.Step(kT);
  EXPECT_NEAR((device.dynamics().position() - options.workspace_centre_W).norm(), 40.0, 1e-9);
  EXPECT_GT(device.counters().workspace_contacts, 0u);
}

TEST(VirtualDevice, EncodersQuantiseAndVelocityIsEstimated) {
  VirtualDeviceOptions options;
  options.preset = TouchPreset();
  VirtualDevice device(options);
  device.Open();
  const double q = options.preset.encoder_resolution;
  for (int i = 0; i < 1500; ++i) {
    device.SetHandTarget(Vector3d(20.0 * i * kT, 0, 0), Quaterniond::Identity(),
                         Vector3d(20, 0, 0));
    device.Step(kT);
    const double steps = device.position().x() / q;
    ASSERT_NEAR(steps, std::round(steps), 1e-9) << i;
  }
  EXPECT_NEAR(device.linear_velocity().x(), 20.0, 2.0);
  EXPECT_NEAR(device.position().x(), device.dynamics().position().x(), q / 2 + 1e-12);
}

TEST(VirtualDevice, BadTargetsAndCommandsAreCountedNotThrown) {
  VirtualDevice device;
  device.Open();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  device.SetHandTarget(Vector3d(nan, 0, 0));
  device.CommandForce(Vector3d(0, std::numeric_limits<double>::infinity(), 0));
  device.Step(kT);
  EXPECT_EQ(device.counters().bad_targets, 1u);
  EXPECT_EQ(device.counters().nan_commands, 1u);
  EXPECT_TRUE(device.position().allFinite());
  EXPECT_EQ(device.output_force(), Vector3d::Zero());
}

TEST(VirtualDevice, RotationFollowsTheHandAndButtonsPass) {
  VirtualDevice device;
  device.Open();
  const Quaterniond R(Eigen::AngleAxisd(0.3, Vector3d::UnitX()));
  device.SetHandTarget(Vector3d::Zero(), R, Vector3d::Zero(), 2u);
  device.Step(kT);
  EXPECT_NEAR(device.rotation().angularDistance(R), 0, 1e-12);
  EXPECT_EQ(device.buttons(), 2u);
}

TEST(VirtualDevice, BitReproducible) {
  auto run = [] {
    VirtualDevice device(VirtualDeviceOptions{FalconPreset(), Vector3d(1, 2, 3), {}, 10});
    device.Open();
    std::vector<double> xs;
    for (int i = 0; i < 500; ++i) {
      device.SetHandTarget(Vector3d(std::sin(0.01 * i) * 10, 2, 3));
      device.CommandForce(Vector3d(0, 0, -0.001 * (i % 50)));
      device.Step(kT);
      xs.push_back(device.dynamics().position().x());
      xs.push_back(device.dynamics().velocity().z());
    }
    return xs;
  };
  EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace superz
