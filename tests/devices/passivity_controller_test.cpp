#include "superz/devices/passivity_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "superz/devices/device_dynamics.h"
#include "superz/devices/virtual_device.h"

namespace superz {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kT = 1e-3;

TEST(PassivityController, ObserverPairsTheHeldForceWithTheTicksVelocity) {
  PassivityController pc(1.0);
  // The first call has no held force yet: nothing flows.
  Vector3d out = pc.Apply(Vector3d(1, 0, 0), Vector3d(5, 0, 0), kT);
  EXPECT_EQ(out, Vector3d(1, 0, 0));
  EXPECT_EQ(pc.energy(), 0.0);
  // 1 N held while the device moved at −2 mm/s: the environment took 1 × 2 × 1 ms = 0.002 N·mm.
  out = pc.Apply(Vector3d(1, 0, 0), Vector3d(-2, 0, 0), kT);
  EXPECT_NEAR(pc.energy(), 0.002, 1e-15);
  EXPECT_EQ(out, Vector3d(1, 0, 0));
  // Then it moved at +3 mm/s: it gave out 0.003, E = −0.001 < 0. The controller adds
  // α = 0.001 / (1 ms × 9) and credits what α will dissipate: E back to 0.
  out = pc.Apply(Vector3d(1, 0, 0), Vector3d(3, 0, 0), kT);
  const double alpha = 0.001 / (kT * 9);
  EXPECT_NEAR(pc.damping(), alpha, 1e-12);
  EXPECT_NEAR(out.x(), 1 - alpha * 3, 1e-12);
  EXPECT_NEAR(pc.energy(), 0.0, 1e-15);
  EXPECT_NEAR(pc.min_energy(), -0.001, 1e-15);
  EXPECT_EQ(pc.acted_steps(), 1u);
  EXPECT_EQ(pc.capped_steps(), 0u);
}

TEST(PassivityController, DampingIsCappedAtTheDevicesMaxVirtualDamping) {
  PassivityController pc(0.004);  // the Touch's 4 N·s/m
  pc.Apply(Vector3d(2, 0, 0), Vector3d::Zero(), kT);
  const Vector3d out = pc.Apply(Vector3d(2, 0, 0), Vector3d(10, 0, 0), kT);  // E = −0.02
  EXPECT_EQ(pc.damping(), 0.004);
  EXPECT_NEAR(out.x(), 2 - 0.004 * 10, 1e-12);
  EXPECT_EQ(pc.capped_steps(), 1u);
  // It could not dissipate it all in one tick: what is left stays negative.
  EXPECT_NEAR(pc.energy(), -0.02 + 0.004 * kT * 100, 1e-15);
}

TEST(PassivityController, NoDivisionBlowUpAndNoNan) {
  PassivityController pc(0.004);
  pc.Apply(Vector3d(2, 0, 0), Vector3d::Zero(), kT);
  pc.Apply(Vector3d(2, 0, 0), Vector3d(10, 0, 0), kT);
  ASSERT_LT(pc.energy(), 0);
  // Negative energy, device at rest: nothing to damp, nothing divided by zero.
  const Vector3d still = pc.Apply(Vector3d(2, 0, 0), Vector3d::Zero(), kT);
  EXPECT_EQ(still, Vector3d(2, 0, 0));
  const Vector3d creeping = pc.Apply(Vector3d(2, 0, 0), Vector3d(1e-300, 0, 0), kT);
  EXPECT_TRUE(creeping.allFinite());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pc.Apply(Vector3d(nan, 0, 0), Vector3d(1, 0, 0), kT), Vector3d::Zero());
  const double energy = pc.energy();
  EXPECT_EQ(pc.Apply(Vector3d(1, 0, 0), Vector3d(nan, 0, 0), kT), Vector3d(1, 0, 0));
  EXPECT_EQ(pc.Apply(Vector3d(1, 0, 0), Vector3d(1, 0, 0), 0.0), Vector3d(1, 0, 0));
  EXPECT_EQ(pc.energy(), energy);
  EXPECT_TRUE(std::isfinite(pc.energy()));
  EXPECT_EQ(PassivityController(nan).max_damping(), 0.0);
  EXPECT_EQ(PassivityController(-1).max_damping(), 0.0);
}

TEST(PassivityController, DisabledObservesOnlyAndResetForgets) {
  PassivityController pc(1.0);
  pc.set_enabled(false);
  pc.Apply(Vector3d(2, 0, 0), Vector3d::Zero(), kT);
  EXPECT_EQ(pc.Apply(Vector3d(2, 0, 0), Vector3d(10, 0, 0), kT), Vector3d(2, 0, 0));
  EXPECT_NEAR(pc.energy(), -0.02, 1e-15);
  EXPECT_EQ(pc.acted_steps(), 0u);
  pc.Reset();
  EXPECT_FALSE(pc.enabled());
  EXPECT_EQ(pc.energy(), 0.0);
  EXPECT_EQ(pc.min_energy(), 0.0);
  // No held force after a reset.
  pc.Apply(Vector3d(2, 0, 0), Vector3d(10, 0, 0), kT);
  EXPECT_EQ(pc.energy(), 0.0);
}

// A closed loop on the point mass of DeviceDynamics (mass m, physical damping b, zero-order hold
// at T, exact encoders, no saturation): the hand, a spring with no damping of its own (a damped
// hand would make the wall passive by itself), pushes the device 2 mm into a wall y >= 0 rendered
// as f = −K·penetration from the position sensed at each tick.
struct LoopRun {
  double min_observed = 0;   // N·mm, the observer's minimum (before corrections)
  double min_corrected = 0;  // N·mm, the energy after each tick's correction, its minimum
  double max_force = 0;      // N
  double max_abs_y = 0;      // mm, after the approach
  double early_swing = 0;    // mm, peak to peak of y over the first 0.5 s of the hold
  double late_swing = 0;     // mm, over the last 0.5 s
  double final_y = 0;        // mm
  std::uint64_t acted = 0;
  bool finite = true;
};

LoopRun RunWall(double K, double b, bool controller, double max_damping) {
  DynamicsParams params;
  params.mass = 0.045;  // kg, the Touch's
  params.damping = b;
  params.hand.stiffness = 0.5;
  params.hand.damping = 0;
  DeviceDynamics device(params);
  device.Reset(Vector3d(0, -5, 0), Quaterniond::Identity());
  PassivityController pc(max_damping);
  pc.set_enabled(controller);
  LoopRun run;
  const int approach = 1000, hold = 3000;
  double early_lo = 1e9, early_hi = -1e9, late_lo = 1e9, late_hi = -1e9;
  Vector3d previous = device.sensed_position();
  for (int i = 0; i < approach + hold; ++i) {
    const double u = std::min(1.0, double(i) / approach);
    const double s = u * u * (3 - 2 * u);
    device.SetHandTarget(Vector3d(0, -5 + s * 7, 0), Quaterniond::Identity(), Vector3d::Zero(), 0);
    const Vector3d p = device.sensed_position();
    const Vector3d v = (p - previous) / kT;  // mean velocity over the tick that just ended
    previous = p;
    const Vector3d f_env(0, -K * std::max(0.0, p.y()), 0);
    const Vector3d f = pc.Apply(f_env, v, kT);
    run.min_corrected = std::min(run.min_corrected, pc.energy());
    run.max_force = std::max(run.max_force, f.norm());
    DeviceCounters counters;
    device.Step(kT, f, &counters);
    const double y = device.position().y();
    run.finite = run.finite && std::isfinite(y) && f.allFinite();
    if (i >= approach) run.max_abs_y = std::max(run.max_abs_y, std::abs(y));
    if (i >= approach && i < approach + 500) {
      early_lo = std::min(early_lo, y);
      early_hi = std::max(early_hi, y);
    }
    if (i >= approach + hold - 500) {
      late_lo = std::min(late_lo, y);
      late_hi = std::max(late_hi, y);
    }
    run.final_y = y;
  }
  run.min_observed = pc.min_energy();
  run.early_swing = early_hi - early_lo;
  run.late_swing = late_hi - late_lo;
  run.acted = pc.acted_steps();
  return run;
}

constexpr double kB = 0.0003;          // N·s/mm, the Touch's physical damping
constexpr double kMaxDamping = 0.004;  // N·s/mm, the Touch's max virtual damping
const double kBound = 2 * kB / kT;     // N/mm, Colgate's stiffest passive wall: 0.6

TEST(PassivityController, WallAboveTheBoundRingsUpWithoutTheController) {
  const double K = 3.3 * kBound;  // 2 N/mm
  const LoopRun run = RunWall(K, kB, /*controller=*/false, kMaxDamping);
  // The observer sees the environment give out energy, and the oscillation grow.
  EXPECT_LT(run.min_observed, -1.0);
  EXPECT_GT(run.late_swing, 5 * run.early_swing);
  EXPECT_GT(run.max_abs_y, 10.0);
  EXPECT_EQ(run.acted, 0u);
}

TEST(PassivityController, WallAboveTheBoundStaysPassiveWithTheController) {
  const double K = 3.3 * kBound;
  const LoopRun run = RunWall(K, kB, /*controller=*/true, kMaxDamping);
  const double equilibrium = 0.5 * 2.0 / (K + 0.5);  // mm: the hand's 2 mm shared with the wall
  EXPECT_TRUE(run.finite);
  EXPECT_GT(run.acted, 0u);
  // The corrected energy stays near zero: only the ticks the cap allows less than the deficit
  // leave a little, far from the uncontrolled loop's.
  EXPECT_GE(run.min_corrected, -0.1);
  EXPECT_LT(run.max_force, 2.0);
  EXPECT_LT(run.max_abs_y, 2.0);
  // What is left is the controller's chatter around the equilibrium, shrinking, not a ring.
  EXPECT_LT(run.late_swing, 0.15);
  EXPECT_LT(run.late_swing, 0.5 * run.early_swing);
  EXPECT_NEAR(run.final_y, equilibrium, 0.05);
}

TEST(PassivityController, BelowTheBoundTheObserverStaysPositive) {
  const double K = 0.8 * kBound;
  for (bool controller : {false, true}) {
    const LoopRun run = RunWall(K, kB, controller, kMaxDamping);
    EXPECT_GE(run.min_observed, -1e-6) << controller;
    EXPECT_EQ(run.acted, 0u) << controller;
    EXPECT_LT(run.late_swing, 0.05) << controller;
  }
}

// The same loop through a VirtualDevice (encoders of the Touch, finite-difference velocities)
// with HapticDevice::tick_velocity() as the observer's velocity. The mechanism has no friction:
// the Touch's 0.26 N takes 4·f_c·A a cycle and holds this wall's rings by itself, and the test
// is of what the controller holds.
double LateSwingOnTheDevice(double K, bool controller, double* min_observed) {
  VirtualDeviceOptions options;
  options.preset = TouchPreset();
  options.preset.spec.physical_friction = 0;
  options.hand.damping = 0;
  options.workspace_centre_W = Vector3d(0, -10, 0);
  VirtualDevice device(options, SafetyLimits::None());
  device.PlaceAt(Vector3d(0, -5, 0), Quaterniond::Identity());
  device.Open();
  PassivityController pc(options.preset.spec.max_virtual_damping);
  pc.set_enabled(controller);
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 4000; ++i) {
    const double u = std::min(1.0, i / 1000.0);
    device.SetHandTarget(Vector3d(0, -5 + u * u * (3 - 2 * u) * 7, 0));
    const Vector3d f_env(0, -K * std::max(0.0, device.position().y()), 0);
    device.CommandForce(pc.Apply(f_env, device.tick_velocity(), kT));
    device.Step(kT);
    if (i >= 3500) {
      lo = std::min(lo, device.dynamics().position().y());
      hi = std::max(hi, device.dynamics().position().y());
    }
  }
  *min_observed = pc.min_energy();
  return hi - lo;
}

TEST(PassivityController, StabilisesAVirtualTouchThroughItsTickVelocity) {
  const double K = 3 * 2 * TouchPreset().spec.physical_damping / kT;
  double min_off = 0, min_on = 0;
  const double off = LateSwingOnTheDevice(K, false, &min_off);
  const double on = LateSwingOnTheDevice(K, true, &min_on);
  EXPECT_LT(min_off, -1.0);
  EXPECT_GT(off, 2.0);  // rings up to the motors' saturation
  EXPECT_LT(on, 0.5);   // a limit cycle of a few encoder steps at most
  EXPECT_GT(min_on, -1.0);
}

// A tick velocity within two encoder counts may be a count flip at rest: the damping then opposes
// the smoother estimate, so a flip does not become a force pulse of α·q/T; beyond two counts it
// opposes the tick velocity, which alone is in time for a fast oscillation.
TEST(PassivityController, DampsTheSmootherVelocityWithinEncoderNoise) {
  constexpr double q = 0.01, cap = 0.03;  // mm, N·s/mm: an omega.3
  const Vector3d held(0, -3, 0);
  for (const double counts : {1.0, 3.0}) {
    SCOPED_TRACE(::testing::Message() << counts << " counts a tick");
    PassivityController pc(cap, q);
    pc.Apply(held, Vector3d::Zero(), kT);
    // Moving out of the wall under its held force: the environment gave out energy.
    const Vector3d tick(0, -counts * q / kT, 0), window(0, -q / (8 * kT), 0);
    const Vector3d f = pc.Apply(held, tick, kT, &window);
    const Vector3d damped = counts > PassivityController::kNoiseCounts ? tick : window;
    EXPECT_NEAR((f - held - (-pc.damping() * damped)).norm(), 0.0, 1e-12);
    EXPECT_GT(pc.damping(), 0.0);
  }
  // Without a resolution (exact encoders) the tick velocity is always taken.
  PassivityController exact(cap);
  exact.Apply(held, Vector3d::Zero(), kT);
  const Vector3d tick(0, -q / kT, 0), window(0, -q / (8 * kT), 0);
  const Vector3d f = exact.Apply(held, tick, kT, &window);
  EXPECT_NEAR((f - held + exact.damping() * tick).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace superz
