#pragma once
// The exact merge of one pixel's fragments (DESIGN.md §6) into the pieces of the compositor's
// exact-mode lane layout, for the pixels of the probe's rectangle that have fragments. Where a
// pixel's segments do not overlap, its tidied pieces are its visible segments one for one, with
// their opacities already composed at the looks' transparencies (LaneLists::opacity): the merge
// then walks them front to back as the compositor does, and only the segment that holds a fragment
// needs an exp for each of its parts. A pixel whose segments overlap is left to the caller
// (CompositeExactPixel): its groups would have to be split as a whole.

#include <span>

#include "superz/render/compositor.h"
#include "superz/render/internal/lane_composite.h"
#include "superz/render/internal/lane_lists.h"
#include "superz/render/superz_buffer.h"

namespace superz {

/** Composites pixel (x, y) of `buffer` with `fragments` (front to back) into out (rgb = C +
 * T·background, alpha = 1 − T), stopping after the item that brings T to t_stop or below, and
 * returns true; returns false, writing nothing, when the pixel's segments overlap. `lanes` is the
 * buffer's current exact-mode layout, `looks` Set for it. */
bool MergeLanePixel(const SuperZBuffer& buffer, const LaneLists& lanes, const LaneLooks& looks,
                    int x, int y, std::span<const Fragment> fragments,
                    const Eigen::Vector3f& background, float t_stop, float out[4]);

}  // namespace superz
