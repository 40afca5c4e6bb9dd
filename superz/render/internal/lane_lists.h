#pragma once
// A buffer's lists laid out for compositing eight pixels at once, one pixel a SIMD lane. Each row
// is cut into blocks of kLanes consecutive pixels; a block's lists are interleaved item by item,
// so step s of a block holds item s of each of its pixels' lists, and a lane whose list is shorter
// holds padding items that composite to nothing. Every field of a step is then one vector load,
// with no gather. Neighbouring pixels have lists of about the same length, so padding is small.
//
// The layout is made once per buffer revision, for one mode:
//  - exact: the tidied pieces of TidyLists (DESIGN.md §5); `value` is x·τ, or −x for a piece of a
//    fully opaque segment, and a piece's colour is per unit opacity. Its opacity at the materials'
//    transparencies is kept too, composed per group (4 bytes more an item, lane_opacities.h): the
//    one part that depends on the looks, composed again only where a transparency changes. With
//    the segments' shade moments, the colours at those transparencies are composed alike, from
//    the colours at t = 1 and the moments kept beside them (20 bytes more, lane_shades.h);
//  - paper: the segments in z_front order; `value` is the opacity 1 − e^(−τ) and the colour is the
//    segment's premultiplied shade.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "superz/render/internal/tidy_lists.h"
#include "superz/render/render_settings.h"
#include "superz/render/superz_buffer.h"

namespace superz {

struct LaneLists {
  static constexpr int kLanes = 8;
  static constexpr std::uint16_t kGroupContinues = TidyLists::kGroupContinues;  // in `material`
  static constexpr std::uint16_t kMaterialMask = TidyLists::kMaterialMask;
  // Per block: what its items hold, so that compositing picks the cheapest kernel that is exact.
  static constexpr std::uint8_t kHasGroups = 1;    // some piece belongs to a group of two or more
  static constexpr std::uint8_t kHasInfinite = 2;  // some piece is of a fully opaque segment

  CompositeMode mode = CompositeMode::kExact;
  int width = 0;
  int height = 0;
  int blocks_per_row = 0;      // ⌈width / kLanes⌉
  std::uint64_t revision = 0;  // SuperZBuffer::revision it was made from (0: none)
  int num_materials = 0;       // 1 + the largest material index used

  // CSR of the items per pixel (row-major): pixel p has pixel_offset[p + 1] − pixel_offset[p].
  std::vector<std::uint32_t> pixel_offset;  // (width·height + 1)
  // Block b = y·blocks_per_row + x / kLanes holds steps [block_step[b], block_step[b + 1]).
  std::vector<std::uint32_t> block_step;       // (blocks + 1)
  std::vector<std::uint8_t> block_kind;        // (blocks) kHasGroups | kHasInfinite
  std::vector<std::uint64_t> block_materials;  // (blocks) MaterialBit of each material in it
  // Item of lane k at step s: index s·kLanes + k.
  std::vector<float> value;             // exact: x·τ or −x; paper: opacity
  std::vector<float> diffuse;           // shade_diffuse (exact: per unit opacity)
  std::vector<float> specular;          // shade_specular (exact: per unit opacity)
  std::vector<std::uint16_t> material;  // material index | kGroupContinues (exact)
  // Exact mode: the pieces' opacities at the transparencies opacity_t, composed per group so that
  // they composite one at a time (transmittance 1 − a) with no exp and no group arithmetic: a
  // single piece has its own 1 − e^(−t·τ); a group's pieces split its opacity by their colour
  // weights so that, one after the other, they add what the merged group would (lane_opacities.h).
  std::vector<float> opacity;
  std::vector<float> opacity_t;  // (num_materials) exact: the transparency `opacity` is composed at
  // Exact mode with the buffer's shade moments (else empty): each piece's diffuse and specular at
  // t = 1 and its moment, from which `diffuse` and `specular` are composed at opacity_t.
  bool shade_moments = false;
  std::vector<float> diffuse_1, specular_1;
  std::vector<ShadeMoment> moment;
  std::vector<MomentWeights> moment_weights;  // (num_materials) scratch of ComposeShades
  std::size_t overlapping_pixels = 0;         // pixels with a group of two or more pieces (exact)

  /** Bit of material m in block_materials: m itself below 63; bit 63 stands for all others. */
  static constexpr std::uint64_t MaterialBit(int m) {
    return std::uint64_t(1) << (m < 63 ? m : 63);
  }

  std::size_t num_steps() const { return block_step.empty() ? 0 : block_step.back(); }
  std::size_t bytes() const;
};

/** Calls f(x.value...), f(x.diffuse...), f(x.specular...), f(x.material...) over the item fields of
 * every argument (LaneLists, or lists with fields of those names), in that order: the one place
 * that lists them, for code that treats every field alike. Exact mode's `opacity` is apart. */
template <typename F, typename... Items>
void ForEachItemField(F&& f, Items&&... x) {
  f(x.value...);
  f(x.diffuse...);
  f(x.specular...);
  f(x.material...);
}

/** Lays out `buffer` for `mode` into `out`, reusing its capacity. Exact mode tidies it (TidyRows,
 * a few rows at a time so that the pieces are never all held twice) and composes the pieces'
 * opacities at `transparency` (one per material; missing ones are 1). Throws InputError as
 * TidyBuffer, for a transparency outside [0, 1], or when the steps would overflow their 32-bit
 * index; on a throw `out` has revision 0. */
void LayOutLanes(const SuperZBuffer& buffer, CompositeMode mode, LaneLists& out,
                 std::span<const float> transparency = {});

/** Makes `lanes`, a complete layout of an earlier revision of `buffer` that differs from it only
 * in rows [y0, y1), the layout of `buffer` (as LayOutLanes would make it at lanes.opacity_t): lays
 * out those rows again and splices them in, so that the other rows are moved, not laid out. Throws
 * InputError for a layout of another size or incomplete, rows outside the image, or too many steps;
 * on a throw `lanes` is as it was. */
void RelayOutRows(const SuperZBuffer& buffer, int y0, int y1, LaneLists& lanes);

}  // namespace superz
