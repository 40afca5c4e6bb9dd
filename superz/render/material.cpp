#include "superz/render/material.h"

#include <algorithm>

namespace superz {

float TransferFunction::Opacity(float intensity) const {
  if (points.empty()) return 0.0f;
  if (intensity <= points.front().first) return points.front().second;
  if (intensity >= points.back().first) return points.back().second;
  const auto hi = std::upper_bound(points.begin(), points.end(), intensity,
                                   [](float v, const auto& p) { return v < p.first; });
  const auto lo = hi - 1;
  const float span = hi->first - lo->first;
  const float f = span > 0.0f ? (intensity - lo->first) / span : 1.0f;
  return lo->second + f * (hi->second - lo->second);
}

}  // namespace superz
