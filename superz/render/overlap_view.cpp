#include "superz/render/overlap_view.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <string>

#include "superz/base/check.h"
#include "superz/render/srgb.h"

namespace superz {

Eigen::Vector3f OverlapColour(int overlaps, const Eigen::Vector3f& material_colour,
                              int max_overlaps) {
  static const Eigen::Vector3f kCodes[kOverlapCodes] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                                        {1, 1, 0}, {0, 1, 1}, {1, 0, 1}};
  // magma at 0.5, 0.75 and 1 (sRGB-encoded): below 0.5 it is dark, and purple that the depth
  // shading would make indistinguishable from a shaded magenta.
  static const Eigen::Vector3f kRamp[] = {
      {0.72f, 0.21f, 0.47f}, {0.99f, 0.54f, 0.38f}, {0.99f, 0.99f, 0.75f}};
  constexpr int kSteps = int(std::size(kRamp)) - 1;
  if (overlaps <= 0) return material_colour;
  if (overlaps <= kOverlapCodes) return kCodes[overlaps - 1];
  const int first = kOverlapCodes + 1;
  const float s = max_overlaps > first ? float(std::min(overlaps, max_overlaps) - first) /
                                             float(max_overlaps - first)
                                       : 0.0f;
  const int i = std::min(int(s * kSteps), kSteps - 1);
  const Eigen::Vector3f srgb = kRamp[i] + (kRamp[i + 1] - kRamp[i]) * (s * kSteps - float(i));
  return {float(SrgbToLinear(srgb.x())), float(SrgbToLinear(srgb.y())),
          float(SrgbToLinear(srgb.z()))};
}

OverlapImage OverlapView(const SuperZBuffer& buffer, std::span<const MaterialLook> looks) {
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
  OverlapImage view{Image(buffer.width, buffer.height), 0};
  for (int c : count) view.max_overlaps = std::max(view.max_overlaps, c - 1);
  const float range = z_max > z_min ? z_max - z_min : 1.0f;
  for (std::size_t p = 0; p < pixels; ++p) {
    if (count[p] == 0) continue;
    const float shade = 1.0f - 0.75f * (front[p] - z_min) / range;
    const Eigen::Vector3f c =
        OverlapColour(count[p] - 1, looks[first_material[p]].color, view.max_overlaps) * shade;
    float* out = &view.image.rgba[p * 4];
    out[0] = c.x();
    out[1] = c.y();
    out[2] = c.z();
    out[3] = 1.0f;
  }
  return view;
}

}  // namespace superz
