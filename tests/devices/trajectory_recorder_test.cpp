#include "superz/devices/trajectory_recorder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "superz/base/check.h"
#include "superz/base/output_file.h"
#include "superz/devices/trajectory_io.h"
#include "tests/support/read_file.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

class TrajectoryRecorderTest : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  testing::TempDir dir_;
};

// Row i of a deterministic recording.
TrajectorySample Row(std::uint64_t i) {
  TrajectorySample s;
  s.t = 0.001 * double(i);
  s.p_WD = Vector3d(std::sin(0.01 * double(i)) * 30, 0.5 * double(i % 1000), -2.25);
  s.R_WD = Eigen::Quaterniond(Eigen::AngleAxisd(1e-3 * double(i % 3000), Vector3d::UnitX()));
  s.buttons = std::uint32_t(i % 2);
  s.f_W = Vector3d(0.25, -0.125, 1e-3 * double(i % 100));
  return s;
}

using testing::ReadFile;

TEST_F(TrajectoryRecorderTest, RoundTrip) {
  RecorderOptions options;
  options.block_rows = 16;
  options.with_buttons = true;
  options.with_force = true;
  {
    TrajectoryRecorder recorder(Path("r.csv"), options);
    for (int i = 0; i < 100; ++i) recorder.Record(Row(i));
    EXPECT_EQ(recorder.rows_written(), 96u);  // six full blocks so far
  }
  const Trajectory back = ReadTrajectory(Path("r.csv"));
  ASSERT_EQ(back.size(), 100u);
  ASSERT_TRUE(back.has_buttons());
  ASSERT_TRUE(back.has_force());
  for (std::size_t i = 0; i < back.size(); ++i) {
    const TrajectorySample expected = Row(i);
    EXPECT_NEAR(back.t[i], expected.t, 1e-12);
    EXPECT_NEAR((back.p_WD[i] - expected.p_WD).norm(), 0, 1e-6);
    EXPECT_NEAR(back.R_WD[i].angularDistance(expected.R_WD), 0, 1e-8);
    EXPECT_EQ(back.buttons[i], expected.buttons);
    EXPECT_NEAR((back.f_W[i] - expected.f_W).norm(), 0, 1e-9);
  }
}

TEST_F(TrajectoryRecorderTest, DropsRowsThatWouldNotReadBack) {
  TrajectoryRecorder recorder(Path("d.csv"));
  recorder.Record(Row(1));
  recorder.Record(Row(1));  // same time
  recorder.Record(Row(0));  // earlier
  TrajectorySample bad = Row(2);
  bad.p_WD.y() = std::nan("");
  recorder.Record(bad);
  recorder.Record(Row(3));
  recorder.Close();
  recorder.Record(Row(4));  // after close
  EXPECT_EQ(recorder.dropped(), 4u);
  EXPECT_EQ(ReadTrajectory(Path("d.csv")).size(), 2u);
}

TEST_F(TrajectoryRecorderTest, WritesUnderATemporaryNameUntilClose) {
  TrajectoryRecorder recorder(Path("h.csv"));
  const fs::path writing = recorder.writing_path();
  EXPECT_EQ(writing.parent_path(), dir_.path());
  EXPECT_EQ(ReadFile(writing), "t,x,y,z,qw,qx,qy,qz\n");
  EXPECT_FALSE(fs::exists(Path("h.csv")));  // nothing that looks like a whole recording yet
  recorder.Record(Row(0));
  EXPECT_TRUE(recorder.Close());
  EXPECT_FALSE(fs::exists(writing));
  EXPECT_EQ(ReadTrajectory(Path("h.csv")).size(), 1u);
}

TEST_F(TrajectoryRecorderTest, UnwritablePathIsNamed) {
  try {
    TrajectoryRecorder recorder(Path("no/such/dir/x.csv"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                ::testing::HasSubstr("no/such/dir/x.csv: cannot create a file in the "
                                     "folder '" +
                                     Path("no/such/dir") + "': No such file or directory"));
  }
}

TEST_F(TrajectoryRecorderTest, DiskFullDropsTheRecordingAndSaysWhy) {
  RecorderOptions options;
  options.block_rows = 8;
  SetOutputFaultForTesting(OutputFault{.file_name = "full.csv", .at_byte = 1000});
  TrajectoryRecorder recorder(Path("full.csv"), options);
  for (int i = 0; i < 100; ++i) recorder.Record(Row(i));  // Record itself never throws
  SetOutputFaultForTesting(std::nullopt);
  EXPECT_FALSE(recorder.Close());
  EXPECT_EQ(recorder.write_errors(), 1u);
  EXPECT_THAT(recorder.error(),
              ::testing::HasSubstr(Path("full.csv") + ": writing failed after 1000 bytes: No "
                                                      "space left on device"));
  EXPECT_GT(recorder.dropped(), 0u);       // the rows after the failure
  EXPECT_TRUE(fs::is_empty(dir_.path()));  // neither the final name nor the temporary
}

TEST_F(TrajectoryRecorderTest, SigkillLosesAtMostTheLastBlock) {
  constexpr std::size_t kBlock = 64;
  // The child publishes how many rows it has appended, in memory shared with the parent.
  void* shared = ::mmap(nullptr, sizeof(std::atomic<std::uint64_t>), PROT_READ | PROT_WRITE,
                        MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(shared, MAP_FAILED);
  auto* appended = new (shared) std::atomic<std::uint64_t>(0);
  const std::string path = Path("killed.csv");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RecorderOptions options;
    options.block_rows = kBlock;
    options.with_buttons = true;
    TrajectoryRecorder recorder(path, options);
    for (std::uint64_t i = 0;; ++i) {
      recorder.Record(Row(i));
      appended->store(i + 1, std::memory_order_release);
      if (i % 8 == 0) ::usleep(50);  // record at a steady pace, like a servo loop
    }
  }
  // Kill it mid-recording, at a moment unrelated to its block boundaries.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (appended->load() < 10 * kBlock + 17 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  const std::uint64_t rows_appended = appended->load();
  ::munmap(shared, sizeof(std::atomic<std::uint64_t>));
  ASSERT_GE(rows_appended, 10 * kBlock);

  // Nothing under the final name; the temporary reads back with no error, holds whole blocks,
  // and misses at most one block.
  EXPECT_FALSE(fs::exists(path));
  std::vector<fs::path> temporaries;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_.path()))
    if (e.path().filename().string().starts_with(kOutputTempPrefix)) temporaries.push_back(e);
  ASSERT_EQ(temporaries.size(), 1u);
  ASSERT_TRUE(temporaries[0].filename().string().ends_with("-killed.csv"));
  const std::string kept = temporaries[0].string();
  const Trajectory back = ReadTrajectory(kept);
  EXPECT_EQ(back.size() % kBlock, 0u);
  EXPECT_LE(back.size(), rows_appended + 1);  // +1: killed between Record and the publication
  EXPECT_GE(back.size() + kBlock, rows_appended);
  for (std::size_t i = 0; i < back.size(); ++i) {
    ASSERT_NEAR((back.p_WD[i] - Row(i).p_WD).norm(), 0, 1e-6) << i;
    ASSERT_EQ(back.buttons[i], Row(i).buttons) << i;
  }
  const std::string text = ReadFile(kept);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace superz
