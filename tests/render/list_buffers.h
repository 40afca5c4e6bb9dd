#pragma once
// Super-z buffers written by hand from per-pixel segment lists, for the tidy and layout tests.

#include <cstdint>
#include <vector>

#include "render/superz_buffer.h"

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
    for (const ListSegment& s : list) {
      b.z_front.push_back(s.z_front);
      b.z_back.push_back(s.z_back);
      b.tau.push_back(s.tau);
      b.shade_diffuse.push_back(s.diffuse);
      b.shade_specular.push_back(s.specular);
      b.material.push_back(s.material);
      b.count.push_back(1);
    }
    b.offset.push_back(std::uint32_t(b.z_front.size()));
  }
  b.material_rects.assign(materials, PixelRect{0, 0, width, height});
  return b;
}

}  // namespace superz::testing
