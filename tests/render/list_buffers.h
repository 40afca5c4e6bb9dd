#pragma once
// Super-z buffers written by hand from per-pixel segment lists, or random ones, for the tidy and
// layout tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "superz/render/superz_buffer.h"

namespace superz::testing {

struct ListSegment {
  float z_front, z_back, tau, diffuse;
  std::uint16_t material;
  float specular = 0;
};

/** A width × height buffer (revision 0) from row-major pixel lists, each sorted by z_front; every
 * material's rectangle is the whole image. */
inline SuperZBuffer BufferOfLists(int width, int height,
                                  const std::vector<std::vector<ListSegment>>& lists,
                                  int materials) {
  SuperZBuffer b;
  b.width = width;
  b.height = height;
  b.offset = {0};
  for (const std::vector<ListSegment>& list : lists) {
    for (const ListSegment& s : list)
      b.AppendSegment({s.z_front, s.z_back, s.tau, s.diffuse, s.specular, s.material, 1});
    b.offset.push_back(std::uint32_t(b.num_segments()));
  }
  b.material_rects.assign(materials, PixelRect{0, 0, width, height});
  return b;
}

enum class Overlap { kSome, kNone };

// Random lists, with opaque segments and point samples among them; overlapping (so exact mode
// has groups of coincident pieces) or one after the other (so it has none).
inline std::vector<std::vector<ListSegment>> RandomLists(int width, int height, int materials,
                                                         unsigned seed,
                                                         Overlap overlap = Overlap::kSome) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> z(0.0f, 20.0f), len(0.0f, 6.0f), tau(0.0f, 3.0f),
      shade(0.0f, 1.0f);
  std::vector<std::vector<ListSegment>> lists(std::size_t(width) * height);
  for (std::vector<ListSegment>& list : lists) {
    const int n = int(rng() % 9);
    float end = 0;
    for (int i = 0; i < n; ++i) {
      const float f = overlap == Overlap::kSome ? z(rng) : end + 0.5f + 0.1f * z(rng);
      const float length = i == 2 ? 0.0f : len(rng);
      const float t = i == 4 ? std::numeric_limits<float>::infinity() : tau(rng);
      const float a = std::isinf(t) ? 1.0f : float(-std::expm1(-double(t)));
      const float diffuse = a * shade(rng), specular = a * 0.2f * shade(rng);
      list.push_back({f, f + length, t, diffuse, std::uint16_t(rng() % materials), specular});
      end = f + length;
    }
    std::sort(list.begin(), list.end(),
              [](const ListSegment& a, const ListSegment& b) { return a.z_front < b.z_front; });
  }
  return lists;
}

}  // namespace superz::testing
