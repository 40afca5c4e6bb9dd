// `superz run` end to end: its folder (fresh, or --force), SIGINT and SIGTERM, and a full disk
// while it writes (issues 16 and 17). The signal tests run the superz program as a child.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "app/cli.h"
#include "superz/base/output_file.h"
#include "superz/render/image.h"
#include "tests/support/csv_table.h"
#include "tests/support/read_file.h"
#include "tests/support/small_knee_scene.h"
#include "tests/support/temp_dir.h"

extern char** environ;

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

// The small knee with the probe on a trajectory; frames at 20 Hz for as long as --duration says.
constexpr const char* kRunParts = R"(
[probe]
mesh = "probe"
[device]
kind = "trajectory"
trajectory = "probe.csv"
[sim]
haptic_rate = 200
frame_rate = 20
)";

class RunCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::WriteBytes(dir_ / "s.toml", testing::SmallKneeScene(32) + kRunParts);
    testing::WriteBytes(dir_ / "probe.csv",
                        "t,x,y,z,qw,qx,qy,qz\n0,23.5,-5,40,1,0,0,0\n0.5,23.5,18,20,1,0,0,0\n");
  }
  ~RunCommandTest() override { SetOutputFaultForTesting(std::nullopt); }

  // `superz run` in this process; stderr captured into error_.
  int Run(const fs::path& out, const std::string& duration, bool force = false) {
    std::vector<std::string> args = {
        "superz", "run", (dir_ / "s.toml").string(), "--out", out.string(), "--duration", duration};
    if (force) args.push_back("--force");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    const int status = RunCli(int(argv.size()), argv.data());
    ::testing::internal::GetCapturedStdout();
    error_ = ::testing::internal::GetCapturedStderr();
    return status;
  }

  testing::TempDir dir_{"run_command"};
  std::string error_;
};

// The frame images under their final names.
std::vector<fs::path> Pngs(const fs::path& frames) {
  std::vector<fs::path> pngs;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(frames, ec))
    if (e.path().extension() == ".png" &&
        !e.path().filename().string().starts_with(kOutputTempPrefix))
      pngs.push_back(e.path());
  return pngs;
}

// Every file under `dir` whose name is an OutputFile temporary.
std::vector<std::string> Temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().starts_with(kOutputTempPrefix))
      found.push_back(e.path().string());
  return found;
}

std::size_t Rows(const fs::path& csv) {
  return testing::ParseCsv(testing::ReadFile(csv)).rows.size();
}

// A child `superz run` that has written `frames` frames is sent `signal`; returns its wait status
// (or kills it and fails the test after a minute: never a hang).
int InterruptChildRun(const fs::path& scene, const fs::path& out, int frames, int signal,
                      const fs::path& log) {
  const std::string superz = std::string(SUPERZ_BINARY_DIR) + "/bin/superz";
  std::vector<std::string> args = {
      superz,       "run",        scene.string(), "--out",
      out.string(), "--duration", "600"};  // far longer than the test waits
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, superz.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(spawned, 0) << superz;
  if (spawned != 0) return -1;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  int status = 0;
  bool signalled = false;
  while (Clock::now() < deadline) {
    if (::waitpid(child, &status, WNOHANG) == child) return status;  // ended by itself
    if (!signalled && Pngs(out / "frames").size() >= std::size_t(frames)) {
      ::kill(child, signal);
      signalled = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, &status, 0);
  ADD_FAILURE() << "superz run did not end within a minute" << (signalled ? " of the signal" : "");
  return status;
}

class InterruptedRun : public RunCommandTest, public ::testing::WithParamInterface<int> {};

TEST_P(InterruptedRun, LeavesCompleteFilesAndASummarySayingItStopped) {
  const int signal = GetParam();
  const fs::path out = dir_ / "out";
  const int status = InterruptChildRun(dir_ / "s.toml", out, 5, signal, dir_ / "log.txt");
  const std::string log = testing::ReadFile(dir_ / "log.txt");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal) << log;
  EXPECT_THAT(log, HasSubstr(std::string("superz run: stopped by ") +
                             (signal == SIGINT ? "SIGINT" : "SIGTERM") + " after "));

  const auto summary = nlohmann::json::parse(testing::ReadFile(out / "summary.json"));
  EXPECT_FALSE(summary["complete"].get<bool>());
  const std::size_t frames = summary["frames"].get<std::size_t>();
  EXPECT_GE(frames, 5u);
  EXPECT_LT(frames, summary["frames_planned"].get<std::size_t>());
  // Every frame file is a whole image, one per frames.csv row, numbered 0 .. frames-1.
  const std::vector<fs::path> pngs = Pngs(out / "frames");
  EXPECT_EQ(pngs.size(), frames);
  EXPECT_EQ(Rows(out / "frames.csv"), frames);
  for (std::size_t i = 0; i < frames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.png", i);
    const Image image = ReadImage(out / "frames" / name);  // throws on a cut PNG
    EXPECT_EQ(image.width, 32) << name;
  }
  EXPECT_EQ(Rows(out / "haptics.csv"), summary["haptic_steps"].get<std::size_t>());
  EXPECT_GT(summary["haptic_steps"].get<std::size_t>(), 0u);
  EXPECT_EQ(ReadImage(out / "last_frame.png").width, 32);
  EXPECT_EQ(Temporaries(out), std::vector<std::string>{});
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptedRun, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& signal_info) {
                           return signal_info.param == SIGINT ? "SIGINT" : "SIGTERM";
                         });

TEST_F(RunCommandTest, AStaleFolderIsRefusedAndForceReplacesIt) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(Run(out, "0.5"), 0) << error_;  // 11 frames
  ASSERT_EQ(Pngs(out / "frames").size(), 11u);
  EXPECT_TRUE(
      nlohmann::json::parse(testing::ReadFile(out / "summary.json"))["complete"].get<bool>());

  EXPECT_EQ(Run(out, "0.2"), 1);
  EXPECT_THAT(error_, HasSubstr(out.string() + ": --out: the run's folder is not empty"));
  EXPECT_THAT(error_, HasSubstr("--force"));
  EXPECT_EQ(Pngs(out / "frames").size(), 11u);  // untouched

  ASSERT_EQ(Run(out, "0.2", true), 0) << error_;  // 5 frames, and no stale ones beside them
  EXPECT_EQ(Pngs(out / "frames").size(), 5u);
  EXPECT_FALSE(fs::exists(out / "frames" / "frame_00005.png"));
  EXPECT_EQ(Rows(out / "frames.csv"), 5u);
  EXPECT_EQ(nlohmann::json::parse(testing::ReadFile(out / "summary.json"))["frames"], 5);

  testing::WriteBytes(out / "notes.txt", "mine");
  EXPECT_EQ(Run(out, "0.2", true), 1);
  EXPECT_THAT(error_, HasSubstr("the folder also holds 'notes.txt'; nothing was removed"));
  EXPECT_EQ(Pngs(out / "frames").size(), 5u);
  EXPECT_EQ(testing::ReadFile(out / "notes.txt"), "mine");
}

// A full disk while the run writes a frame, a CSV or the summary: exit 1, the file and the
// reason named, nothing under that file's final name, no temporary left, no summary.
TEST_F(RunCommandTest, ADiskFullFailsTheRunWithoutAFileThatLooksComplete) {
  for (const char* name : {"frame_00003.png", "frames.csv", "haptics.csv", "summary.json"}) {
    const fs::path out = dir_ / (std::string("out_") + name);
    SetOutputFaultForTesting(OutputFault{.file_name = name, .at_byte = 60});
    EXPECT_EQ(Run(out, "0.5"), 1) << name;
    SetOutputFaultForTesting(std::nullopt);
    EXPECT_THAT(error_, HasSubstr(name)) << error_;
    EXPECT_THAT(error_, HasSubstr(": writing failed after 60 bytes: No space left on device"))
        << error_;
    const fs::path file =
        std::string(name).starts_with("frame_") ? out / "frames" / name : out / name;
    EXPECT_THAT(error_, HasSubstr(file.string())) << error_;
    EXPECT_FALSE(fs::exists(file)) << name;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << name;
    EXPECT_EQ(Temporaries(out), std::vector<std::string>{}) << name;
  }
  // The frames before the one that failed are whole; none after it was written.
  const fs::path frames = dir_ / "out_frame_00003.png" / "frames";
  EXPECT_EQ(Pngs(frames).size(), 3u);
  EXPECT_EQ(ReadImage(frames / "frame_00002.png").width, 32);
}

}  // namespace
}  // namespace superz
