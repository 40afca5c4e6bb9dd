#include "superz/render/internal/worker_pool.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <thread>

namespace superz {
namespace {

TEST(WorkerPool, EveryIndexRunsOnceARound) {
  WorkerPool pool(3);
  ASSERT_EQ(pool.size(), 3);
  const std::thread::id caller = std::this_thread::get_id();
  for (int round = 0; round < 2000; ++round) {
    const int n = 1 + round % 3;
    std::array<std::atomic<int>, 3> runs{};
    bool first_on_caller = false;
    pool.Run(n, [&](int i) {
      if (i == 0) first_on_caller = std::this_thread::get_id() == caller;
      runs[i].fetch_add(1);
    });
    ASSERT_TRUE(first_on_caller) << "round " << round;
    for (int i = 0; i < 3; ++i) ASSERT_EQ(runs[i].load(), i < n ? 1 : 0) << "round " << round;
  }
}

// Rounds longer than the caller spins for: it sleeps, and the last worker wakes it, never before
// every job has returned.
TEST(WorkerPool, CallerSleepsThroughLongRounds) {
  WorkerPool pool(3);
  for (int round = 0; round < 200; ++round) {
    std::array<std::atomic<bool>, 3> done{};
    pool.Run(3, [&](int i) {
      if (i > 0) std::this_thread::sleep_for(std::chrono::microseconds((round * 37 * i) % 300));
      done[i] = true;
    });
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(done[i].load()) << "round " << round << " job " << i;
  }
}

// Rounds back to back, the caller's share now longer than its spin and now shorter than the
// others': Run returns only after every job of its round, never on a wake-up left from the last.
TEST(WorkerPool, RunReturnsOnlyAfterEveryJobOfItsRound) {
  WorkerPool pool(3);
  for (int round = 0; round < 400; ++round) {
    std::atomic<int> finished{0};
    const bool slow_caller = round % 2 == 0;
    pool.Run(3, [&](int i) {
      const bool slow = (i == 0) == slow_caller;
      if (slow) std::this_thread::sleep_for(std::chrono::microseconds(150 + 10 * i));
      finished.fetch_add(1);
    });
    ASSERT_EQ(finished.load(), 3) << "round " << round;
  }
}

TEST(WorkerPool, CountIsClampedToThePool) {
  WorkerPool pool(2);
  std::atomic<int> calls{0};
  pool.Run(9, [&](int) { calls.fetch_add(1); });
  EXPECT_EQ(calls.load(), 2);
  pool.Run(0, [&](int) { calls.fetch_add(1); });
  EXPECT_EQ(calls.load(), 3);
  WorkerPool alone(0);
  EXPECT_EQ(alone.size(), 1);
}

TEST(WorkerPool, ConcurrentRunsTakeTurns) {
  WorkerPool pool(2);
  std::atomic<int> inside{0}, most{0}, total{0};
  auto caller = [&] {
    for (int round = 0; round < 500; ++round) {
      pool.Run(2, [&](int) {
        const int now = inside.fetch_add(1) + 1;
        for (int m = most.load(); now > m && !most.compare_exchange_weak(m, now);) {
        }
        total.fetch_add(1);
        inside.fetch_sub(1);
      });
    }
  };
  std::thread other(caller);
  caller();
  other.join();
  EXPECT_EQ(total.load(), 2 * 2 * 500);
  EXPECT_LE(most.load(), 2);  // never two rounds' jobs at once
}

}  // namespace
}  // namespace superz
