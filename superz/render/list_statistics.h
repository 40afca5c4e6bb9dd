#pragma once

#include <cstddef>

#include "superz/render/superz_buffer.h"

namespace superz {

/** Size of a super-z buffer's lists (DESIGN.md §10). */
struct ListStatistics {
  std::size_t pixels = 0;
  std::size_t covered_pixels = 0;  // pixels with at least one segment
  std::size_t segments = 0;
  double mean_segments = 0;      // per covered pixel
  std::size_t max_segments = 0;  // in any pixel
  std::size_t bytes = 0;
  double bytes_per_pixel = 0;  // over all pixels
};

ListStatistics MeasureLists(const SuperZBuffer& buffer);

}  // namespace superz
