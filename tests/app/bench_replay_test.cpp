#include "app/bench_replay.h"
#include "tests/support/bounded_run.h"
#include "tests/support/small_knee_scene.h"
#include "tests/support/temp_dir.h"

#include <gmock/gmock.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "superz/base/check.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kVolume = testing::SmallKneeScene(64);

constexpr const char* kProbeAndDevice = R"(
[probe]
mesh = "probe"
[device]
kind = "trajectory"
trajectory = "probe.csv"
)";

// The probe descends in front of the phantom, then into it.
constexpr const char* kTrajectory =
    "t,x,y,z,qw,qx,qy,qz\n"
    "0,23.5,-5,40,1,0,0,0\n"
    "0.25,18,10,30,1,0,0,0\n"
    "0.5,28,18,20,1,0,0,0\n";

#ifdef SUPERZ_HAS_OSMESA
constexpr bool kHasOsMesa = true;
#else
constexpr bool kHasOsMesa = false;
#endif

class BenchReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!kHasOsMesa) return;
    dir_ = new testing::TempDir("bench_replay_test");
    std::ofstream(*dir_ / "probe.csv") << kTrajectory;
    std::ofstream(*dir_ / "scene.toml") << kVolume << kProbeAndDevice;
    std::ofstream(*dir_ / "bare.toml") << kVolume;
    scene_ = new SceneModel(LoadScene(ParseSceneFile(*dir_ / "scene.toml")));
    first_ = new BenchReplay(RunBenchReplay(*scene_, Options()));
    second_ = new BenchReplay(RunBenchReplay(*scene_, Options()));
  }
  static void TearDownTestSuite() {
    if (!kHasOsMesa) return;
    delete first_;
    delete second_;
    delete scene_;
    delete dir_;
  }
  void SetUp() override {
    if (!kHasOsMesa) GTEST_SKIP() << "built without OSMesa: the benchmark rasterizes the probe";
  }
  static BenchOptions Options() {
    BenchOptions o;
    o.frames = 24;
    o.composite_repeats =
        9;  // medians of a few tens of µs: enough repeats to be steady on a busy host
    return o;
  }
  static testing::TempDir* dir_;
  static SceneModel* scene_;
  static BenchReplay* first_;
  static BenchReplay* second_;
};
testing::TempDir* BenchReplayTest::dir_ = nullptr;
SceneModel* BenchReplayTest::scene_ = nullptr;
BenchReplay* BenchReplayTest::first_ = nullptr;
BenchReplay* BenchReplayTest::second_ = nullptr;

TEST_F(BenchReplayTest, CountersAreIdenticalAcrossRuns) {
  EXPECT_EQ(first_->counters, second_->counters);
  EXPECT_EQ(first_->probe_path, BenchProbePath::kTrajectory);
  EXPECT_EQ(first_->counters.at("frames"), 24);
  // The first frame is the whole image; the probe then touches pixels and segments each frame.
  EXPECT_GT(first_->counters.at("pixels"), 64 * 64);
  EXPECT_GT(first_->counters.at("fragments"), 0);
  EXPECT_GT(first_->counters.at("segments"), first_->counters.at("list_segments"));
  EXPECT_EQ(first_->counters.at("list_segments"), double(first_->lists.segments));
  EXPECT_EQ(first_->total_ms.count, 23u) << "frames 1..N-1 are the per-frame path";
  for (const auto& [name, ratio] : first_->ratios) EXPECT_GT(ratio, 0) << name;
}

TEST_F(BenchReplayTest, BaselineRoundTripPasses) {
  const fs::path file = *dir_ / "baselines" / "round_trip.json";
  WriteBaseline(file, BaselineOf(*first_, "test box"));
  const BenchBaseline back = ReadBaseline(file);
  EXPECT_EQ(back.machine, "test box");
  EXPECT_EQ(back.scene, "scene.toml");
  EXPECT_EQ(back.counters, first_->counters);
  EXPECT_EQ(back.ratios.size(), 2u);
  EXPECT_EQ(back.times_ms.count("full_recast"), 1u);
  // The second run against the first's baseline: counters equal, ratios within a tolerance wide
  // enough for two runs of a few tens of µs on a busy host (tests run beside each other).
  BenchTolerances tolerances;
  tolerances.ratios = 0.9;
  const std::vector<BenchRegression> regressions = CompareToBaseline(*second_, back, tolerances);
  for (const BenchRegression& r : regressions) ADD_FAILURE() << r.ToString();
}

TEST_F(BenchReplayTest, CountersTenPercentOffAreRegressions) {
  BenchBaseline doctored = BaselineOf(*first_, "");
  for (auto& [name, value] : doctored.ratios) value = 0;  // counters only: ratios are noisy
  for (auto& [name, value] : doctored.counters)
    if (name == "pixels" || name == "fragments") value *= 1.1;
  const fs::path file = *dir_ / "doctored.json";
  WriteBaseline(file, doctored);
  const std::vector<BenchRegression> regressions = CompareToBaseline(*second_, ReadBaseline(file));
  ASSERT_EQ(regressions.size(), 2u);
  EXPECT_EQ(regressions[0].metric, "counters.fragments");
  EXPECT_EQ(regressions[1].metric, "counters.pixels");
  EXPECT_DOUBLE_EQ(regressions[1].value, first_->counters.at("pixels"));
  EXPECT_DOUBLE_EQ(regressions[1].baseline, 1.1 * first_->counters.at("pixels"));
  EXPECT_THAT(regressions[1].ToString(), HasSubstr("counters.pixels"));
  EXPECT_THAT(regressions[1].ToString(), HasSubstr("within 2% of the baseline"));
  // One percent off is within the tolerance.
  BenchBaseline close = BaselineOf(*first_, "");
  for (auto& [name, value] : close.ratios) value = 0;
  close.counters["pixels"] *= 1.01;
  EXPECT_TRUE(CompareToBaseline(*second_, close).empty());
}

TEST_F(BenchReplayTest, RatiosMayRiseButNotFallFar) {
  BenchBaseline b = BaselineOf(*first_, "");
  // The run is far faster than the baseline: fine. (1/100, so that timing noise between the two
  // runs of a loaded machine cannot make it fall below the tolerance.)
  for (auto& [name, value] : b.ratios) value *= 0.01;
  EXPECT_TRUE(CompareToBaseline(*second_, b).empty());
  b = BaselineOf(*first_, "");
  for (auto& [name, value] : b.ratios) value = 0;  // only the one below can fall, noise aside
  b.ratios["full_recast_over_frame"] = 100 * first_->ratios.at("full_recast_over_frame");
  const std::vector<BenchRegression> r = CompareToBaseline(*second_, b);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].metric, "ratios.full_recast_over_frame");
  b = BaselineOf(*first_, "");
  b.counters["frames"] = 25;  // frames must match exactly
  b.counters["no_such_counter"] = 1;
  const std::vector<BenchRegression> f = CompareToBaseline(*second_, b);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].metric, "counters.frames");
  EXPECT_THAT(f[1].rule, HasSubstr("no such counter"));
  EXPECT_TRUE(std::isnan(f[1].value));
}

TEST_F(BenchReplayTest, SceneWithoutProbeSweepsTheBuiltInOne) {
  const SceneModel bare = LoadScene(ParseSceneFile(*dir_ / "bare.toml"));
  BenchOptions o = Options();
  o.frames = 6;
  const BenchReplay r = RunBenchReplay(bare, o);
  EXPECT_EQ(r.probe_path, BenchProbePath::kSweep);
  EXPECT_GT(r.counters.at("fragments"), 0);
  o.frames = 1;
  EXPECT_THAT([&] { RunBenchReplay(bare, o); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("--frames 1, expected at least 2")));
}

TEST(ReadBaseline, ANumberBeyondADoubleIsAnInputError) {
  // Found by fuzz/bench_baseline_fuzz: nlohmann throws out_of_range, not parse_error, for
  // 5.50451499999991e308, and it escaped ReadBaseline.
  const fs::path file =
      fs::path(SUPERZ_SOURCE_DIR) / "tests/data/fuzz/bench_baseline_number_overflow.json";
  EXPECT_THAT([&] { ReadBaseline(file); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("bench_baseline_number_overflow.json: not valid JSON: "
                            "[json.exception.out_of_range.406] number overflow parsing")));
}

TEST_F(BenchReplayTest, ReadBaselineNamesTheFileAndField) {
  const fs::path missing = *dir_ / "missing.json";
  EXPECT_THAT([&] { ReadBaseline(missing); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(
                  "missing.json: file: found no such file, expected a baseline (make one with "
                  "--update-baseline)")));
  // nlohmann recursed per level while parsing and building the error: 100,000 overflowed.
  std::ofstream(*dir_ / "deep.json") << "{\"counters\":\n" << std::string(100000, '[');
  EXPECT_THAT([&] { ReadBaseline(*dir_ / "deep.json"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("deep.json:2:64: nesting deeper than 64 levels; expected at most "
                            "SUPERZ_MAX_NESTING_DEPTH = 64")));
  ASSERT_EQ(::mkfifo((*dir_ / "pipe.json").c_str(), 0600), 0);
  const auto fifo = testing::RunBounded([&] { ReadBaseline(*dir_ / "pipe.json"); }, 5.0);
  ASSERT_TRUE(fifo.finished) << "blocked on the FIFO";
  EXPECT_THAT(fifo.message, HasSubstr("pipe.json: file: found a FIFO (named pipe), expected a "
                                      "baseline (a regular file)"));
  std::ofstream(*dir_ / "bad.json") << "{ \"counters\": ";
  EXPECT_THAT([&] { ReadBaseline(*dir_ / "bad.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("bad.json: not valid JSON")));
  std::ofstream(*dir_ / "no_ratios.json") << R"({"counters": {"pixels": 1}})";
  EXPECT_THAT([&] { ReadBaseline(*dir_ / "no_ratios.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("field 'ratios' missing")));
  std::ofstream(*dir_ / "text.json") << R"({"counters": {"pixels": "many"}, "ratios": {}})";
  EXPECT_THAT([&] { ReadBaseline(*dir_ / "text.json"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("field 'counters.pixels' is \"many\", expected a number")));
}

TEST_F(BenchReplayTest, CommandUpdatesThenChecksTheBaseline) {
  const std::string scene = (*dir_ / "scene.toml").string();
  const std::string file = (*dir_ / "command.json").string();
  EXPECT_EQ(BenchCommand({"--help"}), 0);
  EXPECT_THAT(
      [&] {
        BenchCommand({scene, "--update-baseline"});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("needs --baseline")));
  ASSERT_EQ(BenchCommand({scene, "--frames", "12", "--baseline", file, "--update-baseline"}), 0);
  // The ratios of two runs of a few tens of µs swing on a busy host: a wide tolerance for them.
  EXPECT_EQ(BenchCommand({scene, "--frames", "12", "--baseline", file, "--ratio-tolerance", "0.9"}),
            0);
  // Another frame count changes every per-frame counter: a regression, exit status 1.
  EXPECT_EQ(BenchCommand({scene, "--frames", "10", "--baseline", file}), 1);
}

TEST_F(BenchReplayTest, JsonCarriesTheRunsTimesRatiosAndCounters) {
  const fs::path file = *dir_ / "run.json";
  WriteBenchJson(file, *first_);
  nlohmann::json j;
  std::ifstream(file) >> j;
  EXPECT_EQ(j["scene"], "scene.toml");
  EXPECT_EQ(j["width"], 64);
  EXPECT_EQ(j["frames"], first_->frames);
  EXPECT_EQ(j["probe_path"], "trajectory");
  EXPECT_EQ(j["full_recast_threads"], Options().build_threads);
  EXPECT_EQ(j["times_ms"]["frame_total"]["median"].get<double>(), first_->total_ms.median);
  EXPECT_EQ(j["times_ms"]["frame_total"]["p99"].get<double>(), first_->total_ms.p99);
  EXPECT_EQ(j["times_ms"]["frame_total"]["count"], first_->frames - 1);
  EXPECT_EQ(j["times_ms"]["full_composite"].get<double>(), first_->full_composite_ms);
  EXPECT_EQ(j["times_ms"]["full_recast"].get<double>(), first_->full_recast_ms);
  EXPECT_EQ(j["counters"]["pixels"].get<double>(), first_->counters.at("pixels"));
  EXPECT_EQ(j["ratios"]["full_composite_over_frame"].get<double>(),
            first_->ratios.at("full_composite_over_frame"));
}

TEST_F(BenchReplayTest, CommandWritesJsonAndChecksItsPathFirst) {
  const std::string scene = (*dir_ / "scene.toml").string();
  const fs::path file = *dir_ / "command_run.json";
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(BenchCommand({scene, "--frames", "4", "--json", file.string()}), 0);
  EXPECT_THAT(::testing::internal::GetCapturedStdout(), HasSubstr("wrote " + file.string()));
  nlohmann::json j;
  std::ifstream(file) >> j;
  EXPECT_EQ(j["frames"], 4);
  EXPECT_THAT(
      [&] {
        BenchCommand({scene, "--json", (*dir_ / "no" / "run.json").string()});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr(
          "no/run.json: --json: the folder '" + (*dir_ / "no").string() + "' does not exist")));
  EXPECT_THAT(
      [&] {
        BenchCommand({scene, "--json", dir_->path().string()});
      },
      ::testing::ThrowsMessage<InputError>(
          HasSubstr("--json: found a folder, expected a file name")));
}

}  // namespace
}  // namespace superz
