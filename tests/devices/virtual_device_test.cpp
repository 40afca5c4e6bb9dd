#include "superz/devices/virtual_device.h"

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
  preset.spec.physical_damping = damping;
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

// A light grip: the hand's own damping far below the mechanism's, so that the wall's stability
// rests on the mechanism's physical damping, as Colgate's bound says (the default hand's
// 0.01 N·s/mm would keep walls 20× the rating passive by itself).
HandParams LightGrip() {
  HandParams hand;
  hand.damping = 1e-5;  // N·s/mm
  return hand;
}

// The hand pushes the device into a wall y >= 0 of stiffness K (penalty force on the sensed
// position) to a target depth, then holds. Energy = kinetic + wall + hand spring.
WallRun PushIntoWall(const DevicePreset& preset, double K, double target_depth,
                     const SafetyLimits& limits) {
  VirtualDeviceOptions options;
  options.preset = preset;
  options.hand = LightGrip();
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
    // The mechanism's friction holds it anywhere the wall and the hand differ by f_c or less.
    const double stiction = preset.spec.physical_friction / (K + k_hand);
    EXPECT_NEAR(run.final_penetration, equilibrium,
                2 * preset.spec.position_resolution + 0.01 + stiction);
    // At rest but for a limit cycle of about one encoder step at the contact's frequency.
    const double omega = std::sqrt((K + k_hand) / (preset.mass * kKilogram));  // rad/s
    EXPECT_LT(run.final_speed, omega * preset.spec.position_resolution + 1.0);
    EXPECT_EQ(run.counters.errors(), 0u);
    EXPECT_GT(run.max_output_force, 0.5 * K * equilibrium);  // the wall was really felt
  }
}

TEST(VirtualDevice, WallAboveTheColgateBoundRingsUp) {
  // The same push at three times the stiffest passive wall 2b/T gains energy that the push at
  // the rating does not: the test above can fail. (The motors' saturation bounds the ring.) The
  // bound is the viscous damping's: the mechanisms here have no friction, which takes 4·f_c·A
  // per cycle of amplitude A and holds small rings that the zero-order hold feeds.
  for (DevicePreset preset : {TouchPreset(), FalconPreset(), Omega3Preset()}) {
    preset.spec.physical_friction = 0;
    const double bound = 2 * preset.spec.physical_damping / kT;
    const WallRun rated =
        PushIntoWall(preset, preset.spec.max_stiffness, 2.0, SafetyLimits::None());
    const WallRun above = PushIntoWall(preset, 3 * bound, 2.0, SafetyLimits::None());
    SCOPED_TRACE(preset.spec.name);
    EXPECT_TRUE(above.finite);
    EXPECT_GT(above.late_max_energy, 2 * rated.late_max_energy);
    EXPECT_GT(above.late_max_energy, above.early_max_energy);
    EXPECT_GT(above.final_speed, 3 * rated.final_speed + 10);
  }
}

TEST(VirtualDevice, WallFarAboveTheLimitSaturatesWithoutNan) {
  // 100× the rated stiffness rings against the saturation; the force is never refused, never
  // above the limit, and nothing turns NaN.
  const DevicePreset touch = TouchPreset();
  const double K = 100 * touch.spec.max_stiffness;
  const WallRun run = PushIntoWall(touch, K, 2.0, SafetyLimits::FromPreset(touch));
  EXPECT_TRUE(run.finite);
  EXPECT_GT(run.counters.saturated, 0u);
  EXPECT_EQ(run.counters.nan_commands + run.counters.nan_poses, 0u);
  EXPECT_LE(run.max_output_force, touch.spec.max_force);
  EXPECT_EQ(run.max_output_force, touch.spec.max_force);
}

// The hand holds the device 1 mm inside a wall y >= 0 from before Open: the command is large
// from the first tick and never falls below any threshold.
TEST(VirtualDevice, StartInContactFeelsTheForceAfterTheRamp) {
  const DevicePreset touch = TouchPreset();
  const double K = touch.spec.max_stiffness;
  VirtualDeviceOptions options;
  options.preset = touch;
  VirtualDevice device(options);
  device.PlaceAt(Vector3d(0, 1, 0), Quaterniond::Identity());
  device.Open();
  const SafetyLimits& limits = device.safety().limits();
  const int hold_off = int(std::lround(limits.engage_hold_off / kT));
  const int ramp = int(std::lround(limits.ramp_time / kT));
  double max_during_hold_off = 0, final_force = 0;
  for (int i = 0; i < hold_off + ramp + 500; ++i) {
    device.SetHandTarget(Vector3d(0, 1, 0));
    device.CommandForce(Vector3d(0, -K * std::max(0.0, device.position().y()), 0));
    device.Step(kT);
    if (i < hold_off)
      max_during_hold_off = std::max(max_during_hold_off, device.output_force().norm());
    final_force = device.output_force().norm();
  }
  EXPECT_EQ(max_during_hold_off, 0.0);
  // Felt: the wall and the hand share the 1 mm, k_h / (K + k_h) of it inside the wall.
  const double k_hand = options.hand.stiffness;
  // Friction holds the device anywhere the two differ by f_c or less: ±K·f_c/(K + k_h) of force.
  const double stiction = K * touch.spec.physical_friction / (K + k_hand);
  EXPECT_NEAR(final_force, K * k_hand / (K + k_hand),
              3 * K * touch.spec.position_resolution + stiction);
  EXPECT_EQ(device.counters().held_off, std::uint64_t(hold_off));
  EXPECT_EQ(device.counters().errors(), 0u);
}

// In contact, the wall's stiffness jumps from 0.1 N/mm to the omega.3's rated 5 N/mm: the slew
// limit spreads the force step, nothing trips, and the wall holds.
TEST(VirtualDevice, StiffnessJumpInContactDoesNotTrip) {
  const DevicePreset omega = Omega3Preset();
  VirtualDeviceOptions options;
  options.preset = omega;
  options.workspace_centre_W = Vector3d(0, -10, 0);
  VirtualDevice device(options);
  device.PlaceAt(Vector3d(0, -2, 0), Quaterniond::Identity());
  device.Open();
  const Vector3d target(0, 4, 0);  // 4 mm inside: the hand pushes with up to 2 N
  double K = 0.1;
  double max_step = 0, previous = 0, max_speed = 0;
  for (int i = 0; i < 4000; ++i) {
    if (i == 2000) K = 5.0;
    device.SetHandTarget(target);
    device.CommandForce(Vector3d(0, -K * std::max(0.0, device.position().y()), 0));
    device.Step(kT);
    const double f = device.output_force().norm();
    if (i >= 2000) max_step = std::max(max_step, std::abs(f - previous));
    previous = f;
    if (i >= 3000) max_speed = std::max(max_speed, device.dynamics().velocity().norm());
  }
  EXPECT_GT(device.counters().slew_limited, 0u);
  EXPECT_LE(max_step, omega.max_force_step * (1 + 1e-12));
  EXPECT_EQ(device.counters().velocity_trips, 0u);
  EXPECT_EQ(device.counters().errors(), 0u);
  // Settled at the stiff wall's share of the hand's 4 mm.
  const double k_hand = options.hand.stiffness;
  EXPECT_NEAR(device.dynamics().position().y(), 4 * k_hand / (5.0 + k_hand),
              2 * omega.spec.position_resolution + 0.01);
  EXPECT_LT(max_speed, 5.0);
}

// Coulomb friction of the mechanism (Karnopp's stick band, solved implicitly): a push up to f_c
// from rest moves nothing, not even by rounding; a push above it slides the mechanism, at
// (F − f_c)/m to begin with.
TEST(VirtualDevice, FrictionHoldsBelowItsForceAndSlipsAbove) {
  const DevicePreset falcon = FalconPreset();
  const double f_c = falcon.spec.physical_friction;
  VirtualDeviceOptions options;
  options.preset = falcon;
  VirtualDevice device(options, SafetyLimits::None());
  device.set_hand_attached(false);
  device.Open();
  for (int i = 0; i < 100; ++i) {
    device.CommandForce(Vector3d(0.6, 0.8, 0) * f_c);
    device.Step(kT);
  }
  EXPECT_EQ(device.dynamics().position(), Vector3d::Zero());
  EXPECT_EQ(device.dynamics().velocity(), Vector3d::Zero());
  device.CommandForce(Vector3d(2 * f_c, 0, 0));
  device.Step(kT);
  // Over the tick the damping takes about b·T/(2m) = 0.75% of that velocity: within 1%.
  const double a = f_c / (falcon.mass * kKilogram);
  EXPECT_NEAR(device.dynamics().velocity().x(), a * kT, 0.01 * a * kT);
  EXPECT_NEAR(device.dynamics().position().x(), a * kT * kT / 2, 0.01 * a * kT * kT / 2);
}

// Released while moving, the mechanism slows under its damping and friction and stops within the
// distance friction alone would take, m·v²/(2·f_c); friction never turns the velocity around and,
// stopped, the mechanism stays still: the friction does not chatter about zero velocity.
TEST(VirtualDevice, FrictionStopsAFreeMechanismWithoutReversing) {
  for (const DevicePreset& preset : {TouchPreset(), FalconPreset(), Omega3Preset()}) {
    SCOPED_TRACE(preset.spec.name);
    VirtualDeviceOptions options;
    options.preset = preset;
    options.hand.stiffness = 0;  // the hand only launches the mechanism through its damping
    options.hand.damping = 0.1;
    VirtualDevice device(options, SafetyLimits::None());
    device.Open();
    const Vector3d v0(30, -40, 0);  // mm/s
    for (int i = 0; i < 20; ++i) {
      device.SetHandTarget(Vector3d::Zero(), Quaterniond::Identity(), v0);
      device.Step(kT);
    }
    device.set_hand_attached(false);
    const DeviceDynamics& d = device.dynamics();
    const Vector3d start = d.position(), launch = d.velocity();
    ASSERT_GT(launch.norm(), 0.5 * v0.norm());
    const double m = preset.mass * kKilogram, f_c = preset.spec.physical_friction;
    int stopped_at = -1;
    for (int i = 0; i < 2000; ++i) {
      device.Step(kT);
      ASSERT_GE(d.velocity().dot(launch.normalized()), 0) << "tick " << i;
      if (stopped_at < 0 && d.velocity() == Vector3d::Zero()) stopped_at = i;
      if (stopped_at >= 0) {
        ASSERT_EQ(d.velocity(), Vector3d::Zero()) << "tick " << i;
      }
    }
    EXPECT_GE(stopped_at, 0);
    EXPECT_LT((d.position() - start).norm(), m * launch.squaredNorm() / (2 * f_c));
  }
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
  const double q = options.preset.spec.position_resolution;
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
  EXPECT_EQ(device.counters().nan_poses, 0u);  // the mechanism never left its finite pose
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
