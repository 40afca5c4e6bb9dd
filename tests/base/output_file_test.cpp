#include "superz/base/output_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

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

std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(folder))
    names.push_back(e.path().filename().string());
  return names;
}

// Bytes that differ from position to position, so a lost or repeated block shows.
std::string Pattern(std::size_t n) {
  std::string s(n, '\0');
  for (std::size_t i = 0; i < n; ++i) s[i] = char('a' + (i * 7 + i / 251) % 26);
  return s;
}

// What an InputError thrown by `write` says; "" when nothing was thrown.
template <typename F>
std::string ErrorOf(F&& write) {
  try {
    write();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class OutputFileTest : public ::testing::Test {
 protected:
  ~OutputFileTest() override { SetOutputFaultForTesting(std::nullopt); }
  testing::TempDir dir_{"output_file"};
};

TEST_F(OutputFileTest, WritesEveryByteUnderTheFinalNameAndLeavesNoTemporary) {
  const std::string bytes = Pattern(300000);  // several 64 KiB buffers, and pieces between
  OutputFile file(dir_ / "a.bin");
  for (std::size_t i = 0; i < bytes.size(); i += 7001) file.Write(bytes.substr(i, 7001));
  EXPECT_FALSE(fs::exists(dir_ / "a.bin"));  // nothing under the final name before Commit
  file.Commit();
  EXPECT_EQ(testing::ReadFile(dir_ / "a.bin"), bytes);
  EXPECT_EQ(Entries(dir_.path()), std::vector<std::string>{"a.bin"});
}

TEST_F(OutputFileTest, TheOldFileStaysWholeUntilTheNewOneIsComplete) {
  WriteFileAtomically(dir_ / "a.txt", "old");
  {
    OutputFile file(dir_ / "a.txt");
    file.Write("new and longer");
    file.Flush();
    EXPECT_EQ(testing::ReadFile(dir_ / "a.txt"), "old");
  }  // dropped without Commit, as an exception on the way would
  EXPECT_EQ(testing::ReadFile(dir_ / "a.txt"), "old");
  EXPECT_EQ(Entries(dir_.path()), std::vector<std::string>{"a.txt"});
  WriteFileAtomically(dir_ / "a.txt", "new");
  EXPECT_EQ(testing::ReadFile(dir_ / "a.txt"), "new");
}

TEST_F(OutputFileTest, DiskFullAtByteNRemovesTheTemporaryAndSaysWhy) {
  SetOutputFaultForTesting(OutputFault{.file_name = "big.bin", .at_byte = 100000});
  WriteFileAtomically(dir_ / "big.bin", "an older complete file");
  const std::string error = ErrorOf([&] {
    OutputFile file(dir_ / "big.bin");
    file.Write(Pattern(250000));
    file.Commit();
  });
  EXPECT_THAT(error, HasSubstr((dir_ / "big.bin").string() +
                               ": writing failed after 100000 bytes: No space left on device"));
  EXPECT_EQ(testing::ReadFile(dir_ / "big.bin"), "an older complete file");
  EXPECT_EQ(Entries(dir_.path()), std::vector<std::string>{"big.bin"});
  // Other names are not struck.
  WriteFileAtomically(dir_ / "small.txt", Pattern(200000));
  EXPECT_EQ(fs::file_size(dir_ / "small.txt"), 200000u);
}

TEST_F(OutputFileTest, AFaultInTheLastBufferIsFoundAtCommit) {
  // A small file stays in the buffer until Commit: the failure must come from there, not pass.
  SetOutputFaultForTesting(OutputFault{.at_byte = 10});
  OutputFile file(dir_ / "s.json");
  file.Write("{\"complete\": true}\n");
  EXPECT_THAT(ErrorOf([&] { file.Commit(); }),
              HasSubstr("s.json: writing failed after 10 bytes: No space left on device"));
  EXPECT_TRUE(Entries(dir_.path()).empty());
}

TEST_F(OutputFileTest, FsyncAndRenameFailuresLeaveNoFile) {
  for (const auto& [step, expected] : std::vector<std::pair<OutputFault::Step, std::string>>{
           {OutputFault::Step::kSync, "c.csv: fsync failed: Input/output error"},
           {OutputFault::Step::kRename, "onto it: Input/output error"}}) {
    SetOutputFaultForTesting(OutputFault{.step = step, .error = EIO});
    EXPECT_THAT(ErrorOf([&] { WriteFileAtomically(dir_ / "c.csv", "t,x\n0,1\n"); }),
                HasSubstr(expected));
    EXPECT_TRUE(Entries(dir_.path()).empty()) << expected;
  }
}

TEST_F(OutputFileTest, AMissingFolderIsNamedWithTheReason) {
  const fs::path file = dir_ / "missing" / "a.png";
  EXPECT_EQ(ErrorOf([&] { WriteFileAtomically(file, "x"); }),
            file.string() + ": cannot create a file in the folder '" + (dir_ / "missing").string() +
                "': No such file or directory");
}

TEST_F(OutputFileTest, AReadOnlyFolderIsNamedWithTheReason) {
  // Root writes through mode bits, so as root the read-only folder is a read-only mount.
  const fs::path folder = dir_ / "ro";
  fs::create_directory(folder);
  std::optional<testing::ScratchMount> mount;
  std::string reason = "Permission denied";
  if (::geteuid() == 0) {
    mount.emplace(folder, "ro");
    if (!mount->mounted())
      GTEST_SKIP() << "as root, a read-only folder needs a mount: " << mount->why_not();
    reason = "Read-only file system";
  } else {
    fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
  }
  EXPECT_EQ(ErrorOf([&] { WriteFileAtomically(folder / "a.csv", "x"); }),
            (folder / "a.csv").string() + ": cannot create a file in the folder '" +
                folder.string() + "': " + reason);
  if (!mount) fs::permissions(folder, fs::perms::owner_all);  // so that the TempDir goes
}

TEST_F(OutputFileTest, ADeviceOrFolderIsNeverReplaced) {
  EXPECT_EQ(ErrorOf([&] { WriteFileAtomically("/dev/full", "x"); }),
            "/dev/full: found a device, FIFO or socket, expected a regular file or a new name to "
            "write");
  EXPECT_EQ(
      ErrorOf([&] { WriteFileAtomically(dir_.path(), "x"); }),
      dir_.path().string() + ": found a folder, expected a regular file or a new name to write");
  struct stat st;
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST_F(OutputFileTest, ASymbolicLinkIsWrittenWhereItPoints) {
  fs::create_directory(dir_ / "data");
  fs::create_symlink("data/target.txt", dir_ / "link.txt");
  WriteFileAtomically(dir_ / "link.txt", "through the link");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.txt"));
  EXPECT_EQ(testing::ReadFile(dir_ / "data" / "target.txt"), "through the link");
  EXPECT_EQ(Entries(dir_ / "data"), std::vector<std::string>{"target.txt"});
}

TEST_F(OutputFileTest, ARealFullDiskLeavesNoFile) {
  // A 64 KiB tmpfs where this process may mount one; the seam tests above cover the rest.
  const fs::path folder = dir_ / "small";
  fs::create_directory(folder);
  const testing::ScratchMount mount(folder, "size=64k");
  if (!mount.mounted()) GTEST_SKIP() << mount.why_not();
  const std::string error =
      ErrorOf([&] { WriteFileAtomically(folder / "f.png", Pattern(1 << 20)); });
  EXPECT_THAT(error, HasSubstr((folder / "f.png").string() + ": writing failed after "));
  EXPECT_THAT(error, HasSubstr("No space left on device"));
  EXPECT_TRUE(Entries(folder).empty());
  WriteFileAtomically(folder / "fits.txt", "the space came back");  // the temporary's space too
  EXPECT_EQ(testing::ReadFile(folder / "fits.txt"), "the space came back");
}

TEST_F(OutputFileTest, MovedFileCommitsOnce) {
  OutputFile a(dir_ / "m.txt");
  a.Write("moved");
  OutputFile b = std::move(a);
  EXPECT_FALSE(a.is_open());
  b.Commit();
  EXPECT_EQ(testing::ReadFile(dir_ / "m.txt"), "moved");
  EXPECT_EQ(Entries(dir_.path()), std::vector<std::string>{"m.txt"});
}

}  // namespace
}  // namespace superz
