
#include <gmock/gmock.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "superz/geometry/volume_io.h"
#include "superz/render/deep_exr.h"
#include "superz/render/image.h"
#include "tests/support/csv_table.h"
#include "tests/support/read_file.h"
#include "tests/support/superz_cli.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const fs::path kSource = SUPERZ_SOURCE_DIR;

using testing::Superz;

std::string Read(const fs::path& p) { return testing::ReadFile(p); }

TEST(Cli, UnknownCommandAndOptionFail) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Superz({"frobnicate"}), 2);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("unknown command 'frobnicate'"));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Superz({"render", "x.toml", "--out", "x.png", "--colour", "red"}), 2);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              HasSubstr("superz render: unknown option '--colour'"));
}

TEST(Cli, VersionNamesTheReleaseAndTheBuild) {
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"--version"}), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_THAT(out, ::testing::ContainsRegex("^superz [0-9]+\\.[0-9]+\\.[0-9]+\n"));
  EXPECT_THAT(out, HasSubstr("build; geometry (OSMesa): "));
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"--help"}), 0);
  EXPECT_THAT(::testing::internal::GetCapturedStdout(), HasSubstr("superz --version"));
}

TEST(Cli, EveryCommandHasHelp) {
  // Each command's help: its usage line, the start of its description (the user documentation
  // of what it does and writes), and one of its own options with that option's description.
  const std::vector<std::vector<std::string>> expected = {
      {"info", "A volume (.inr, .inr.gz", "--labels", "as labels"},
      {"render", "Renders one frame of SCENE", "--reference [FILE]", "per-sample ray cast"},
      {"run", "Replays the scene's device (its trajectory)", "--no-preview",
       "write none of preview.gif, contact_sheet.png and preview.mp4"},
      {"record", "Records a trajectory from the virtual device", "--seed N", "tremor's seed"},
      {"report", "Error against run time (the paper's Figs. 29-32)", "--quick", "a small sweep"},
      {"bench", "Frame-time regression check", "--update-baseline", "write the run's counters"},
      {"view", "Opens a window showing the scene's super-z composite", "--screenshot FILE.png",
       "the window's framebuffer"},
      {"export", "Writes what a peer renderer needs", "--out DIR", "the folder to write"},
  };
  for (const std::vector<std::string>& e : expected) {
    ::testing::internal::CaptureStdout();
    EXPECT_EQ(Superz({e[0], "--help"}), 0) << e[0];
    const std::string help = ::testing::internal::GetCapturedStdout();
    EXPECT_THAT(help, HasSubstr("usage: superz " + e[0] + " ")) << e[0];
    for (std::size_t i = 1; i < e.size(); ++i) EXPECT_THAT(help, HasSubstr(e[i])) << e[0];
  }
  // run's help still explains the outputs and the interrupt.
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"run", "-h"}), 0);
  const std::string run = ::testing::internal::GetCapturedStdout();
  for (const char* text : {"haptics.csv (per haptic", "summary.json", "contact_sheet.png",
                           "DIR must be new or empty", "Ctrl-C (SIGINT)"})
    EXPECT_THAT(run, HasSubstr(text));
}

TEST(Cli, UsageErrorsNameTheOptionAndExit2) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"run", "s.toml", "--out", "d", "--duration", "-1"},
       "superz run: --duration: expected a number in [0, 1e6], got '-1'"},
      {{"view", "s.toml", "--scale", "65"},
       "superz view: --scale: expected an integer in [1, 64], got '65'"},
      {{"render", "s.toml", "--out"}, "superz render: --out: "},
      {{"record", "s.toml"}, "superz record: --out is required"},
      {{"export", "--out", "d"}, "superz export: SCENE is required"},
      {{"bench", "a.toml", "b.toml"}, "superz bench: unexpected argument 'b.toml'"},
      {{"info", "--lables", "a.nii"}, "superz info: unknown option '--lables'"},
  };
  for (const auto& [args, expected] : cases) {
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(Superz(args), 2) << expected;
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_THAT(err, HasSubstr(expected));
    EXPECT_THAT(err, HasSubstr("usage: superz " + args[0] + " ")) << expected;
  }
  // Top level: an unknown command or option lists the commands.
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Superz({"--frobnicate"}), 2);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, HasSubstr("superz: unknown option '--frobnicate'"));
  EXPECT_THAT(err, ::testing::ContainsRegex("\n  export +SCENE --out DIR: the scene's volumes"));
}

TEST(Cli, InfoListsLabelsOfAVolume) {
  const testing::TempDir dir("cli");
  GridGeometry g;
  g.dims = {4, 3, 2};
  g.spacing = {0.5, 0.5, 2.0};
  g.origin = {-0.0, -3.0, 0.0};  // a negative zero, as scanners write it, prints as 0
  std::vector<std::uint16_t> labels(24, 0);
  for (int i = 0; i < 5; ++i) labels[i] = 7;
  SaveNifti(dir / "labels.nii.gz", LabelVolume(g, labels, 8));
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"info", (dir / "labels.nii.gz").string()}), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_THAT(out, HasSubstr("dimensions: 4 x 3 x 2"));
  EXPECT_THAT(out, HasSubstr("spacing: 0.5 0.5 2 mm"));
  EXPECT_THAT(out, HasSubstr("origin: 0 -3 0 mm"));
  EXPECT_THAT(out, HasSubstr("7: 5 voxels"));
  EXPECT_THAT(out, HasSubstr("0: 19 voxels"));
}

TEST(Cli, InfoPrintsTheDirectionWorldBoundsAndSegments) {
  const testing::TempDir dir("cli");
  // LPS, i along posterior (LPS +y), j along left (LPS +x): in RAS i → −y, j → −x.
  testing::WriteBytes(dir / "turned.seg.nrrd",
                      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 4 1\n"
                      "space: left-posterior-superior\nspace directions: (0,2,0) (1,0,0) (0,0,3)\n"
                      "space origin: (10,20,30)\nencoding: raw\nSegment0_Name:=skin\n"
                      "Segment0_Color:=0.5 0.25 1\nSegment0_LabelValue:=1\n\n" +
                          std::string(8, '\x01'));
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"info", (dir / "turned.seg.nrrd").string()}), 0);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_THAT(out, HasSubstr("origin: -10 -20 30 mm"));
  EXPECT_THAT(out, HasSubstr("direction (RAS; columns: i, j, k axes): [[0, -1, 0], [-1, 0, 0], "
                             "[0, 0, 1]]"));
  // x: −10 − j·1 for j in −0.5..3.5; y: −20 − i·2 for i in −0.5..1.5; z: 30 + 3·(−0.5..0.5).
  EXPECT_THAT(out, HasSubstr("world bounds (RAS): [-13.5, -9.5] x [-23, -19] x [28.5, 31.5] mm"));
  EXPECT_THAT(out, HasSubstr("label 1: skin, colour 0.5 0.25 1"));
}

TEST(Cli, InfoOfAnIntensityVolumeGivesRangePercentilesAndHistogram) {
  // 8-bit intensities 0..199 along x (a scan, not a segmentation): 200 distinct values.
  const testing::TempDir dir("cli");
  GridGeometry g;
  g.dims = {200, 2, 1};
  std::vector<std::uint16_t> v(g.num_voxels());
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 200; ++i) v[g.Index(i, j, 0)] = std::uint16_t(i);
  SaveNifti(dir / "scan.nii.gz", LabelVolume(g, v, 8));
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"info", (dir / "scan.nii.gz").string()}), 0);
  std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_THAT(out, HasSubstr("200 distinct values: read as intensities"));
  EXPECT_THAT(out, HasSubstr("range: 0 to 199"));
  EXPECT_THAT(out, HasSubstr("mean: 99.5"));
  EXPECT_THAT(out, HasSubstr("p50 100,"));  // nearest rank: the 200th of 400 sorted values
  EXPECT_THAT(out, HasSubstr("p1 2,"));
  EXPECT_THAT(out, HasSubstr("histogram (16 bins of 12.4375)"));
  EXPECT_THAT(out, Not(HasSubstr("labels:")));
  // Asked for, its values are listed as labels.
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"info", (dir / "scan.nii.gz").string(), "--labels"}), 0);
  out = ::testing::internal::GetCapturedStdout();
  EXPECT_THAT(out, HasSubstr("labels:"));
  EXPECT_THAT(out, HasSubstr("199: 2 voxels"));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Superz({"info", (dir / "scan.nii.gz").string(), "--labels", "--intensities"}), 1);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("give at most one"));
}

TEST(Cli, InfoOfAMissingFileFailsWithItsName) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Superz({"info", "/no/such/file.nii"}), 1);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("/no/such/file.nii"));
}

TEST(Cli, RenderWritesTheImageAndStats) {
  const testing::TempDir dir("cli");
  std::ofstream(dir / "s.toml") << "[volume]\nphantom = \"spheres\"\nsize = [24, 24, 24]\n"
                                   "[render]\nwidth = 32\nheight = 32\nstep = 1.0\n";
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"render", (dir / "s.toml").string(), "--out", (dir / "a.png").string(),
                    "--stats", (dir / "a.json").string(), "--set", "render.delta=0.5"}),
            0);
  ::testing::internal::GetCapturedStdout();
  EXPECT_GT(fs::file_size(dir / "a.png"), 100u);
  EXPECT_THAT(Read(dir / "a.json"), HasSubstr("\"delta\": 0.5"));
}

// --set twice on one key: both applied, in order (the second wins); --flag=value works.
TEST(Cli, RenderAppliesEachSetInOrderAndTakesEqualsValues) {
  const testing::TempDir dir("cli");
  std::ofstream(dir / "s.toml") << "[volume]\nphantom = \"spheres\"\nsize = [24, 24, 24]\n"
                                   "[render]\nwidth = 32\nheight = 32\nstep = 1.0\n";
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"render", (dir / "s.toml").string(), "--out=" + (dir / "a.png").string(),
                    "--set", "render.width=16", "--set=render.height=8", "--set", "render.width=12",
                    "--stats=" + (dir / "a.json").string()}),
            0);
  ::testing::internal::GetCapturedStdout();
  const auto stats = nlohmann::json::parse(Read(dir / "a.json"));
  EXPECT_EQ(stats["width"], 12);
  EXPECT_EQ(stats["height"], 8);
  EXPECT_EQ(ReadImage(dir / "a.png").width, 12);
}

TEST(Cli, RenderChecksEveryOutputPathBeforeAnyWork) {
  // A bad --deep used to be found after the image was written; now nothing is written at all.
  const testing::TempDir dir("cli");
  std::ofstream(dir / "s.toml") << "[volume]\nphantom = \"spheres\"\nsize = [24, 24, 24]\n"
                                   "[render]\nwidth = 32\nheight = 32\nstep = 1.0\n";
  const std::string scene = (dir / "s.toml").string(), image = (dir / "a.png").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--deep", (dir / "missing" / "d.exr").string()},
       "--deep: the folder '" + (dir / "missing").string() + "' does not exist"},
      {{"--stats", dir.path().string()}, "--stats: found a folder, expected a file name"},
      {{"--overlap", (dir / "o.jpg").string()}, "--overlap: unknown image extension \".jpg\""},
      {{"--reference", (dir / "missing" / "r.png").string()}, "--reference: the folder"},
  };
  for (const auto& [extra, expected] : cases) {
    std::vector<std::string> args = {"render", scene, "--out", image};
    args.insert(args.end(), extra.begin(), extra.end());
    ::testing::internal::CaptureStderr();
    ::testing::internal::CaptureStdout();
    EXPECT_EQ(Superz(args), 1) << expected;
    ::testing::internal::GetCapturedStdout();
    EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr(expected));
    EXPECT_FALSE(fs::exists(image)) << expected;
  }
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Superz({"render", scene, "--out", (dir / "a.jpg").string()}), 1);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              HasSubstr("--out: unknown image extension \".jpg\", expected .png, .pfm or .exr"));
}

TEST(Cli, RenderWritesDeepBufferAndMeasuresItAgainstTheReference) {
  const testing::TempDir dir("cli");
  std::ofstream(dir / "s.toml") << "[volume]\nphantom = \"spheres\"\nsize = [24, 24, 24]\n"
                                   "[render]\nwidth = 32\nheight = 32\nstep = 1.0\n"
                                   "[probe]\nmesh = \"sphere\"\nposition = [12, 12, 12]\n";
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"render", (dir / "s.toml").string(), "--out", (dir / "a.exr").string(),
                    "--reference", (dir / "ref.exr").string(), "--deep",
                    (dir / "deep.exr").string(), "--stats", (dir / "a.json").string()}),
            0);
  EXPECT_THAT(::testing::internal::GetCapturedStdout(), HasSubstr("exact mode error"));
  const auto stats = nlohmann::json::parse(Read(dir / "a.json"));
  EXPECT_TRUE(stats["has_geometry"].get<bool>());
  // Exact mode with the probe merged stays within the DESIGN target of its reference.
  EXPECT_LT(stats["reference"]["mean_opacity_error"].get<double>(), 0.01);
  EXPECT_TRUE(fs::exists(dir / "ref.exr"));
  EXPECT_EQ(ReadDeepExr(dir / "deep.exr").num_segments(),
            stats["lists"]["segments"].get<std::size_t>());
}

TEST(Cli, RecordRegeneratesACommittedTrajectoryBitForBit) {
  const testing::TempDir dir("cli");
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(Superz({"record", (kSource / "scenes/default.toml").string(), "--script",
                    (kSource / "scenes/trajectories/approach.waypoints").string(), "--out",
                    (dir / "approach.csv").string()}),
            0);
  ::testing::internal::GetCapturedStdout();
  const std::string committed = Read(kSource / "scenes/trajectories/approach.csv");
  ASSERT_FALSE(committed.empty());
  EXPECT_EQ(Read(dir / "approach.csv"), committed);
}

// The haptics.csv columns that are not wall-clock timings (*_us), row by row.
std::string WithoutTimings(const std::string& csv) {
  const testing::CsvTable table = testing::ParseCsv(csv);
  std::string out;
  for (const auto& row : table.rows) {
    for (std::size_t i = 0; i < row.size(); ++i)
      if (!table.header[i].ends_with("_us")) out += row[i] + ",";
    out += "\n";
  }
  return out;
}

// Two `superz run` processes on the same scene and trajectory (dynamic replay: the hand, the
// device's dynamics and the proxies all in the loop) write the same forces to the last bit.
TEST(Cli, RunIsBitIdenticalAcrossTwoProcesses) {
  const testing::TempDir dir("cli");
  const std::string run = std::string(SUPERZ_BINARY_DIR) + "/bin/superz run " +
                          (kSource / "scenes/default.toml").string() +
                          " --no-frames --set device.trajectory=trajectories/press_hard.csv"
                          " --set device.replay=dynamic --set sim.duration=1.5 --out ";
  for (const char* name : {"a", "b"})
    ASSERT_EQ(std::system((run + (dir / name).string() + " > /dev/null 2>&1").c_str()), 0);
  const std::string a = WithoutTimings(Read(dir / "a" / "haptics.csv"));
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 1000);
  EXPECT_EQ(a, WithoutTimings(Read(dir / "b" / "haptics.csv")));
}

TEST(Cli, RecordNeedsAScript) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Superz({"record", (kSource / "scenes/default.toml").string(), "--out", "/tmp/x.csv"}),
            1);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("no waypoint script"));
}

}  // namespace
}  // namespace superz
