#pragma once
// This machine's sequential read bandwidth, measured in the benchmark's own run: what the
// re-composite and the cast are compared with, so that their distance to the limit is visible.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <numeric>
#include <thread>
#include <vector>

namespace superz {

/** Sequential read bandwidth with `threads` threads, bytes/s: best of 5 passes over 256 MiB (one
 * pass over 32 MiB when `smoke`). */
inline double ReadBandwidth(int threads, bool smoke) {
  using Clock = std::chrono::steady_clock;
  const std::size_t n = (smoke ? 8u : 64u) << 20;  // floats
  std::vector<float> data(n, 1.0f);
  double best = 0;
  std::vector<float> sums(threads);
  for (int pass = 0; pass < (smoke ? 1 : 5); ++pass) {
    const auto t0 = Clock::now();
    auto part = [&](int t) {
      float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      const std::size_t lo = n / threads * t / 8 * 8, hi = n / threads * (t + 1) / 8 * 8;
      for (std::size_t i = lo; i < hi; i += 8)
        for (int k = 0; k < 8; ++k) acc[k] += data[i + k];
      sums[t] = std::accumulate(acc, acc + 8, 0.0f);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(part, t);
    part(0);
    for (auto& t : pool) t.join();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    benchmark::DoNotOptimize(sums.data());
    best = std::max(best, double(n * sizeof(float)) / s);
  }
  return best;
}

}  // namespace superz
