#pragma once
// Re-compositing of super-z lists (DESIGN.md §5) with the materials' current colours and
// transparencies, given at call time: a colour or transparency change re-composites without
// re-casting. Two modes (RenderSettings::mode), and every result says which one produced it:
//  - kPaper (Eqs. 9-11): segments in z_front order, a → t·a, c → t·c; overlaps ignored.
//  - kExact: optical density scaled, τ → t·τ, a' = 1 − e^(−tτ), c' = c·a'/a; overlapping segments
//    of different materials tidied as OpenEXR deep images (split at every other segment's ends,
//    α_part = 1 − (1 − α)^x, colour ∝ α_part/α; coincident pieces merged by optical depth). The
//    split does not depend on the looks, so it is done once per buffer (TidyLists).
// Front to back in transmittance form: C ← C + T·c_k, T ← T·(1 − a_k), stopping at
// 1 − T >= early_termination. Composite() works in float on a layout of the buffer made once per
// revision (LaneLists: eight pixels at once, one a SIMD lane). In exact mode its pieces carry
// their opacities at the looks' transparencies composed per group (internal/lane_opacities.h),
// composed again only in the blocks of a material whose transparency changes, so compositing needs
// no exp; early termination may stop inside a group (within 1 − early_termination).
// CompositeExactPixel() works in double. τ = +inf (fully opaque) is handled exactly.
//
// The output Image holds, per pixel, rgb = C + (1 − A)·background and alpha = A (linear; with the
// default black background rgb is premultiplied by alpha).
//
// Allocation: a Compositor keeps its scratch buffers; after the first call with a given buffer
// (or after Reserve) compositing a rectangle allocates nothing.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "superz/render/image.h"
#include "superz/render/material_look.h"
#include "superz/render/pixel_rect.h"
#include "superz/render/render_settings.h"
#include "superz/render/shade_moment.h"
#include "superz/render/superz_buffer.h"

namespace superz {

struct LaneLists;  // render/internal/: the layouts and looks tables a Compositor keeps
struct LaneLooks;
class Merger;

/** A volume segment ready for exact compositing: depth interval (mm), optical depth after the
 * transparency (τ' = t·τ, may be +inf) and its unpremultiplied colour k = c'/a' (which t does not
 * change). Its premultiplied colour is (1 − e^(−τ'))·k. */
struct LookedSegment {
  float z_front = 0, z_back = 0;
  double tau = 0;
  float r = 0, g = 0, b = 0;
};

/** A point sample (a rasterized fragment): depth (mm) and premultiplied RGBA. */
struct Fragment {
  float depth = 0;
  float r = 0, g = 0, b = 0, a = 0;
};

/** Scratch space of the per-pixel primitive; grows on demand, never shrinks. */
struct PixelScratch {
  std::vector<Fragment> fragments;
  std::vector<float> bounds;
  std::vector<int> active;
  std::vector<int> order;
  void Reserve(std::size_t segments, std::size_t fragments);
};

/** Result of one exact pixel composite: premultiplied colour and opacity. */
struct PixelRgba {
  double r = 0, g = 0, b = 0, a = 0;
};

/** The per-pixel primitive of exact mode (also for the volume-geometry merge, DESIGN.md §6):
 * composites one pixel's segments (any order, overlapping or not) and point-sample fragments
 * (any order) front to back. Overlaps are tidied; a segment that contains a fragment's depth is
 * split there by the §5 rule; a fragment at exactly a segment's z_front goes in front of it, at
 * its z_back behind it; fragments at one depth keep their given order. Stops at
 * A >= early_termination. Allocates only when `scratch` must grow. */
PixelRgba CompositeExactPixel(std::span<const LookedSegment> segments,
                              std::span<const Fragment> fragments, double early_termination,
                              PixelScratch& scratch);

struct CompositeStats {
  CompositeMode mode = CompositeMode::kExact;  // which mode produced the pixels
  PixelRect rect;                              // pixels written
  std::size_t segments = 0;                    // segments of the pixels written
  std::size_t pieces = 0;                      // tidied pieces of those pixels (exact mode)
  std::size_t tidied_pixels = 0;  // pixels that reached a group of coincident pieces (exact mode)
  bool tidied_buffer = false;     // exact mode had to tidy the buffer (a new revision) in this call
  // Rows of the mode's lane layout made in this call: the height for a new buffer, the rows of
  // its sub-object updates (SuperZBuffer::edits) since the last call, 0 when it was kept.
  int laid_out_rows = 0;
  // Blocks of eight pixels whose piece opacities were composed in this call (exact mode): those
  // laid out, and those holding a material whose transparency changed since the last call (a
  // block laid out again by a sub-object update and then composed at new transparencies counts
  // twice, as it is composed twice).
  std::size_t composed_blocks = 0;
  int threads = 1;  // threads that composited it (CompositeParallel)
  std::string ToString() const;
};

class Compositor {
 public:
  /** Composites `rect` (clipped to the image) of `buffer` into `image` with the given looks
   * (one per material index of the buffer) in settings.mode, with settings.background and
   * settings.early_termination. Pixels outside `rect` are left untouched. `image` must be
   * buffer-sized or empty (then it is allocated). Throws InputError for a look whose transparency
   * is outside [0, 1] or NaN, too few looks, or an image of another size. Each mode lays the
   * buffer out once (LaneLists; exact mode tidies it) and keeps that while buffer.revision stays
   * the same; after sub-object updates it lays out again only their rows, and after a change of
   * transparency exact mode composes again only the opacities of the blocks it touches. */
  CompositeStats Composite(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                           const RenderSettings& settings, PixelRect rect, Image& image);
  /** The whole image. */
  CompositeStats Composite(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                           const RenderSettings& settings, Image& image);

  /** The segments of pixel (x, y) with the looks applied (t = 0 segments dropped), into `out`
   * (cleared first). `weights`, when given, holds MomentWeightsAt(looks[m].transparency) for each
   * material m, so that a caller looking at many pixels computes them once; else they are
   * computed here. Throws InputError as Composite. */
  static void LookSegments(const SuperZBuffer& buffer, std::span<const MaterialLook> looks, int x,
                           int y, std::vector<LookedSegment>& out,
                           std::span<const MomentWeights> weights = {});

  /** Makes the mode's look-independent data of the buffer (exact: its tidy; paper: its segment
   * opacities) and the looks' lane tables, so that no later call in that mode allocates for
   * this buffer revision. */
  void Reserve(const SuperZBuffer& buffer, CompositeMode mode);

  Compositor();
  ~Compositor();
  Compositor(const Compositor& other);
  Compositor(Compositor&&) noexcept;
  Compositor& operator=(const Compositor& other);
  Compositor& operator=(Compositor&&) noexcept;

 private:
  friend CompositeStats CompositeParallel(const SuperZBuffer&, std::span<const MaterialLook>,
                                          const RenderSettings&, PixelRect, Image&,
                                          std::span<Compositor>, std::size_t);
  // The merge composites its rectangle here first, then merges the fragments of its pixels into
  // the pieces of the layout and looks tables that this Compositor just used (exact mode).
  friend class Merger;
  const LaneLists& exact_lanes() const;
  const LaneLooks& lane_looks() const;
  // The lane layouts and the looks as lane tables (render/internal/): no lane
  // type shows here.
  struct State;
  std::unique_ptr<State> state_;
};

/** Composites `rect` with one thread per Compositor in `workers` (rows split into bands;
 * workers[0] runs on the calling thread, the others are WorkerPool::Shared()'s), but no more
 * threads than the rectangle has multiples of `min_items_per_worker` lane items (0: as many as
 * workers): waking a sleeping thread costs some 10 µs on a loaded machine, as much as
 * compositing some 4·10^4 items. For whole-image re-composites (the call allocates); the
 * per-frame path uses Compositor::Composite. Returns the summed statistics. */
CompositeStats CompositeParallel(const SuperZBuffer& buffer, std::span<const MaterialLook> looks,
                                 const RenderSettings& settings, PixelRect rect, Image& image,
                                 std::span<Compositor> workers,
                                 std::size_t min_items_per_worker = std::size_t(1) << 16);

/** The rectangle to re-composite after the looks change from `before` to `after`: the union of
 * the screen rectangles of the materials whose look differs. */
PixelRect ChangedRect(const SuperZBuffer& buffer, std::span<const MaterialLook> before,
                      std::span<const MaterialLook> after);

}  // namespace superz
