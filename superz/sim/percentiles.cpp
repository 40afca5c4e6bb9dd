#include "superz/sim/percentiles.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace superz {

Percentiles Summarize(std::vector<double> values) {
  Percentiles p;
  p.count = values.size();
  if (values.empty()) return p;
  std::sort(values.begin(), values.end());
  auto rank = [&](double q) {
    const std::size_t i = std::size_t(std::ceil(q * double(values.size())));
    return values[std::clamp<std::size_t>(i, 1, values.size()) - 1];
  };
  p.mean = std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
  p.median = rank(0.5);
  p.p99 = rank(0.99);
  p.max = values.back();
  return p;
}

}  // namespace superz
