#pragma once
// The compositing kernels over LaneLists: eight pixels at once, one a lane, front to back in
// transmittance form (C ← C + T·c, T ← T·(1 − a)), each lane stopping where its own T falls to
// t_stop. The per-material looks are lookup tables of eight entries held in vectors, so a step
// looks its materials up with a permute instead of a gather. On x86-64 an x86-64-v3 clone (AVX2
// and FMA) is picked at load time; it fuses multiply-adds, so its pixels may differ from the
// default clone's in the last bits (within the tests' tolerances of the reference).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "superz/render/image.h"
#include "superz/render/internal/lane_lists.h"
#include "superz/render/pixel_rect.h"
#include "superz/render/render_settings.h"

namespace superz {

struct MaterialLook;

/** The looks as lookup tables: material m is lane m % 8 of table m / 8. In paper mode the colours
 * are multiplied by the transparency (c → t·c, Eq. 11). */
struct LaneLooks {
  CompositeMode mode = CompositeMode::kExact;
  int tables = 0;
  // Each 8·tables floats; plain floats (vector loads from them need no alignment).
  std::vector<float> t;                                // transparency (paper mode)
  std::vector<float> red, green, blue;                 // colour (paper: times t)
  std::vector<float> spec_red, spec_green, spec_blue;  // specular colour (paper: times t)

  /** Fills the tables for `num_materials` materials (looks beyond it are ignored); grows only. */
  void Set(std::span<const MaterialLook> looks, CompositeMode mode, int num_materials);
};

/** Composites the pixels of `rect` (within the lanes' image) into `image` (lanes-sized): rgb = C +
 * T·background, alpha = 1 − T. A lane stops after the item that brings T to t_stop or below.
 * `looks` must have been Set for lanes.mode and lanes.num_materials. Exact mode takes the pieces'
 * opacities as composed at lanes.opacity_t (SetTransparencies makes them the looks'), and only the
 * colours from `looks`. Returns the pixels of `rect` that reached a group of two or more pieces
 * (exact mode). */
std::size_t CompositeLanes(const LaneLists& lanes, const LaneLooks& looks, PixelRect rect,
                           const Eigen::Vector3f& background, float t_stop, Image& image);

}  // namespace superz
