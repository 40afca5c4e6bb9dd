#include "superz/sim/run_folder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "superz/base/check.h"
#include "tests/support/read_file.h"
#include "tests/support/scratch_mount.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Every file under the folder, relative, sorted.
std::vector<std::string> Files(const fs::path& dir) {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    files.push_back(fs::relative(e.path(), dir).string());
  std::sort(files.begin(), files.end());
  return files;
}

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class RunFolderTest : public ::testing::Test {
 protected:
  // An earlier run's outputs: ten frames, the CSVs, the summary and a killed run's temporary.
  void WriteEarlierRun() {
    fs::create_directories(out_ / "frames");
    for (int i = 0; i < 10; ++i)
      testing::WriteBytes(out_ / "frames" / ("frame_0000" + std::to_string(i) + ".png"), "png");
    for (const char* name :
         {"frames.csv", "haptics.csv", "summary.json", "last_frame.png", "preview.gif",
          "contact_sheet.png", "preview.mp4", ".superz-tmp-123-0-haptics.csv"})
      testing::WriteBytes(out_ / name, "x");
    testing::WriteBytes(out_ / "frames" / ".superz-tmp-123-1-frame_00010.png", "");
  }
  testing::TempDir dir_{"run_folder"};
  fs::path out_ = dir_ / "out";
};

TEST(IsRunOutput, NamesExactlyWhatARunWrites) {
  for (const char* name :
       {"frames.csv", "haptics.csv", "summary.json", "last_frame.png", "preview.gif",
        "contact_sheet.png", "preview.mp4", "frames/frame_00000.png", "frames/frame_123456.png",
        ".superz-tmp-9-0-summary.json", "frames/.superz-tmp-9-1-frame_00001.png"})
    EXPECT_TRUE(IsRunOutput(name)) << name;
  for (const char* name : {"notes.txt", "frames", "frames/frame_0001.png", "frames/frame_0000a.png",
                           "frames/other.png", "sub/frames.csv", "frames/frames.csv",
                           "frame_00000.png", "frames/sub/frame_00000.png", "summary.json.bak"})
    EXPECT_FALSE(IsRunOutput(name)) << name;
}

TEST_F(RunFolderTest, AMissingFolderIsCreatedAndAnEmptyOneTaken) {
  PrepareRunFolder(out_ / "deeper", false, "--out");
  EXPECT_TRUE(fs::is_directory(out_ / "deeper"));
  PrepareRunFolder(out_ / "deeper", false, "--out");
  EXPECT_TRUE(fs::is_empty(out_ / "deeper"));  // the writability probe left nothing
}

TEST_F(RunFolderTest, AnEarlierRunIsRefusedWithoutForceAndNothingRemoved) {
  WriteEarlierRun();
  const std::vector<std::string> before = Files(out_);
  EXPECT_EQ(ErrorOf([&] { PrepareRunFolder(out_, false, "--out"); }),
            out_.string() +
                ": --out: the run's folder is not empty (it holds '.superz-tmp-123-0-haptics.csv', "
                "'contact_sheet.png' and 17 more); give a new or empty folder, or --force to "
                "replace an earlier run's outputs there");
  EXPECT_EQ(Files(out_), before);
}

TEST_F(RunFolderTest, ForceRemovesAnEarlierRunsFilesAndOnlyThose) {
  WriteEarlierRun();
  PrepareRunFolder(out_, true, "--out");
  EXPECT_TRUE(fs::is_directory(out_));
  EXPECT_EQ(Files(out_), std::vector<std::string>{});
}

TEST_F(RunFolderTest, ForceRefusesAFolderWithFilesSuperzDidNotWrite) {
  WriteEarlierRun();
  testing::WriteBytes(out_ / "notes.txt", "mine");
  testing::WriteBytes(out_ / "frames" / "other.png", "mine");
  fs::create_symlink(out_ / "notes.txt", out_ / "frames.csv.link");
  const std::vector<std::string> before = Files(out_);
  EXPECT_EQ(ErrorOf([&] { PrepareRunFolder(out_, true, "--out"); }),
            out_.string() +
                ": --out: --force removes only what a superz run writes (frames/frame_NNNNN.png, "
                "frames.csv, haptics.csv, summary.json, last_frame.png, preview.gif, "
                "contact_sheet.png, preview.mp4), and the folder also "
                "holds 'frames/other.png', 'frames.csv.link' and 1 more; nothing was removed");
  EXPECT_EQ(Files(out_), before);
}

TEST_F(RunFolderTest, ALinkNamedLikeAnOutputIsNotRemoved) {
  fs::create_directories(out_);
  testing::WriteBytes(dir_ / "precious.csv", "mine");
  fs::create_symlink(dir_ / "precious.csv", out_ / "frames.csv");
  EXPECT_THAT(ErrorOf([&] { PrepareRunFolder(out_, true, "--out"); }),
              HasSubstr("the folder also holds 'frames.csv'; nothing was removed"));
  EXPECT_EQ(testing::ReadFile(dir_ / "precious.csv"), "mine");
}

TEST_F(RunFolderTest, AFileOrAnUnwritablePlaceIsNamedWithTheReason) {
  testing::WriteBytes(dir_ / "file", "x");
  EXPECT_EQ(ErrorOf([&] { PrepareRunFolder(dir_ / "file", false, "--out"); }),
            (dir_ / "file").string() + ": --out: found a file, expected a folder for the run");
  EXPECT_EQ(ErrorOf([&] { PrepareRunFolder(dir_ / "file" / "out", false, "--out"); }),
            (dir_ / "file" / "out").string() +
                ": --out: cannot create the run's folder: Not a directory");
  fs::create_directories(dir_ / "ro");
  const testing::ScratchMount mount(dir_ / "ro", "ro");
  if (!mount.mounted()) GTEST_SKIP() << mount.why_not();
  EXPECT_EQ(ErrorOf([&] { PrepareRunFolder(dir_ / "ro", false, "--out"); }),
            (dir_ / "ro" / "summary.json").string() + ": cannot create a file in the folder '" +
                (dir_ / "ro").string() + "': Read-only file system");
}

}  // namespace
}  // namespace superz
