#pragma once
// Merges rasterized geometry with the super-z lists (DESIGN.md §6), inside a rectangle:
//  - kExact: each fragment is a point sample at its depth in the pixel's sorted list; a volume
//    segment that contains it is split there (the §5 rule, CompositeExactPixel of the compositor).
//  - kPaper: the depth-plane algorithm of the paper's Fig. 24. Planes are the minimum and maximum
//    start depth of every k-th segment over the whole image (plus 0 and +inf); in each slab
//    [z_p, z_p+1) a pixel composites its fragments in front of the depth hull (the slab's first
//    segment start), then the slab's segments whole, then the slab's fragments behind the hull.
//    Segments act as surfaces at their z_front: a fragment inside a segment lands behind it.
//    The planes come from the whole buffer, so a rectangle merges exactly as the full image does.
//    (The paper clips the geometry per slab and sends it again; here the peeled fragments are
//    binned into the slabs, which gives the same pixels.)
// Segment transparency follows settings.mode as the compositor applies it (kPaper: a → t·a,
// c → t·c; kExact: τ → t·τ). Output pixels: rgb = C + (1 − A)·background, alpha = A.
// In kExact merge and mode (the per-frame case) the rectangle is composited by a Compositor first,
// which leaves the pixels without fragments as they should be; only the pixels with fragments are
// merged again, in float on its lane layout where their segments do not overlap
// (internal/lane_merge.h), else in double by CompositeExactPixel.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "superz/render/compositor.h"
#include "superz/render/image.h"
#include "superz/render/pixel_rect.h"
#include "superz/render/rasterizer.h"
#include "superz/render/render_settings.h"
#include "superz/render/shade_moment.h"
#include "superz/render/superz_buffer.h"

namespace superz {

/** Work counters of one merge. */
struct MergeStats {
  MergeMethod merge = MergeMethod::kExact;     // which merge produced the pixels
  CompositeMode mode = CompositeMode::kExact;  // transparency semantics of the segments
  PixelRect rect;                              // pixels written
  std::size_t pixels = 0;                      // rect.area()
  std::size_t segments = 0;                    // segments of the pixels in rect
  std::size_t fragments = 0;                   // fragments composited
  std::string ToString() const;
};

/** The Fig. 24 depth planes of a buffer: 0, Min(s[k]) and Max(s[k]) for each k, +inf; sorted. */
std::vector<float> PaperDepthPlanes(const SuperZBuffer& buffer);

class Merger {
 public:
  /** Prepares for `buffer`: the paper planes and scratch space for its longest list and
   * `max_fragments` fragments a pixel, so that no Merge allocates. */
  explicit Merger(const SuperZBuffer& buffer, int max_fragments = 8);
  /** After the buffer changed (re-cast, spliced): recompute the planes. */
  void SetBuffer(const SuperZBuffer& buffer);

  /** Writes the pixels of rect (clipped to the image) of `image` (buffer-sized) from buffer and
   * fragments (pixels outside fragments.rect have none) in settings.merge. Pixels outside rect
   * are untouched. Throws InputError for too few looks, a look transparency outside [0, 1] or an
   * image of another size. */
  MergeStats Merge(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                   const RenderSettings& settings, const FragmentLayers& fragments, PixelRect rect,
                   Image& image);

  const std::vector<float>& planes() const { return planes_; }

 private:
  // Pixel (x, y)'s fragments into fragments_, front to back; returns how many.
  std::size_t GatherFragments(const FragmentLayers& fragments, int x, int y);
  void MergeExactOnLanes(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                         const RenderSettings& settings, const FragmentLayers& fragments,
                         MergeStats& stats, Image& image);
  PixelRgba PaperPixel(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                       CompositeMode mode, std::size_t p, int nf, double early_termination);
  PixelRgba SegmentRgba(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                        CompositeMode mode, std::uint32_t i) const;

  std::vector<float> planes_;
  std::vector<LookedSegment> looked_;  // one pixel's segments with their looks
  std::vector<Fragment> fragments_;    // one pixel's fragments, front to back
  // (looks) MomentWeightsAt of each look's transparency, once a Merge (exact mode's colours).
  std::vector<MomentWeights> weights_;
  PixelScratch scratch_;
  Compositor compositor_;  // the exact merge's composite of its rectangle, and its lane layout
};

}  // namespace superz
