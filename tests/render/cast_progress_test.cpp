#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "superz/render/superz_builder.h"
#include "tests/support/captured_file.h"

namespace superz {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// CastProgress's lines, written as plain lines to a file on a clock the test moves.
class CastProgressTest : public ::testing::Test {
 protected:
  std::function<void(int, int)> Progress() {
    return CastProgress("casting", {.file = out_.file(), .terminal = false},
                        [this] { return now_; });
  }
  std::string Written() const { return out_.Written(); }

  testing::CapturedFile out_;
  double now_ = 100.0;
};

TEST_F(CastProgressTest, AFinishedBuildSaysItsTime) {
  auto progress = Progress();
  progress(0, 10);
  now_ += 2;
  progress(5, 10);
  progress(10, 10);
  progress = {};
  const std::string text = Written();
  EXPECT_THAT(text, HasSubstr("casting 100% in 2.0 s"));
  EXPECT_THAT(text, Not(HasSubstr("stopped")));
}

TEST_F(CastProgressTest, AFailedBuildSaysItStoppedNotAHundredPercent) {
  // A failure the callback never heard of (ParallelRows reports it as −1; a caller that throws
  // between builds does not): the callback goes with the builder while the line is still open.
  auto progress = Progress();
  progress(0, 10);
  now_ += 2;
  progress(4, 10);
  progress = {};
  const std::string text = Written();
  EXPECT_THAT(text, HasSubstr("casting  40% stopped after 2.0 s: the build failed"));
  EXPECT_THAT(text, Not(HasSubstr("100%")));
}

TEST_F(CastProgressTest, AReportedFailureStopsTheLineAtOnce) {
  auto progress = Progress();
  progress(0, 10);
  now_ += 2;
  progress(6, 10);
  progress(-1, 10);  // ParallelRows, as a row throws
  now_ += 30;        // the callback lives on (a benchmark's, kept for the next build)
  progress = {};
  const std::string text = Written();
  EXPECT_THAT(text, HasSubstr("casting  60% stopped after 2.0 s: the build failed"));
  EXPECT_THAT(text, Not(HasSubstr("100%")));
}

TEST_F(CastProgressTest, ABuildAfterAFailedOneStopsItsLine) {
  auto progress = Progress();
  progress(0, 10);
  now_ += 2;
  progress(3, 10);
  progress(0, 10);  // the next build starts: the first failed at 3 rows
  now_ += 3;
  progress(5, 10);
  progress(10, 10);
  const std::string text = Written();
  EXPECT_THAT(text, HasSubstr("casting  30% stopped after 2.0 s: the build failed"));
  EXPECT_THAT(text, HasSubstr("casting 100% in 3.0 s"));
}

}  // namespace
}  // namespace superz
