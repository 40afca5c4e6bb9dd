#include "superz/render/internal/parallel_rows.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace superz {
namespace {

TEST(ParallelRows, RunsEveryRowOnceAndReportsProgressInOrder) {
  for (const int threads : {1, 2, 5}) {
    std::vector<std::atomic<int>> runs(300);
    std::vector<int> reported;
    ParallelRows(
        100, 400, threads, [&](int y) { ++runs[std::size_t(y - 100)]; },
        [&](int done, int total) {
          EXPECT_EQ(total, 300);
          reported.push_back(done);
        });
    for (std::size_t i = 0; i < runs.size(); ++i)
      ASSERT_EQ(runs[i].load(), 1) << "row " << 100 + i << " on " << threads << " threads";
    ASSERT_GE(reported.size(), 2u);
    EXPECT_EQ(reported.front(), 0);
    EXPECT_EQ(reported.back(), 300);
    for (std::size_t i = 1; i < reported.size(); ++i) EXPECT_LE(reported[i - 1], reported[i]);
  }
}

// A worker's exception used to end the process (std::terminate from a thread); it must reach the
// caller, and stop the rows not yet handed out.
TEST(ParallelRows, AWorkersExceptionReachesTheCallerAndStopsTheRows) {
  for (const int threads : {1, 2, 4}) {
    std::atomic<int> ran{0};
    const int rows = 1000;
    try {
      ParallelRows(0, rows, threads, [&](int y) {
        ++ran;
        if (y == 7) throw std::runtime_error("row 7 failed");
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      });
      FAIL() << "no exception on " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "row 7 failed");
    }
    // Each thread finishes at most the row it holds, so only a stall of tens of milliseconds on a
    // busy machine would let half of them run; without the stop all of them do.
    EXPECT_LT(ran.load(), rows / 2) << threads << " threads";
  }
}

TEST(ParallelRows, AFailureIsReportedToProgressBeforeTheThrow) {
  // done = −1 last, never the total; an exception from progress then is dropped for the row's.
  for (const int threads : {1, 2}) {
    std::vector<int> reported;
    EXPECT_THROW(ParallelRows(
                     0, 50, threads,
                     [&](int y) {
                       if (y == 20) throw std::runtime_error("row 20 failed");
                     },
                     [&](int done, int) {
                       reported.push_back(done);
                       if (done < 0) throw std::logic_error("progress failed too");
                     }),
                 std::runtime_error);
    ASSERT_GE(reported.size(), 2u);
    EXPECT_EQ(reported.front(), 0);
    EXPECT_EQ(reported.back(), -1) << threads << " threads";
    for (int d : reported) EXPECT_LT(d, 50);
  }
}

TEST(ParallelRows, EmptyRangeRunsNothing) {
  bool called = false;
  ParallelRows(
      5, 5, 2, [&](int) { called = true; }, [&](int, int) { called = true; });
  EXPECT_FALSE(called);
}

}  // namespace
}  // namespace superz
