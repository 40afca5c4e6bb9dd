#include "superz/render/internal/lane_shades.h"

#include <vector>

#include "superz/base/check.h"
#include "superz/render/shade_moment.h"

namespace superz {

std::size_t ComposeShades(LaneLists& L, std::size_t b0, std::size_t b1, std::uint64_t changed) {
  if (!L.shade_moments) return 0;
  SUPERZ_CHECK(L.mode == CompositeMode::kExact && b1 + 1 <= L.block_step.size() &&
                   L.diffuse_1.size() == L.value.size() && L.moment.size() == L.value.size() &&
                   L.opacity_t.size() >= std::size_t(L.num_materials),
               "ComposeShades: an exact-mode layout with moments");
  std::vector<MomentWeights>& w = L.moment_weights;  // kept: a re-composite allocates nothing
  w.resize(std::size_t(L.num_materials));
  for (int m = 0; m < L.num_materials; ++m) w[m] = MomentWeightsAt(L.opacity_t[m]);
  std::size_t composed = 0;
  for (std::size_t b = b0; b < b1; ++b) {
    if (!(L.block_materials[b] & changed)) continue;
    const std::size_t i0 = std::size_t(L.block_step[b]) * LaneLists::kLanes,
                      i1 = std::size_t(L.block_step[b + 1]) * LaneLists::kLanes;
    for (std::size_t i = i0; i < i1; ++i) {
      const int m = L.material[i] & LaneLists::kMaterialMask;
      if (!(changed & LaneLists::MaterialBit(m))) continue;
      L.diffuse[i] = float(ShadeAt(L.diffuse_1[i], L.moment[i].diffuse, w[m]));
      L.specular[i] = float(ShadeAt(L.specular_1[i], L.moment[i].specular, w[m]));
      ++composed;
    }
  }
  return composed;
}

}  // namespace superz
