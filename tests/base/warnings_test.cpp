#include "superz/base/warnings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace superz {
namespace {

using ::testing::ElementsAre;
using ::testing::Pair;

class Warnings : public ::testing::Test {
 protected:
  Warnings() { ResetWarnings(); }
  ~Warnings() override { ResetWarnings(); }

  std::vector<std::pair<std::string, std::string>> delivered_;
  ScopedWarningSink sink_{[this](std::string_view key, std::string_view message) {
    delivered_.emplace_back(std::string(key), std::string(message));
  }};
};

TEST_F(Warnings, DeliversTheFirstReportOfAKeyAndCountsTheRest) {
  EXPECT_TRUE(Warn("a", "first a"));
  EXPECT_FALSE(Warn("a", "second a"));
  EXPECT_TRUE(Warn("b", "first b"));
  EXPECT_FALSE(Warn("a", "third a"));
  EXPECT_THAT(delivered_, ElementsAre(Pair("a", "first a"), Pair("b", "first b")));
  EXPECT_EQ(WarningCountOf("a"), 3);
  EXPECT_EQ(WarningCountOf("b"), 1);
  EXPECT_EQ(WarningCountOf("c"), 0);
}

TEST_F(Warnings, CountsInOrderOfFirstReport) {
  Warn("z", "zed");
  Warn("a", "ay");
  Warn("z", "zed again");
  const std::vector<WarningCount> counts = WarningCounts();
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_EQ(counts[0].key, "z");
  EXPECT_EQ(counts[0].first_message, "zed");
  EXPECT_EQ(counts[0].count, 2);
  EXPECT_EQ(counts[1].key, "a");
  EXPECT_EQ(counts[1].count, 1);
}

TEST_F(Warnings, ResetForgetsKeysSoTheyAreDeliveredAgain) {
  Warn("a", "one");
  ResetWarnings();
  EXPECT_EQ(WarningCountOf("a"), 0);
  EXPECT_TRUE(Warn("a", "two"));
  EXPECT_THAT(delivered_, ElementsAre(Pair("a", "one"), Pair("a", "two")));
}

TEST_F(Warnings, DefaultSinkWritesToStderr) {
  {
    ScopedWarningSink restore_default{nullptr};
    ::testing::internal::CaptureStderr();
    Warn("geometry.x", "the axes are ignored");
    Warn("geometry.x", "the axes are ignored");
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "superz: warning: the axes are ignored\n");
  }
  EXPECT_TRUE(delivered_.empty());
  Warn("after", "back to the test's sink");
  EXPECT_EQ(delivered_.size(), 1u);
}

TEST_F(Warnings, SinkMayReportItself) {
  ScopedWarningSink reentrant{[](std::string_view key, std::string_view) {
    if (key == "outer") Warn("inner", "from the sink");
  }};
  EXPECT_TRUE(Warn("outer", "x"));
  EXPECT_EQ(WarningCountOf("inner"), 1);
}

TEST_F(Warnings, CountsEveryReportFromManyThreadsAndDeliversEachKeyOnce) {
  constexpr int kThreads = 8;
  constexpr int kReports = 10000;
  std::atomic<int> deliveries{0};  // the sink may run on several threads at once
  ScopedWarningSink counting{[&](std::string_view, std::string_view) { ++deliveries; }};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([t] {
      const std::string own = "own." + std::to_string(t);
      for (int i = 0; i < kReports; ++i) {
        Warn("shared", "from a thread");
        Warn(own, "from one thread");
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(WarningCountOf("shared"), long(kThreads) * kReports);
  for (int t = 0; t < kThreads; ++t)
    EXPECT_EQ(WarningCountOf("own." + std::to_string(t)), kReports);
  EXPECT_EQ(deliveries.load(), kThreads + 1);  // the sink runs once per key
}

}  // namespace
}  // namespace superz
