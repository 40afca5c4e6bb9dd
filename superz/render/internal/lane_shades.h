#pragma once
// Exact mode's piece colours at the materials' transparencies, from the segments' shade moments
// (shade_moment.h): in a layout with moments, LaneLists::diffuse and specular hold each piece's
// shades per unit opacity at its material's transparency lanes.opacity_t, k(t) = k(1) + Σ w_j(t)·
// (k(t_j) − k(1)), composed from diffuse_1, specular_1 and moment when a layout is made and again
// only for the materials whose transparency changed, like the opacities (lane_opacities.h). At
// t = 1 they are the shades at t = 1 exactly. A piece of a split segment has the whole segment's
// colour at every t, as it has at t = 1.

#include <cstddef>
#include <cstdint>

#include "superz/render/internal/lane_lists.h"

namespace superz {

/** Composes the shades of blocks [b0, b1) of `lanes` at lanes.opacity_t, in the pieces of the
 * materials of `changed` (LaneLists::MaterialBit; ~0: all). Nothing for a layout without moments.
 * Returns how many pieces were composed. */
std::size_t ComposeShades(LaneLists& lanes, std::size_t b0, std::size_t b1,
                          std::uint64_t changed = ~std::uint64_t(0));

}  // namespace superz
