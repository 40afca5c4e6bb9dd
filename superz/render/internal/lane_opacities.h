#pragma once
// Exact mode's piece opacities at the materials' transparencies, composed per group of coincident
// pieces (LaneLists::opacity), so that compositing takes the pieces one at a time, C ← C + T·a'·k,
// T ← T·(1 − a'), with no exp and no group arithmetic at any looks. They are composed when a layout
// is made, and again only in the blocks that hold a material whose transparency changed; a colour
// change or a moving probe recomposes nothing.
//
// Per piece τ' = t·τ (the tidied x·τ times its material's t). A group of coincident pieces merges
// to a_g = 1 − e^(−Στ') with colour weights ω_j = τ'_j / Στ' (if some piece is of a fully opaque
// segment and visible: a_g = 1 and ω_j = x_j / Σx over those pieces, the others 0), DESIGN.md §5.
// Piece j gets a'_j = a_g·ω_j / (1 − a_g·Σ_{i<j} ω_i), so that the factors 1 − a'_j telescope to
// 1 − a_g and piece j adds T·a_g·ω_j·k_j. In the form computed, with the suffix sum
// R_j = Σ_{i>=j} u_i of the weights u (τ' or x) and their total U,
//   a'_j = a_g·u_j / (R_j + (1 − a_g)·(U − R_j)),
// the denominator has no cancellation even where a_g rounds to 1, and a single piece gets a_g
// itself. Early termination may stop a lane inside a group: within 1 − early_termination of the
// merge, the bound of early termination itself.

#include <cstddef>
#include <cstdint>
#include <span>

#include "superz/render/internal/lane_lists.h"

namespace superz {

/** Composes the opacities of blocks [b0, b1) of exact-mode `lanes` at lanes.opacity_t. */
void ComposeOpacities(LaneLists& lanes, std::size_t b0, std::size_t b1);

/** Writes into `out` (lanes.value.size()) each piece's opacity at lanes.opacity_t as if it were a
 * group of one, 1 − e^(−t·τ) (1 for a shown piece of a fully opaque segment), in one pass over all
 * steps: one exp a piece and no group weights, the least that composing exact-mode opacities does.
 * For measuring how close ComposeOpacities comes to it (superz_bench); equal to `opacity` for a
 * layout without groups. */
void SinglePieceOpacities(const LaneLists& lanes, std::span<float> out);

/** LaneLists::MaterialBit of each material whose transparency in `transparency` (one per material
 * of `lanes`; missing ones count as 1) differs from the one its opacities were composed at; 0 when
 * none does. */
std::uint64_t ChangedTransparencies(const LaneLists& lanes, std::span<const float> transparency);

/** Throws InputError naming the first material whose transparency is outside [0, 1] or NaN. */
void CheckTransparencies(std::span<const float> transparency);

/** Makes lanes.opacity_t `transparency` (as above; CheckTransparencies first) and composes again
 * the blocks that hold a material whose transparency changed (in them, the changed materials'
 * single pieces and every group), on up to `threads` threads (WorkerPool::Shared()), and the
 * changed materials' colours where the layout has shade moments (ComposeShades); returns how
 * many blocks. Exact-mode layouts only. If composing throws, `lanes` gets revision 0 (incomplete,
 * to be laid out again). */
std::size_t SetTransparencies(LaneLists& lanes, std::span<const float> transparency,
                              int threads = 1);

}  // namespace superz
