#include "superz/render/list_statistics.h"

#include <algorithm>

namespace superz {

ListStatistics MeasureLists(const SuperZBuffer& buffer) {
  ListStatistics s;
  s.pixels = buffer.num_pixels();
  s.segments = buffer.num_segments();
  for (std::size_t p = 0; p < s.pixels; ++p) {
    const std::size_t n = buffer.offset[p + 1] - buffer.offset[p];
    s.covered_pixels += n > 0;
    s.max_segments = std::max(s.max_segments, n);
  }
  s.mean_segments = s.covered_pixels ? double(s.segments) / double(s.covered_pixels) : 0.0;
  s.bytes = buffer.bytes();
  s.bytes_per_pixel = s.pixels ? double(s.bytes) / double(s.pixels) : 0.0;
  return s;
}

}  // namespace superz
