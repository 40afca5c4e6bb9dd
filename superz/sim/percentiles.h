#pragma once

#include <vector>

namespace superz {

/** Summary of a series of measurements (frame times, errors). */
struct Percentiles {
  std::size_t count = 0;
  double mean = 0, median = 0, p99 = 0, max = 0;
};

/** Nearest-rank percentiles; an empty series gives zeros. */
Percentiles Summarize(std::vector<double> values);

}  // namespace superz
