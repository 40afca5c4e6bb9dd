#include "superz/base/progress_line.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/captured_file.h"

namespace superz {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// What a ProgressLine wrote, on a clock the test moves.
class ProgressLineTest : public ::testing::Test {
 protected:
  ProgressOutput Output(bool terminal, int width = 80) {
    ProgressOutput out;
    out.file = out_.file();
    out.terminal = terminal;
    out.width = width;
    return out;
  }
  ProgressLine::Clock Clock() {
    return [this] { return now_; };
  }
  std::string Written() const { return out_.Written(); }

  testing::CapturedFile out_;
  double now_ = 100.0;
};

TEST_F(ProgressLineTest, AQuickTaskPrintsNothing) {
  {
    ProgressLine line("casting", 10, "rows", Output(true), Clock());
    for (int i = 0; i <= 10; ++i) {
      now_ += 0.05;
      line.Update(i);
    }
  }
  EXPECT_EQ(Written(), "");
}

TEST_F(ProgressLineTest, ATerminalLineRedrawsWithBarRateAndEta) {
  ProgressLine line("casting", 100, "rows", Output(true), Clock());
  now_ += 2.0;
  line.Update(25, "bone");
  now_ += 0.01;  // within the redraw interval: not drawn
  line.Update(26);
  now_ += 2.0;
  line.Update(50);
  const std::string mid = Written();
  // 25 rows in 2 s: 12.5 rows/s, 75 left: 6 s.
  EXPECT_THAT(mid, HasSubstr("\r\033[Kcasting    [#####...............]  25%  12.5 rows/s  "
                             "ETA 6.0 s  bone"));
  EXPECT_THAT(mid, HasSubstr("\r\033[Kcasting    [##########..........]  50%  12.5 rows/s  "
                             "ETA 4.0 s"));
  EXPECT_THAT(mid, Not(HasSubstr(" 26%")));
  EXPECT_EQ(mid.find('\n'), std::string::npos);  // one line, redrawn
  now_ += 4.0;
  line.Finish();
  const std::string all = Written();
  EXPECT_THAT(all, HasSubstr("[####################] 100% in 8.0 s, 12.5 rows/s\n"));
  EXPECT_TRUE(line.shown());
}

TEST_F(ProgressLineTest, ATerminalLineNeverWraps) {
  ProgressLine line("a long task name", 10, "things", Output(true, 40), Clock());
  now_ += 5;
  line.Update(1, "a detail that is far too long for a forty-column terminal");
  const std::string text = Written();
  ASSERT_EQ(text.rfind("\r\033[K", 0), 0u);
  EXPECT_EQ(text.size() - 4, 39u);
}

TEST_F(ProgressLineTest, PlainLinesOnePerTenthThenTheTime) {
  ProgressLine line("report", 20, "runs", Output(false), Clock());
  for (int i = 1; i <= 20; ++i) {
    now_ += 0.5;
    line.Update(i, "delta 0.5");
  }
  line.Finish();
  const std::string text = Written();
  // Shown from 1 s on (the second update): 10 %, ..., 90 %, then 100 % with the time.
  EXPECT_THAT(text, HasSubstr("superz: report  10%  2 runs/s  ETA 9.0 s  delta 0.5\n"));
  EXPECT_THAT(text, HasSubstr("superz: report  50%  2 runs/s  ETA 5.0 s  delta 0.5\n"));
  EXPECT_THAT(text, HasSubstr("superz: report 100% in 10 s, 2 runs/s\n"));
  EXPECT_THAT(text, Not(HasSubstr("\r")));
  int lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, 10);  // nine tenths and the end
}

TEST_F(ProgressLineTest, AStoppedTaskSaysSoNotAHundredPercent) {
  ProgressLine line("run", 100, "frames", Output(false), Clock());
  now_ += 2;
  line.Update(42);
  line.Stop("SIGINT");
  line.Finish();  // already ended: nothing more
  const std::string text = Written();
  EXPECT_THAT(text, HasSubstr("superz: run  42% stopped after 2.0 s: SIGINT\n"));
  EXPECT_THAT(text, Not(HasSubstr("100%")));
}

TEST_F(ProgressLineTest, SilenceAndBadCountsAreHarmless) {
  ProgressLine silent("casting", 10, "rows", ProgressOutput{}, Clock());
  now_ += 5;
  silent.Update(5);
  silent.Finish();
  EXPECT_FALSE(silent.shown());
  ProgressLine odd("casting", -3, "rows", Output(false), Clock());
  now_ += 5;
  odd.Update(std::nan(""));
  odd.Update(1e300);
  odd.Finish();
  EXPECT_THAT(Written(), Not(HasSubstr("nan")));
}

TEST(ProgressOutput, TheProcessCanSilenceIt) {
  const ProgressOutput before = SetProgressOutput({});
  EXPECT_EQ(CurrentProgressOutput().file, nullptr);
  SetProgressOutput(before);
  EXPECT_EQ(CurrentProgressOutput().file, before.file);
}

}  // namespace
}  // namespace superz
