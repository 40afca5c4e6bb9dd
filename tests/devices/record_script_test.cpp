#include "superz/devices/record_script.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "superz/base/check.h"
#include "superz/devices/hand_tremor.h"
#include "superz/devices/trajectory_io.h"
#include "tests/support/read_file.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

const char* kScript =
    "preset touch\n"
    "rate 250\n"
    "seed 11\n"
    "tremor 0.05\n"
    "0   60 0 40   0.923879533 0.382683432 0 0\n"
    "1   60 20 40\n"
    "1.4 60 20 40\n";

using testing::ReadFile;

TEST(RecordScript, SameInputsGiveTheSameBytes) {
  const WaypointScript script = ParseWaypointScript(kScript, "s");
  const std::string a = FormatTrajectoryCsv(RecordScript(script));
  const std::string b = FormatTrajectoryCsv(RecordScript(script));
  EXPECT_EQ(a, b);
  WaypointScript other = script;
  other.seed = 12;
  EXPECT_NE(FormatTrajectoryCsv(RecordScript(other)), a);
}

TEST(RecordScript, FollowsTheScriptAtTheRate) {
  const WaypointScript script = ParseWaypointScript(kScript, "s");
  const Trajectory trajectory = RecordScript(script);
  ASSERT_EQ(trajectory.size(), 351u);  // 1.4 s at 250 Hz, both ends
  EXPECT_EQ(trajectory.t[0], 0.0);
  EXPECT_DOUBLE_EQ(trajectory.t[1], 0.004);
  EXPECT_DOUBLE_EQ(trajectory.t.back(), 1.4);
  double max_error = 0;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    max_error =
        std::max(max_error, (trajectory.p_WD[i] - script.PoseAt(trajectory.t[i]).p_W).norm());
    EXPECT_NEAR(trajectory.R_WD[i].angularDistance(script.waypoints[0].R_W), 0, 1e-9);
  }
  // Lag b·v/k at the 37.5 mm/s peak, plus tremor and encoder steps (under 0.6 mm), plus the
  // mechanism's friction f_c/k: it slides behind the hand by that much and stops anywhere within
  // it of the hand at rest.
  const double friction_lag = TouchPreset().spec.physical_friction / HandParams{}.stiffness;
  EXPECT_LT(max_error, 0.6 + friction_lag);
  EXPECT_GT(max_error, 0.05);  // it is a simulated device, not the script itself
  EXPECT_NEAR(trajectory.p_WD.back().y(), 20.0, 0.3 + friction_lag);
}

TEST(RecordScript, RateMustDivideTheHapticRate) {
  const WaypointScript script = ParseWaypointScript(kScript, "s.waypoints");
  RecordOptions options = RecordOptions::FromScript(script);
  options.rate = 300;
  try {
    RecordScript(script, TouchPreset(), options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("s.waypoints: rate 300 Hz does not divide"));
  }
}

TEST(HandTremor, RmsAndBandAsAsked) {
  const HandTremor tremor(3, 0.05);
  double sum_sq = 0;
  int crossings = 0;
  double previous = tremor.position(0).x();
  const int n = 20000;  // 20 s at 1 kHz
  for (int i = 1; i <= n; ++i) {
    const Vector3d p = tremor.position(i * 1e-3);
    sum_sq += p.squaredNorm() / 3;
    if ((p.x() > 0) != (previous > 0)) ++crossings;
    previous = p.x();
  }
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.05, 0.01);
  // 8–12 Hz: 16 to 24 zero crossings a second on average.
  EXPECT_GT(crossings / 20.0, 12.0);
  EXPECT_LT(crossings / 20.0, 28.0);
  EXPECT_EQ(HandTremor(0, 0).position(1.0), Vector3d::Zero());
}

// The committed trajectories are exactly what their scripts record.
TEST(CommittedTrajectories, RegenerateBitForBit) {
  const fs::path dir = fs::path(SUPERZ_SOURCE_DIR) / "scenes" / "trajectories";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".waypoints") continue;
    const fs::path csv = fs::path(entry.path()).replace_extension(".csv");
    SCOPED_TRACE(entry.path().filename().string());
    ASSERT_TRUE(fs::exists(csv)) << csv << " is not committed";
    const std::string committed = ReadFile(csv);
    const Trajectory trajectory = RecordScript(ReadWaypointScript(entry.path().string()));
    EXPECT_TRUE(FormatTrajectoryCsv(trajectory) == committed)
        << csv << " differs from what its script records; regenerate it (README.md there)";
    EXPECT_LT(committed.size(), 300u * 1024);
    // It reads back and stays inside the knee's world box [-0.5, 127.5]^3.
    const Trajectory back = ReadTrajectory(csv.string());
    for (const Vector3d& p : back.p_WD) {
      ASSERT_TRUE((p.array() >= -0.5).all() && (p.array() <= 127.5).all()) << p.transpose();
    }
    ++count;
  }
  EXPECT_GE(count, 7);
}

}  // namespace
}  // namespace superz
