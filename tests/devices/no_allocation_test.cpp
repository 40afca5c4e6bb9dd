// The servo tick of every device, and a recorder's Record, allocate nothing: this executable
// replaces the global operator new with one that counts.

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>

#include <cmath>
#include <filesystem>
#include <limits>
#include <new>
#include <string>

#include "superz/devices/haptic_device.h"
#include "superz/devices/passivity_controller.h"
#include "superz/devices/trajectory_player.h"
#include "superz/devices/trajectory_recorder.h"
#include "superz/devices/virtual_device.h"
#include "tests/allocation_counter.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using Eigen::Vector3d;

// Allocations made by f, counted.
template <typename F>
long AllocationsOf(F&& f) {
  const long before = superz::testing::Allocations();
  f();
  return superz::testing::Allocations() - before;
}

TEST(NoAllocation, CounterWorks) {
  // A direct call: the compiler may elide a new-expression, not this.
  EXPECT_GT(AllocationsOf([] { ::operator delete(::operator new(8)); }), 0);
}

TEST(NoAllocation, VirtualDeviceStep) {
  VirtualDevice device;
  device.Open();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const long n = AllocationsOf([&] {
    for (int i = 0; i < 2000; ++i) {
      device.SetHandTarget(i % 97 == 0 ? Vector3d(nan, 0, 0) : Vector3d(0.01 * i, 0, 0));
      // Saturated, slewed, NaN and ordinary commands, and missed deadlines.
      const double f = i % 7 == 0 ? 1e9 : (i % 5 == 0 ? 2.0 : 0.01);
      device.CommandForce(i % 31 == 0 ? Vector3d(nan, 0, 0) : Vector3d(0, 0, f));
      if (i % 53 == 0) device.MissedDeadline();
      device.Step(1e-3);
    }
  });
  EXPECT_EQ(n, 0);
  const DeviceCounters& c = device.counters();
  EXPECT_GT(c.saturated, 0u);
  EXPECT_GT(c.slew_limited, 0u);
  EXPECT_GT(c.nan_commands, 0u);
  EXPECT_GT(c.missed_deadlines, 0u);
  EXPECT_GT(c.bad_targets, 0u);
  EXPECT_GT(c.errors(), 0u);
}

// Senses a NaN pose every tenth tick.
class GlitchingDevice final : public HapticDevice {
 public:
  GlitchingDevice() : HapticDevice(TouchPreset().spec, SafetyLimits::FromPreset(TouchPreset())) {}

 protected:
  bool DoStep(double, const Vector3d&, const Vector3d&, DeviceState* state,
              DeviceCounters*) override {
    state->p_WD = ++tick_ % 10 == 0 ? Vector3d::Constant(std::nan("")) : Vector3d(tick_, 0, 0);
    return false;
  }

 private:
  int tick_ = 0;
};

TEST(NoAllocation, NanPosesAndThermalLimit) {
  GlitchingDevice device;
  device.Open();
  const long n = AllocationsOf([&] {
    for (int i = 0; i < 3000; ++i) {
      device.CommandForce(Vector3d(0, 3.0, 0));  // above the Touch's continuous 0.88 N
      device.Step(1e-3);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_GT(device.counters().nan_poses, 0u);
  EXPECT_GT(device.counters().thermal_limited, 0u);
}

TEST(NoAllocation, PassivityControllerApply) {
  PassivityController pc(TouchPreset().spec.max_virtual_damping);
  Vector3d f = Vector3d::Zero();
  const long n = AllocationsOf([&] {
    for (int i = 0; i < 2000; ++i) {
      const Vector3d v(std::sin(0.05 * i) * 50, 0, 0);
      f = pc.Apply(Vector3d(-2.0 * std::sin(0.05 * i - 0.3), 0, 0), v, 1e-3);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(f.allFinite());
  EXPECT_GT(pc.acted_steps(), 0u);
}

TEST(NoAllocation, PlayerStepBothModes) {
  Trajectory trajectory;
  for (int i = 0; i <= 100; ++i) {
    TrajectorySample s;
    s.t = 0.01 * i;
    s.p_WD = Vector3d(i, 0, 0);
    trajectory.AddSample(s, true, true);
  }
  for (ReplayMode mode : {ReplayMode::kKinematic, ReplayMode::kDynamic}) {
    PlayerOptions options;
    options.mode = mode;
    options.loop = true;
    TrajectoryPlayer player(trajectory, options);
    player.Open();
    const long n = AllocationsOf([&] {
      for (int i = 0; i < 3000; ++i) {
        player.CommandForce(Vector3d(0, 0.001 * (i % 10), 0));
        player.Step(1e-3);
      }
      player.Seek(0.5);
    });
    EXPECT_EQ(n, 0) << ToString(mode);
  }
}

TEST(NoAllocation, NullDeviceAndRecorderRecord) {
  NullDevice null_device;
  null_device.Open();
  const testing::TempDir dir;
  const std::string path = (dir / "recorded.csv").string();
  {
    RecorderOptions options;
    options.block_rows = 64;
    options.with_force = true;
    TrajectoryRecorder recorder(path, options);
    const long n = AllocationsOf([&] {
      for (int i = 0; i < 1000; ++i) {
        null_device.Step(1e-3);
        TrajectorySample s;
        s.t = null_device.time();
        s.p_WD = null_device.position();
        recorder.Record(s);
      }
    });
    EXPECT_EQ(n, 0);
    EXPECT_EQ(recorder.rows_written(), 960u);
  }
}

}  // namespace
}  // namespace superz
