#include "superz/render/overlap_view.h"

#include <algorithm>
#include <limits>
#include <string>

#include "superz/base/check.h"

namespace superz {

Eigen::Vector3f OverlapColour(int overlaps, const Eigen::Vector3f& material_colour) {
  static const Eigen::Vector3f kCodes[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                            {1, 1, 0}, {0, 1, 1}, {1, 0, 1}};
  if (overlaps <= 0) return material_colour;
  if (overlaps <= 6) return kCodes[overlaps - 1];
  return {1, 1, 1};
}

Image OverlapView(const SuperZBuffer& buffer, std::span<const MaterialLook> looks) {
  ValidateLooks(looks);
  if (looks.size() < buffer.material_rects.size())
    throw InputError("overlap view: got " + std::to_string(looks.size()) + " looks for " +
                     std::to_string(buffer.material_rects.size()) + " materials");
  const std::size_t pixels = buffer.num_pixels();
  std::vector<int> count(pixels, 0);
  std::vector<float> front(pixels, 0.0f);
  std::vector<int> first_material(pixels, 0);
  float z_min = std::numeric_limits<float>::infinity(), z_max = -z_min;
  for (std::size_t p = 0; p < pixels; ++p) {
    for (std::uint32_t i = buffer.offset[p]; i < buffer.offset[p + 1]; ++i) {
      const std::uint16_t m = buffer.material[i];
      if (!(looks[m].transparency > 0)) continue;
      if (count[p]++ == 0) {
        front[p] = buffer.z_front[i];
        first_material[p] = m;
      }
    }
    if (count[p] > 0) {
      z_min = std::min(z_min, front[p]);
      z_max = std::max(z_max, front[p]);
    }
  }
  Image im(buffer.width, buffer.height);
  const float range = z_max > z_min ? z_max - z_min : 1.0f;
  for (std::size_t p = 0; p < pixels; ++p) {
    if (count[p] == 0) continue;
    const float shade = 1.0f - 0.75f * (front[p] - z_min) / range;
    const Eigen::Vector3f c = OverlapColour(count[p] - 1, looks[first_material[p]].color) * shade;
    float* out = &im.rgba[p * 4];
    out[0] = c.x();
    out[1] = c.y();
    out[2] = c.z();
    out[3] = 1.0f;
  }
  return im;
}

}  // namespace superz
