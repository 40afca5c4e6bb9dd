#pragma once
// Splits image rows over threads (the builder and the reference renderer use both cores).

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace superz {

/** Runs fn(y) for every y in [y0, y1) on `threads` threads (the caller is one of them), rows
 * handed out one at a time. `progress(done, total)` (may be empty) runs on the calling thread:
 * with 0 first, then as rows complete, with total last. An exception from fn (or progress) on
 * any thread stops the handing out of rows and is rethrown here once every thread has stopped
 * (the first one recorded; the others are dropped), instead of ending the process; progress
 * hears of it first as done = −1 (what it throws then is dropped). */
inline void ParallelRows(int y0, int y1, int threads, const std::function<void(int)>& fn,
                         const std::function<void(int, int)>& progress = {}) {
  const int rows = y1 - y0;
  if (rows <= 0) return;
  std::atomic<int> next{y0}, done{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  if (progress) progress(0, rows);  // the start, so that a progress line times the whole
  auto work = [&](bool report) {
    try {
      for (int y; (y = next.fetch_add(1)) < y1;) {
        fn(y);
        const int d = done.fetch_add(1) + 1;
        if (report && progress) progress(d, rows);
      }
    } catch (...) {
      next.store(y1);  // no more rows for anyone
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  const int extra = std::max(0, std::min(threads, rows) - 1);
  std::vector<std::thread> pool;
  pool.reserve(extra);
  for (int i = 0; i < extra; ++i) {
    try {
      pool.emplace_back(work, false);
    } catch (...) {  // no thread to be had (system_error, bad_alloc): fewer of them do the rows
      break;
    }
  }
  work(true);
  for (auto& t : pool) t.join();
  if (failure) {
    if (progress) {
      try {
        progress(-1, rows);
      } catch (...) {  // the row's exception is the one to report
      }
    }
    std::rethrow_exception(failure);
  }
  if (progress) progress(rows, rows);
}

/** threads > 0 as given, else the hardware's count (at least 1). */
inline int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace superz
