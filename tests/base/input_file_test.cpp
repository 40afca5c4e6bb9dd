#include "superz/base/input_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "superz/base/check.h"
#include "tests/support/bounded_run.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using superz::testing::RunBounded;
using superz::testing::TempDir;
using superz::testing::WriteBytes;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(InputFile, ReadsARegularFileWhole) {
  TempDir dir;
  const std::string text = std::string("a\0b", 3) + std::string(100000, 'x');
  WriteBytes(dir / "f.txt", text);
  EXPECT_EQ(ReadRegularFile(dir / "f.txt", "a test file", 1 << 20), text);
  EXPECT_NO_THROW(RequireRegularFile(dir / "f.txt", "a test file"));
}

TEST(InputFile, AFifoIsRefusedAtOnceNamingThePath) {
  TempDir dir;
  const auto fifo = dir / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // In a child with a time limit: opening a FIFO for reading blocks until a writer comes.
  for (const bool read : {false, true}) {
    const auto result = RunBounded(
        [&] {
          if (read)
            ReadRegularFile(fifo, "a trajectory file", 1 << 20);
          else
            RequireRegularFile(fifo, "a trajectory file");
        },
        5.0);
    ASSERT_TRUE(result.finished) << "still blocked after 5 s";
    EXPECT_TRUE(result.threw);
    EXPECT_EQ(result.message, fifo.string() +
                                  ": file: found a FIFO (named pipe), expected a trajectory file "
                                  "(a regular file)");
    EXPECT_LT(result.seconds, 2.0);
  }
}

TEST(InputFile, DirectoriesDevicesAndMissingFilesAreRefused) {
  TempDir dir;
  EXPECT_THAT([&] { ReadRegularFile(dir.path(), "a scene file", 100); },
              ThrowsMessage<InputError>(
                  HasSubstr(": file: found a directory, expected a scene file (a regular file)")));
  EXPECT_THAT([&] { ReadRegularFile("/dev/zero", "a scene file", 100); },
              ThrowsMessage<InputError>(
                  HasSubstr("/dev/zero: file: found a character device, expected a scene file")));
  EXPECT_THAT([&] { RequireRegularFile(dir / "none.toml", "a scene file"); },
              ThrowsMessage<InputError>(
                  HasSubstr("none.toml: file: found no such file, expected a scene file")));
}

TEST(InputFile, AFileLargerThanTheCapIsRefusedNamingTheCap) {
  TempDir dir;
  WriteBytes(dir / "big.csv", std::string(101, 'x'));
  EXPECT_THAT([&] { ReadRegularFile(dir / "big.csv", "a trajectory file", 100); },
              ThrowsMessage<InputError>(HasSubstr(
                  "big.csv: file: found 101 bytes, expected at most SUPERZ_MAX_TEXT_BYTES = 100 "
                  "bytes for a trajectory file")));
  EXPECT_EQ(ReadRegularFile(dir / "big.csv", "a trajectory file", 101).size(), 101u);
}

}  // namespace
}  // namespace superz
