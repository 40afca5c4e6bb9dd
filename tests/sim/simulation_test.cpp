#include "superz/sim/simulation.h"
#include "tests/support/csv_table.h"
#include "tests/support/read_file.h"
#include "tests/support/small_knee_scene.h"
#include "tests/support/temp_dir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "superz/base/warnings.h"
#include "superz/geometry/phantom.h"
#include "superz/geometry/volume_io.h"
#include "superz/render/gl_context.h"
#include "superz/sim/scene.h"

namespace superz {
namespace {

namespace fs = std::filesystem;

const std::string kVolume = testing::SmallKneeScene(48);

// A probe descending along -z over 0.5 s in front of the phantom, then into it.
constexpr const char* kTrajectory =
    "t,x,y,z,qw,qx,qy,qz\n"
    "0,23.5,-5,40,1,0,0,0\n"
    "0.25,23.5,10,30,1,0,0,0\n"
    "0.5,23.5,18,20,1,0,0,0\n";

class SimulationTest : public ::testing::Test {
 protected:
  void SetUp() override { std::ofstream(dir_ / "probe.csv") << kTrajectory; }
  SceneModel Load(const std::string& extra) {
    return LoadScene(ParseSceneText(std::string(kVolume) + extra, "test.toml", dir_.path()));
  }
  static std::string Read(const fs::path& p) { return testing::ReadFile(p); }
  testing::TempDir dir_{"sim"};
};

using testing::CsvTable;
using testing::ParseCsv;

constexpr const char* kProbeAndDevice = R"(
[probe]
mesh = "probe"
[device]
kind = "trajectory"
trajectory = "probe.csv"
[sim]
haptic_rate = 200
frame_rate = 20
)";

// The trajectory is read once, when the scene loads: cut short or removed while the program
// runs, it changes nothing (a restart replays the samples loaded).
TEST_F(SimulationTest, AnInputCutOrRemovedMidRunChangesNothing) {
  const SceneModel scene = Load(kProbeAndDevice);
  Simulation sim(scene);
  sim.Run({dir_ / "a", false, std::nullopt});
  std::ofstream(dir_ / "probe.csv") << "t,x,y,z,qw,qx,qy,qz\n0,23";  // cut mid-row
  sim.Run({dir_ / "b", false, std::nullopt});
  fs::remove(dir_ / "probe.csv");
  sim.Run({dir_ / "c", false, std::nullopt});
  // Every column but the timings (*_us).
  const auto physics = [&](const char* run) {
    CsvTable table = ParseCsv(Read(dir_ / run / "haptics.csv"));
    for (std::vector<std::string>& row : table.rows)
      for (std::size_t c = 0; c < table.header.size(); ++c)
        if (table.header[c].ends_with("_us")) row[c].clear();
    return table.rows;
  };
  const auto a = physics("a");
  EXPECT_GT(a.size(), 50u);
  EXPECT_EQ(physics("b"), a);
  EXPECT_EQ(physics("c"), a);
}

TEST_F(SimulationTest, SceneWithoutGeometryOrDeviceBuildsNeither) {
  const int contexts_before = GlContext::contexts_created();
  const SceneModel scene = Load("");
  Simulation sim(scene);
  EXPECT_FALSE(sim.runtime().has_haptics());
  EXPECT_TRUE(sim.runtime().objects().empty());
  const RunSummary s = sim.Run({dir_ / "out", false, std::nullopt});
  EXPECT_EQ(GlContext::contexts_created(), contexts_before) << "no geometry: no GL context";
  EXPECT_EQ(s.haptic_steps, 0u);
  EXPECT_EQ(s.frames, 1u);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "last_frame.png"));
}

TEST_F(SimulationTest, ReplayWritesEveryFrameAndStep) {
  const SceneModel scene = Load(kProbeAndDevice);
  Simulation sim(scene);
  ASSERT_TRUE(sim.runtime().has_haptics());
  const RunSummary s = sim.Run({dir_ / "out", true, std::nullopt});
  // 0.5 s at 20 Hz: frames at 0, 0.05, ..., 0.5; 200 Hz haptics: 100 steps.
  EXPECT_EQ(s.frames, 11u);
  EXPECT_EQ(s.haptic_steps, 100u);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "frames" / "frame_00010.png"));
  const auto summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["frames"], 11);
  EXPECT_TRUE(summary["has_geometry"].get<bool>());
  // The tip ends inside the phantom (skin at least): some steps report contact.
  EXPECT_GT(s.contact_steps, 0u);
  // One line a step plus the header.
  const std::string haptics = Read(dir_ / "out" / "haptics.csv");
  EXPECT_EQ(std::count(haptics.begin(), haptics.end(), '\n'), 101);
}

TEST_F(SimulationTest, ReplayIsBitReproducible) {
  const SceneModel scene = Load(kProbeAndDevice);
  Simulation first(scene);
  first.Run({dir_ / "a", false, std::nullopt});
  Simulation second(scene);
  second.Run({dir_ / "b", false, std::nullopt});
  // Timings (the columns named *_us) differ run to run; the poses, contacts, forces and errors
  // must not.
  auto strip_times = [](const std::string& csv) {
    std::stringstream in(csv), out;
    std::string line;
    std::vector<bool> timing;
    for (bool header = true; std::getline(in, line); header = false) {
      std::stringstream fields(line);
      std::string field;
      for (std::size_t i = 0; std::getline(fields, field, ','); ++i) {
        if (header) timing.push_back(field.size() > 3 && field.ends_with("_us"));
        if (i >= timing.size() || !timing[i]) out << field << ",";
      }
      out << "\n";
    }
    return out.str();
  };
  const std::string a = strip_times(Read(dir_ / "a" / "haptics.csv"));
  ASSERT_GT(a.size(), 100u);
  EXPECT_EQ(a, strip_times(Read(dir_ / "b" / "haptics.csv")));
  EXPECT_EQ(Read(dir_ / "a" / "last_frame.png"), Read(dir_ / "b" / "last_frame.png"));
}

TEST_F(SimulationTest, TheTipQueryIsComparedWithThePhantomsTrueSurface) {
  const SceneModel scene = Load(kProbeAndDevice);
  Simulation sim(scene);
  sim.Run({dir_ / "out", false, std::nullopt});
  const CsvTable csv = ParseCsv(Read(dir_ / "out" / "haptics.csv"));
  // The truth, made here from the phantom itself, not from the run's own code path.
  PhantomSpec spec;
  spec.kind = PhantomKind::kKnee;
  spec.size = Eigen::Vector3i::Constant(48);
  const Phantom phantom = MakePhantom(spec);
  const std::size_t x = csv.Column("x"), material = csv.Column("list_material"),
                    distance = csv.Column("list_distance"), truth = csv.Column("true_distance"),
                    error = csv.Column("depth_error"), angle = csv.Column("normal_error_deg");
  int compared = 0;
  std::vector<double> depth_errors, normal_errors;
  for (const auto& row : csv.rows) {
    if (row[truth].empty()) continue;
    ++compared;
    const Eigen::Vector3d p(std::stod(row[x]), std::stod(row[x + 1]), std::stod(row[x + 2]));
    const int m = std::stoi(row[material]);
    ASSERT_GE(m, 0);
    const double sdf = phantom.materials[std::size_t(m)].signed_distance(p);
    EXPECT_NEAR(std::stod(row[truth]), sdf, 2e-6) << "t = " << row[0];
    EXPECT_NEAR(std::stod(row[error]), std::stod(row[distance]) - sdf, 1e-5);
    depth_errors.push_back(std::abs(std::stod(row[error])));
    normal_errors.push_back(std::stod(row[angle]));
  }
  ASSERT_GT(compared, 20);
  const auto summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  const auto& g = summary["ground_truth"];
  EXPECT_EQ(g["queries"], compared);
  EXPECT_EQ(g["sources"][0], "analytic");
  EXPECT_NEAR(g["depth_error_mm"]["max"].get<double>(),
              *std::max_element(depth_errors.begin(), depth_errors.end()), 1e-5);
  EXPECT_GT(g["truth_us"]["count"].get<int>(), 0);
  // 1.25 mm pixels, 1 mm voxels and steps: most answers are well within a voxel and 10°. The
  // worst are near the rims of the small patella and the thin cartilage, where a pixel spans
  // much of the curvature (the issue note gives them).
  std::nth_element(depth_errors.begin(), depth_errors.begin() + compared / 2, depth_errors.end());
  EXPECT_LT(depth_errors[std::size_t(compared / 2)], 0.5);
  std::nth_element(normal_errors.begin(), normal_errors.begin() + compared / 2,
                   normal_errors.end());
  EXPECT_LT(normal_errors[std::size_t(compared / 2)], 10.0);
}

TEST_F(SimulationTest, AFileVolumeIsComparedWithItsLabelsIsosurface) {
  PhantomSpec spec;
  spec.kind = PhantomKind::kKnee;
  spec.size = Eigen::Vector3i::Constant(48);
  SaveNifti(dir_ / "knee.nii.gz", MakePhantom(spec).labels);
  std::string text = testing::SmallKneeScene(48);
  text.replace(text.find("phantom = \"knee\""), 16, "file = \"knee.nii.gz\"");
  text.replace(text.find("size = [48, 48, 48]"), 19, "");
  const SceneModel scene =
      LoadScene(ParseSceneText(text + kProbeAndDevice, "test.toml", dir_.path()));
  Simulation sim(scene);
  sim.Run({dir_ / "out", false, std::nullopt});
  const auto summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  const auto& g = summary["ground_truth"];
  EXPECT_EQ(g["sources"][0], "isosurface");
  EXPECT_GT(g["queries"].get<int>(), 20);
  // Binary labels: a terraced isosurface, and lists classified from the same indicator; as on
  // the phantom, the worst answers are at the small patella's rim.
  EXPECT_LT(g["depth_error_mm"]["median"].get<double>(), 0.5);
  EXPECT_LT(g["depth_error_mm"]["p99"].get<double>(), 2.0);
  EXPECT_LT(g["normal_error_deg"]["median"].get<double>(), 15.0);
}

TEST_F(SimulationTest, AnInjectedStallMissesADeadlineEachTickItHoldsUp) {
  // 200 Hz: a 15 ms stall holds up three 5 ms steps.
  const SceneModel scene =
      Load(std::string(kProbeAndDevice) + "stall = { at = 0.4, duration = 0.015 }\n");
  Simulation sim(scene);
  const RunSummary s = sim.Run({dir_ / "out", false, std::nullopt});
  EXPECT_EQ(s.device_counters.missed_deadlines, 3u);
  const CsvTable csv = ParseCsv(Read(dir_ / "out" / "haptics.csv"));
  const std::size_t missed = csv.Column("missed_deadline"), fx = csv.Column("fx_out");
  for (const auto& row : csv.rows) {
    const double t = std::stod(row[0]);
    const bool held_up = t > 0.4 - 1e-9 && t < 0.415 - 1e-9;
    EXPECT_EQ(row[missed], held_up ? "1" : "0") << "t = " << t;
    if (held_up) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(std::stod(row[fx + std::size_t(k)]), 0.0);
    }
  }
}

TEST_F(SimulationTest, TheSummaryCountsTheRunsWarnings) {
  ResetWarnings();
  ScopedWarningSink quiet([](std::string_view, std::string_view) {});
  const SceneModel scene = Load(std::string(kProbeAndDevice) +
                                "[[material]]\nname = \"tibia\"\nlabel = 2\n"
                                "haptics = { stiffness = 50.0 }\n");
  const RunSummary s = Simulation(scene).Run({dir_ / "out", false, std::nullopt});
  const auto summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  ASSERT_EQ(summary["warnings"].size(), 1u) << summary["warnings"].dump();
  const auto& w = summary["warnings"][0];
  EXPECT_EQ(w["key"], "sim.stiffness_above_device:tibia:touch");
  EXPECT_NE(w["message"].get<std::string>().find("stiffness 50"), std::string::npos);
  EXPECT_EQ(w["count"], 1);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].key, w["key"]);
  ResetWarnings();
}

TEST_F(SimulationTest, DurationOverridesTheTrajectoryLength) {
  const SceneModel scene = Load(kProbeAndDevice);
  Simulation sim(scene);
  const RunSummary s = sim.Run({dir_ / "out", false, 0.1});
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.haptic_steps, 20u);
}

TEST_F(SimulationTest, AStopFlagEndsTheRunAfterTheFrameInProgress) {
  const SceneModel scene = Load(kProbeAndDevice);
  Simulation sim(scene);
  const volatile std::sig_atomic_t stop = SIGINT;  // as if it came during the first frame
  RunOptions options{dir_ / "out", true, std::nullopt};
  options.stop = &stop;
  const RunSummary s = sim.Run(options);
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(s.frames, 1u);
  EXPECT_EQ(s.frames_planned, 11u);
  const auto summary = nlohmann::json::parse(Read(dir_ / "out" / "summary.json"));
  EXPECT_FALSE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["frames"], 1);
  EXPECT_EQ(summary["frames_planned"], 11);
  // The CSVs took their final names, holding what the run did: one frame, the steps up to it.
  EXPECT_EQ(ParseCsv(Read(dir_ / "out" / "frames.csv")).rows.size(), 1u);
  EXPECT_EQ(ParseCsv(Read(dir_ / "out" / "haptics.csv")).rows.size(), s.haptic_steps);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "frames" / "frame_00000.png"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "frames" / "frame_00001.png"));
  // Without a stop the same run is complete.
  const RunSummary whole = sim.Run({dir_ / "whole", false, std::nullopt});
  EXPECT_TRUE(whole.complete);
  EXPECT_EQ(whole.frames, whole.frames_planned);
  EXPECT_TRUE(nlohmann::json::parse(Read(dir_ / "whole" / "summary.json"))["complete"].get<bool>());
}

}  // namespace
}  // namespace superz
