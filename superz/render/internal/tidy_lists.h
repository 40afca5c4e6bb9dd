#pragma once
// The super-z lists tidied once for exact-mode compositing (DESIGN.md §5). In exact mode the split
// of overlapping segments does not depend on the looks: a piece covering the fraction x of a
// segment carries optical depth x·τ and the segment's colour per unit opacity k = c/a, and a
// transparency t scales every piece's τ alike. So the OpenEXR tidy is done here, once per buffer,
// and a re-composite only sums, per group of coincident pieces, t·τ and t·τ·k (the merge rule).
//
// Each pixel's pieces are in depth order (the lists must be sorted by z_front). Pieces either do
// not overlap or coincide; coincident pieces are adjacent and form a group: every piece but a
// group's last has kGroupContinues set in its material field. A piece of a fully opaque segment (τ
// = +inf) stores −x in `tau` so that the merge can still weight it by its length fraction.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "superz/render/superz_buffer.h"

namespace superz {

struct TidyLists {
  static constexpr std::uint16_t kGroupContinues = 0x8000;  // in `material`
  static constexpr std::uint16_t kMaterialMask = 0x7fff;

  int width = 0;
  int height = 0;              // rows tidied
  std::uint64_t revision = 0;  // SuperZBuffer::revision it was made from (0: none)

  // CSR: pixel p holds pieces [offset[p], offset[p + 1]).
  std::vector<std::uint32_t> offset;    // (width·height + 1)
  std::vector<float> tau;               // (pieces) x·τ, or −x for a segment of τ = +inf
  std::vector<float> diffuse;           // (pieces) shade_diffuse / a of its segment
  std::vector<float> specular;          // (pieces) shade_specular / a of its segment
  std::vector<std::uint16_t> material;  // (pieces) material index | kGroupContinues
  // (pieces) its segment's shade moment when the buffer has them (else empty): a piece has its
  // segment's colour per unit opacity at every transparency, as at t = 1.
  std::vector<ShadeMoment> moment;
  std::size_t overlapping_pixels = 0;  // pixels with at least one group of two or more

  struct Scratch {                      // kept so that re-tidying allocates only to grow
    std::vector<float> bounds;          // of one cluster
    std::vector<std::uint32_t> active;  // of one cluster
    std::vector<float> opacity;         // of the segments tidied
  } scratch;

  std::size_t num_pieces() const { return tau.size(); }
};

/** Tidies every pixel of `buffer` into `out`, reusing its capacity. Segments of zero optical depth
 * give no pieces (no look can make them visible), though their ends still split the segments
 * they overlap. Every segment (of any look) splits the others, so with early termination a pixel
 * may stop inside a segment where a list without a hidden material would not: the results differ
 * by at most 1 − early_termination. Throws InputError for a material index above kMaterialMask;
 * on a throw `out` has revision 0. */
void TidyBuffer(const SuperZBuffer& buffer, TidyLists& out);

/** As TidyBuffer for rows [y0, y1) only (clamped to the buffer): `out` holds their pixels from 0
 * and keeps revision 0, since it is not a tidy of the whole buffer. */
void TidyRows(const SuperZBuffer& buffer, int y0, int y1, TidyLists& out);

}  // namespace superz
