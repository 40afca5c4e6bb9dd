// The servo tick of every device, and a recorder's Append, allocate nothing: this executable
// replaces the global operator new with one that counts.

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>

#include <filesystem>
#include <new>
#include <string>

#include "devices/haptic_device.h"
#include "devices/trajectory_player.h"
#include "devices/trajectory_recorder.h"
#include "devices/virtual_device.h"
#include "tests/allocation_counter.h"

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
  const long n = AllocationsOf([&] {
    for (int i = 0; i < 2000; ++i) {
      device.SetHandTarget(Vector3d(0.01 * i, 0, 0));
      device.CommandForce(Vector3d(0, 0, i % 7 == 0 ? 1e9 : 0.01));  // refusals too
      device.Step(1e-3);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_GT(device.counters().errors(), 0u);
}

TEST(NoAllocation, PlayerStepBothModes) {
  Trajectory trajectory;
  for (int i = 0; i <= 100; ++i) {
    TrajectorySample s;
    s.t = 0.01 * i;
    s.p_WD = Vector3d(i, 0, 0);
    trajectory.Append(s, true, true);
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

TEST(NoAllocation, NullDeviceAndRecorderAppend) {
  NullDevice null_device;
  null_device.Open();
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("superz_noalloc_" + std::to_string(::getpid()) + ".csv"))
                               .string();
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
        recorder.Append(s);
      }
    });
    EXPECT_EQ(n, 0);
    EXPECT_EQ(recorder.rows_written(), 960u);
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace superz
