#include "superz/devices/trajectory_player.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "superz/base/check.h"

namespace superz {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kT = 1e-3;

// x = 20·t mm over [0, 2] s, sampled every 0.1 s, button 1 held from t = 1.
Trajectory Ramp() {
  Trajectory trajectory;
  for (int i = 0; i <= 20; ++i) {
    TrajectorySample s;
    s.t = 0.1 * i;
    s.p_WD = Vector3d(20.0 * s.t, 5, -3);
    s.R_WD = Quaterniond(Eigen::AngleAxisd(0.1 * s.t, Vector3d::UnitY()));
    s.buttons = i >= 10 ? 1u : 0u;
    trajectory.AddSample(s, true, false);
  }
  return trajectory;
}

PlayerOptions Options(ReplayMode mode) {
  PlayerOptions options;
  options.mode = mode;
  options.device.preset = TouchPreset();
  options.device.workspace_centre_W = Vector3d(20, 5, -3);
  return options;
}

TEST(TrajectoryPlayer, KinematicReplayImposesThePose) {
  TrajectoryPlayer player(Ramp(), Options(ReplayMode::kKinematic));
  player.Open();
  EXPECT_EQ(player.position(), Vector3d(0, 5, -3));
  for (int i = 0; i < 500; ++i) player.Step(kT);
  EXPECT_NEAR(player.playhead(), 0.5, 1e-12);
  EXPECT_NEAR((player.position() - Vector3d(10, 5, -3)).norm(), 0, 1e-9);
  EXPECT_NEAR(
      player.rotation().angularDistance(Quaterniond(Eigen::AngleAxisd(0.05, Vector3d::UnitY()))), 0,
      1e-9);
  EXPECT_NEAR(player.linear_velocity().x(), 20.0, 1e-6);
  EXPECT_EQ(player.buttons(), 0u);
  for (int i = 0; i < 600; ++i) player.Step(kT);
  EXPECT_EQ(player.buttons(), 1u);
  EXPECT_FALSE(player.finished());
  for (int i = 0; i < 1000; ++i) player.Step(kT);
  EXPECT_TRUE(player.finished());
  EXPECT_EQ(player.position(), Vector3d(40, 5, -3));
}

TEST(TrajectoryPlayer, SpeedScalesTime) {
  TrajectoryPlayer player(Ramp(), Options(ReplayMode::kKinematic));
  player.set_speed(2.5);
  player.Open();
  for (int i = 0; i < 200; ++i) player.Step(kT);
  EXPECT_NEAR(player.playhead(), 0.5, 1e-12);
  EXPECT_NEAR(player.position().x(), 10.0, 1e-9);
  EXPECT_NEAR(player.linear_velocity().x(), 50.0, 1e-6);  // per device second
  player.set_speed(-1);
  for (int i = 0; i < 100; ++i) player.Step(kT);
  EXPECT_NEAR(player.playhead(), 0.4, 1e-12);
  EXPECT_NEAR(player.position().x(), 8.0, 1e-9);
  player.set_speed(0);
  player.Step(kT);
  EXPECT_NEAR(player.position().x(), 8.0, 1e-9);
}

TEST(TrajectoryPlayer, SeekClampsAndJumps) {
  TrajectoryPlayer player(Ramp(), Options(ReplayMode::kKinematic));
  player.Open();
  player.Seek(1.25);
  EXPECT_NEAR(player.position().x(), 25.0, 1e-9);
  EXPECT_EQ(player.buttons(), 1u);
  player.Step(kT);
  EXPECT_NEAR(player.position().x(), 25.02, 1e-9);
  player.Seek(-7);
  EXPECT_EQ(player.playhead(), 0.0);
  player.Seek(99);
  EXPECT_EQ(player.playhead(), 2.0);
  EXPECT_TRUE(player.finished());
}

TEST(TrajectoryPlayer, LoopWrapsWithoutVelocitySpike) {
  PlayerOptions options = Options(ReplayMode::kKinematic);
  options.loop = true;
  TrajectoryPlayer player(Ramp(), options);
  player.Open();
  player.Seek(1.9);
  for (int i = 0; i < 150; ++i) {
    player.Step(kT);
    // The jump from the end back to the start must not look like a fast motion.
    EXPECT_LT(player.linear_velocity().norm(), 25.0) << i;
  }
  EXPECT_NEAR(player.playhead(), 0.05, 1e-9);
  EXPECT_NEAR(player.position().x(), 1.0, 1e-6);
  EXPECT_FALSE(player.finished());
  EXPECT_EQ(player.counters().errors(), 0u);
}

TEST(TrajectoryPlayer, DynamicReplayFollowsWithTheMechanismsLag) {
  TrajectoryPlayer player(Ramp(), Options(ReplayMode::kDynamic));
  player.Open();
  for (int i = 0; i < 1000; ++i) player.Step(kT);
  // The hand drags the device; at v = 20 mm/s the lag is (b·v + f_c)/k (b and f_c the mechanism's
  // own damping and sliding friction), less v·T/2: each tick holds the hand's target at the
  // tick's end, half a tick ahead.
  const double b = TouchPreset().spec.physical_damping;
  const double f_c = TouchPreset().spec.physical_friction;
  const double k = HandParams{}.stiffness;
  const double lag = player.target().p_WD.x() - player.dynamics().position().x();
  const double expected = (b * 20 + f_c) / k - 20 * kT / 2;
  EXPECT_NEAR(lag, expected, 0.002);
  EXPECT_NEAR((player.position() - player.dynamics().position()).norm(), 0,
              TouchPreset().spec.position_resolution);
  // A force against the motion pushes the device back from the target by f/k more.
  for (int i = 0; i < 700; ++i) {
    player.CommandForce(Vector3d(-std::min(0.4, i * 0.001), 0, 0));
    player.Step(kT);
  }
  EXPECT_NEAR(player.target().p_WD.x() - player.dynamics().position().x(), expected + 0.4 / k,
              0.002);
  EXPECT_EQ(player.counters().errors(), 0u);
}

TEST(TrajectoryPlayer, KinematicForcesAreCheckedButMoveNothing) {
  TrajectoryPlayer player(Ramp(), Options(ReplayMode::kKinematic));
  player.Open();
  player.set_speed(0);
  player.CommandForce(Vector3d(0, 0, 50));  // 15× the Touch's limit
  for (int i = 0; i < 200; ++i) player.Step(kT);
  EXPECT_EQ(player.output_force(), Vector3d(0, 0, TouchPreset().spec.max_force));
  EXPECT_GT(player.counters().saturated, 0u);
  EXPECT_EQ(player.counters().errors(), 0u);
  EXPECT_EQ(player.position(), Vector3d(0, 5, -3));
}

// x = 10·t over [0, 1] s with a NaN sample at t = 0.5 (readers reject them; code may not).
Trajectory WithNanSample() {
  Trajectory trajectory;
  for (int i = 0; i <= 10; ++i) {
    TrajectorySample s;
    s.t = 0.1 * i;
    s.p_WD = Vector3d(i == 5 ? std::nan("") : 1.0 * i, 0, 0);
    trajectory.AddSample(s, false, false);
  }
  return trajectory;
}

TEST(TrajectoryPlayer, NanSampleIsANanPoseInKinematicMode) {
  TrajectoryPlayer player(WithNanSample(), Options(ReplayMode::kKinematic));
  player.Open();
  for (int i = 0; i < 1000; ++i) {
    player.CommandForce(Vector3d(0, 0.1, 0));
    player.Step(kT);
    ASSERT_TRUE(player.position().allFinite()) << i;
    ASSERT_TRUE(player.linear_velocity().allFinite()) << i;
  }
  // Interpolation spreads the NaN over the two intervals beside the sample.
  EXPECT_GT(player.counters().nan_poses, 0u);
  EXPECT_EQ(player.counters().bad_targets, 0u);
  EXPECT_NEAR(player.position().x(), 10.0, 1e-9);
  EXPECT_NEAR(player.output_force().y(), 0.1, 1e-12);  // forces came back
}

TEST(TrajectoryPlayer, NanSampleIsABadTargetInDynamicMode) {
  TrajectoryPlayer player(WithNanSample(), Options(ReplayMode::kDynamic));
  player.Open();
  for (int i = 0; i < 1000; ++i) {
    player.Step(kT);
    ASSERT_TRUE(player.position().allFinite()) << i;
  }
  EXPECT_GT(player.counters().bad_targets, 0u);
  EXPECT_EQ(player.counters().nan_poses, 0u);
  EXPECT_EQ(player.counters().errors(), 0u);
}

TEST(TrajectoryPlayer, BadInput) {
  EXPECT_THROW(TrajectoryPlayer(Trajectory{}, PlayerOptions{}), InputError);
  EXPECT_EQ(ParseReplayMode("dynamic"), ReplayMode::kDynamic);
  try {
    ParseReplayMode("kinetic");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'kinetic'"));
  }
}

}  // namespace
}  // namespace superz
