#include "superz/devices/trajectory_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "superz/base/check.h"
#include "superz/base/warnings.h"
#include "tests/support/bounded_run.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

class TrajectoryIo : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // The InputError message of reading text from a file named name.
  std::string ErrorOf(const std::string& name, const std::string& text) {
    const std::string path = Write(name, text);
    try {
      ReadTrajectory(path);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no InputError for " << name;
    return "";
  }

  testing::TempDir dir_;
};

const char* kHeader = "t,x,y,z,qw,qx,qy,qz\n";

TEST_F(TrajectoryIo, ReadsCsvWithOptionalColumnsInAnyOrder) {
  const std::string path = Write("a.csv",
                                 "x, y ,z,t,qw,qx,qy,qz,buttons,fx,fy,fz\r\n"
                                 "1,2,3,0.0,1,0,0,0,0,0.5,0,0\r\n"
                                 "\n"
                                 "4,5,6,0.5,0,0,0,1,2,0,+0.25,-1e-1\n"
                                 "\n");
  const Trajectory trajectory = ReadTrajectory(path);
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_EQ(trajectory.t[1], 0.5);
  EXPECT_EQ(trajectory.p_WD[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(trajectory.R_WD[1].z(), 1.0);
  EXPECT_EQ(trajectory.buttons[1], 2u);
  EXPECT_EQ(trajectory.f_W[1], Eigen::Vector3d(0, 0.25, -0.1));
}

TEST_F(TrajectoryIo, CsvRoundTripIsStableAtNineDigits) {
  Trajectory trajectory;
  for (int i = 0; i < 50; ++i) {
    TrajectorySample s;
    s.t = i / 250.0;
    s.p_WD = Eigen::Vector3d(64 + std::sin(i * 0.1) * 3.0001, -1.0 / 3 * i, 1e-7 * i);
    s.R_WD = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    s.buttons = std::uint32_t(i % 3);
    s.f_W = Eigen::Vector3d(0.1 * i, 0, -0.2);
    trajectory.AddSample(s, true, true);
  }
  const std::string text = FormatTrajectoryCsv(trajectory);
  const std::string path = Write("round.csv", text);
  const Trajectory back = ReadTrajectory(path);
  ASSERT_EQ(back.size(), trajectory.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_NEAR(back.t[i], trajectory.t[i], 1e-9 * std::max(1.0, trajectory.t[i]));
    EXPECT_NEAR((back.p_WD[i] - trajectory.p_WD[i]).norm(), 0, 1e-6);
    EXPECT_NEAR(back.R_WD[i].angularDistance(trajectory.R_WD[i]), 0, 1e-8);
    EXPECT_EQ(back.buttons[i], trajectory.buttons[i]);
  }
  // Formatting what was read gives the same text: the format is a fixed point.
  EXPECT_EQ(FormatTrajectoryCsv(back), text);
}

TEST_F(TrajectoryIo, ReadsDeviceLogInMetresAndAxisAngle) {
  const std::string path = Write("log.txt",
                                 "TIME POSITION ORIENTATION VELOCITY BUTTONS\n"
                                 "0.000  0.010 0.020 0.030  0 0 1 0   0 0 0  0\n"
                                 "0.001  0.011 0.020 0.030  0 0 1 1.5707963267948966  1 0 0  1\n");
  const Trajectory trajectory = ReadTrajectory(path);
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_NEAR((trajectory.p_WD[1] - Eigen::Vector3d(11, 20, 30)).norm(), 0, 1e-12);
  EXPECT_NEAR(trajectory.R_WD[1].angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))),
              0, 1e-12);
  EXPECT_EQ(trajectory.buttons[1], 1u);
  EXPECT_FALSE(trajectory.has_force());
}

TEST_F(TrajectoryIo, DeviceLogPrefersNonRawColumns) {
  const std::string path = Write("log2.txt",
                                 "TIME RAW_POSITION POSITION\n"
                                 "0 9 9 9 0.001 0.002 0.003\n");
  const Trajectory trajectory = ReadTrajectory(path);
  EXPECT_NEAR((trajectory.p_WD[0] - Eigen::Vector3d(1, 2, 3)).norm(), 0, 1e-12);
}

TEST_F(TrajectoryIo, EmptyFile) {
  EXPECT_THAT(ErrorOf("empty.csv", ""), HasSubstr("empty.csv:1:1: empty file"));
  EXPECT_THAT(ErrorOf("blank.csv", "\n  \n"), HasSubstr("blank.csv:1:1: empty file"));
  EXPECT_THAT(ErrorOf("header_only.csv", kHeader), HasSubstr("header_only.csv:2:1: no samples"));
}

TEST_F(TrajectoryIo, MissingOrExtraColumns) {
  EXPECT_THAT(ErrorOf("h.csv", "t,x,y,z,qw,qx,qy\n0,0,0,0,1,0,0\n"),
              HasSubstr("h.csv:1:1: header lacks column 'qz'"));
  EXPECT_THAT(ErrorOf("u.csv", "t,x,y,z,qw,qx,qy,qz,speed\n"),
              HasSubstr("u.csv:1:21: unknown column 'speed'"));
  EXPECT_THAT(ErrorOf("d.csv", "t,x,y,x,qw,qx,qy,qz\n"),
              HasSubstr("d.csv:1:7: column 'x' appears twice (first at column 3)"));
  EXPECT_THAT(ErrorOf("f.csv", "t,x,y,z,qw,qx,qy,qz,fx,fy\n"),
              HasSubstr("f.csv:1:1: force columns must be all of fx,fy,fz or none"));
  EXPECT_THAT(ErrorOf("m.csv", std::string(kHeader) + "0,1,2,3,1,0,0,0\n0.1,1,2,3,1,0,0\n"),
              HasSubstr("m.csv:3:16: row has 7 fields, the header has 8 (missing 'qz')"));
  EXPECT_THAT(ErrorOf("e.csv", std::string(kHeader) + "0,1,2,3,1,0,0,0,7\n"),
              HasSubstr("e.csv:2:17: row has 9 fields, the header has 8 (extra field '7')"));
  EXPECT_THAT(
      ErrorOf("log.txt", "TIME POSITION\n0 0.1 0.2\n"),
      HasSubstr("log.txt:2:10: row has 3 fields, the header has 4 (missing 'POSITION[2]')"));
  EXPECT_THAT(ErrorOf("log.txt", "TIME POSITION SPEED\n"),
              HasSubstr("log.txt:1:15: unknown DeviceLog column 'SPEED'"));
  EXPECT_THAT(ErrorOf("log.txt", "TIME ORIENTATION\n"), HasSubstr("lacks POSITION"));
  EXPECT_THAT(ErrorOf("what.txt", "hello world\n"),
              HasSubstr("what.txt:1:1: header 'hello world' is neither CSV"));
}

TEST_F(TrajectoryIo, NotANumberNanOrInf) {
  EXPECT_THAT(ErrorOf("n.csv", std::string(kHeader) + "0,1,abc,3,1,0,0,0\n"),
              HasSubstr("n.csv:2:5: column 'y': expected a number, found 'abc'"));
  EXPECT_THAT(ErrorOf("n.csv", std::string(kHeader) + "0,1,,3,1,0,0,0\n"),
              HasSubstr("n.csv:2:5: column 'y': expected a number, found ''"));
  EXPECT_THAT(ErrorOf("nan.csv", std::string(kHeader) + "0,1,2,3,1,0,0,0\n0.1,NaN,2,3,1,0,0,0\n"),
              HasSubstr("nan.csv:3:5: column 'x': found 'NaN', expected a finite number"));
  EXPECT_THAT(ErrorOf("inf.csv", std::string(kHeader) + "0,1,2,-inf,1,0,0,0\n"),
              HasSubstr("inf.csv:2:7: column 'z': found '-inf', expected a finite number"));
  EXPECT_THAT(ErrorOf("big.csv", std::string(kHeader) + "0,1,2,1e999,1,0,0,0\n"),
              HasSubstr("big.csv:2:7: column 'z': found '1e999', expected a finite number"));
  EXPECT_THAT(ErrorOf("b.csv", "t,x,y,z,qw,qx,qy,qz,buttons\n0,1,2,3,1,0,0,0,-1\n"),
              HasSubstr("b.csv:2:17: column 'buttons': expected an unsigned integer bit mask"));
  EXPECT_THAT(ErrorOf("log.txt", "TIME POSITION\n0 0.1 nan 0.3\n"),
              HasSubstr("log.txt:2:7: column 'POSITION[1]': found 'nan'"));
}

TEST_F(TrajectoryIo, TimestampsMustIncrease) {
  EXPECT_THAT(ErrorOf("dup.csv", std::string(kHeader) + "0,0,0,0,1,0,0,0\n\n0,1,0,0,1,0,0,0\n"),
              HasSubstr("dup.csv:4:1: duplicate timestamp 0 (line 2 has the same)"));
  EXPECT_THAT(ErrorOf("back.csv", std::string(kHeader) +
                                      "0,0,0,0,1,0,0,0\n0.5,0,0,0,1,0,0,0\n 0.25,0,0,0,1,0,0,0\n"),
              HasSubstr("back.csv:4:2: timestamp 0.25 is before the previous one, 0.5 (line 3)"));
}

TEST_F(TrajectoryIo, QuaternionNormTolerance) {
  // Close to unit: normalised with a warning that names the place.
  const std::string path = Write("close.csv", std::string(kHeader) + "0,0,0,0,1.004,0,0,0\n");
  std::vector<std::string> warnings;
  const Trajectory trajectory = ReadTrajectory(path, &warnings);
  EXPECT_NEAR(trajectory.R_WD[0].norm(), 1.0, 1e-15);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("close.csv:2:9: quaternion (qw,qx,qy,qz) has norm 1.004"));
  // Within the silent tolerance: no warning.
  warnings.clear();
  ReadTrajectory(Write("ok.csv", std::string(kHeader) + "0,0,0,0,0.6000001,0.8,0,0\n"), &warnings);
  EXPECT_TRUE(warnings.empty());
  // Far from unit: rejected.
  EXPECT_THAT(ErrorOf("far.csv", std::string(kHeader) + "0,0,0,0,1.5,0,0,0\n"),
              HasSubstr("far.csv:2:9: quaternion (qw,qx,qy,qz) has norm 1.5, expected 1"));
  EXPECT_THAT(ErrorOf("zero.csv", std::string(kHeader) + "0,0,0,0,0,0,0,0\n"),
              HasSubstr("has norm 0, expected 1"));
  EXPECT_THAT(ErrorOf("axis.txt", "TIME POSITION ORIENTATION\n0 0 0 0 0 0 2 0.5\n"),
              HasSubstr("axis.txt:2:9: ORIENTATION axis has norm 2, expected 1"));
}

TEST_F(TrajectoryIo, WithoutAListWarningsGoToTheChannelOncePerFile) {
  ResetWarnings();
  std::vector<std::string> delivered;
  ScopedWarningSink sink{[&](std::string_view, std::string_view m) { delivered.emplace_back(m); }};
  ParseTrajectory(std::string(kHeader) + "0,0,0,0,1.004,0,0,0\n1,0,0,0,1.003,0,0,0\n", "two.csv");
  ASSERT_EQ(delivered.size(), 1u);
  EXPECT_THAT(delivered[0], HasSubstr("two.csv:2:9: quaternion (qw,qx,qy,qz) has norm 1.004"));
  EXPECT_EQ(WarningCountOf("devices.rotation_normalised:two.csv"), 2);
  ResetWarnings();
}

TEST_F(TrajectoryIo, MissingFile) {
  try {
    ReadTrajectory((dir_ / "nope.csv").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("nope.csv: file: found no such file, expected a trajectory file"));
  }
}

TEST_F(TrajectoryIo, SpansPastTheDurationCapAreRefused) {
  // 1e6 s is 1e9 haptic steps at 1 kHz; 1e300 s overflowed llround into a run of 0 steps.
  EXPECT_THAT(ErrorOf("long.csv", "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1e6,0,0,0,1,0,0,0\n"),
              HasSubstr("long.csv:3:1: timestamp 1000000 is 1000000 s after the first (line 2); "
                        "expected a span of at most SUPERZ_MAX_DURATION_S = 86400 s"));
  EXPECT_THAT(ErrorOf("huge.log", "TIME POSITION\n-1e300 0 0 0\n1e300 0 0 0\n"),
              HasSubstr("huge.log:3:1: timestamp 1e+300 is 2e+300 s after the first (line 2)"));
  const std::string ok =
      Write("day.csv", "t,x,y,z,qw,qx,qy,qz\n5,0,0,0,1,0,0,0\n86405,0,0,0,1,0,0,0\n");
  EXPECT_DOUBLE_EQ(ReadTrajectory(ok).duration(), 86400.0);
}

TEST_F(TrajectoryIo, AFifoIsRefusedAtOnce) {
  const std::string path = (dir_ / "pipe.csv").string();
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  const auto result = testing::RunBounded([&] { ReadTrajectory(path); }, 5.0);
  ASSERT_TRUE(result.finished) << "blocked on the FIFO";
  EXPECT_THAT(result.message,
              HasSubstr("pipe.csv: file: found a FIFO (named pipe), expected a trajectory file"));
}

}  // namespace
}  // namespace superz
