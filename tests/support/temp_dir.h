#pragma once
// A fresh folder per test (or per suite) under the system temp dir, removed afterwards; and the
// writers tests use to put files in it.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace superz::testing {

class TempDir {
 public:
  /** superz_[PREFIX_][SUITE_TEST_]RANDOM: the running test's names when there is one (not in
   * SetUpTestSuite). */
  explicit TempDir(const std::string& prefix = "") {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::ostringstream name;  // (a stream: GCC 12 warns falsely on string concatenation here)
    name << "superz_";
    if (!prefix.empty()) name << prefix << "_";
    if (info) name << info->test_suite_name() << "_" << info->name() << "_";
    name << std::random_device{}();
    path_ = std::filesystem::temp_directory_path() / name.str();
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/** One folder for the whole test program, made on first use and removed at exit. */
inline const TempDir& ProgramTempDir() {
  static const TempDir dir("program");
  return dir;
}

/** Writes bytes to path exactly (binary), replacing what was there. */
inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

}  // namespace superz::testing
