#include "render/lane_opacities.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

#include "geometry/check.h"
#include "render/lane_vector.h"
#include "render/opacity_math.h"

namespace superz {
namespace {

using namespace lane_vector;

// The transparencies as lookup tables of eight, and each group's total weight (a block's steps),
// per thread: they only grow, so composing allocates only for a longer block than before.
struct Scratch {
  std::vector<float> t;
  std::vector<float> totals;
  std::unique_ptr<bool[]> single;
  std::size_t single_size = 0;
};
thread_local Scratch scratch;

// Opacities below float's smallest normal number add nothing visible, and would make every
// vector operation on them take a slow microcode path when compositing.
[[gnu::always_inline]] inline Float8 FlushSubnormal(Float8 a) {
  return Zero(a >= std::numeric_limits<float>::min(), a);
}

// A step's weights u: τ' = t·τ for the pieces of finite τ, or (`opaque_u`) x for the visible pieces
// of fully opaque segments (stored as −x), the others 0.
struct Weights {
  Float8 finite, opaque;
};

template <bool kInfinite>
[[gnu::always_inline]] inline Weights WeightsOf(Float8 value, Float8 t) {
  if constexpr (!kInfinite) return {t * value, Float8{}};
  const Int8 infinite = value < 0.0f;
  return {Zero(~infinite, t * value), Zero(infinite & (t > 0.0f), -value)};
}

// A block without groups: each piece is a group of one, a' = 1 − e^(−τ') (1 if opaque and shown).
template <bool kInfinite, bool kOneTable>
[[gnu::always_inline]] inline void SinglePieces(LaneLists& L, const float* t_table, int tables,
                                                std::size_t s0, std::size_t s1) {
  for (std::size_t s = s0; s < s1; ++s) {
    const std::size_t i = s * kLanes;
    const Float8 t = Lookup<kOneTable>(t_table, tables, LoadMaterials(L.material.data() + i));
    const Weights u = WeightsOf<kInfinite>(LoadFloats(L.value.data() + i), t);
    Float8 a, e;
    OpacityTransmittance(u.finite, a, e);
    if constexpr (kInfinite) a = Select(u.opaque > 0.0f, Float8{} + 1.0f, a);
    a = FlushSubnormal(a);
    std::memcpy(L.opacity.data() + i, &a, sizeof a);
  }
}

// A block with groups, in two passes over its steps. Forward: each group's totals, kept at its last
// piece (a_g in `opacity`, U in `totals`, negative for an opaque group); a step where no lane is in
// a group has only single pieces, done there (`single`). Backward, over the other steps: the suffix
// sums R_j and each piece's a'_j (lane_opacities.h).
template <bool kInfinite, bool kOneTable>
[[gnu::always_inline]] inline void GroupedPieces(LaneLists& L, const float* t_table, int tables,
                                                 std::size_t s0, std::size_t s1, float* totals,
                                                 bool* single) {
  Float8 sum_finite = {}, sum_opaque = {};
  Int8 open = {};  // lanes whose previous piece continues a group
  for (std::size_t s = s0; s < s1; ++s) {
    const std::size_t i = s * kLanes;
    const Int8 m = LoadMaterials(L.material.data() + i);
    const Int8 continues = (m & LaneLists::kGroupContinues) != 0;
    const Float8 t = Lookup<kOneTable>(t_table, tables, m & LaneLists::kMaterialMask);
    const Weights u = WeightsOf<kInfinite>(LoadFloats(L.value.data() + i), t);
    sum_finite += u.finite;
    Float8 a, e, total = sum_finite;
    OpacityTransmittance(sum_finite, a, e);
    if constexpr (kInfinite) {
      sum_opaque += u.opaque;
      const Int8 opaque = sum_opaque > 0.0f;
      a = Select(opaque, Float8{} + 1.0f, a);
      total = Select(opaque, -sum_opaque, total);
      sum_opaque = Zero(continues, sum_opaque);
    }
    single[s - s0] = !Any(continues | open);
    if (single[s - s0]) a = FlushSubnormal(a);
    std::memcpy(L.opacity.data() + i, &a, sizeof a);
    std::memcpy(totals + (s - s0) * kLanes, &total, sizeof total);
    sum_finite = Zero(continues, sum_finite);
    open = continues;
  }
  // A single-piece step has every lane at the end of a group, so it carries nothing backwards.
  Float8 ag = {}, U = {}, R = {};
  Int8 opaque = {};
  for (std::size_t s = s1; s-- > s0;) {
    if (single[s - s0]) continue;
    const std::size_t i = s * kLanes;
    const Int8 m = LoadMaterials(L.material.data() + i);
    const Int8 ends = (m & LaneLists::kGroupContinues) == 0;
    const Float8 t = Lookup<kOneTable>(t_table, tables, m & LaneLists::kMaterialMask);
    const Weights w = WeightsOf<kInfinite>(LoadFloats(L.value.data() + i), t);
    ag = Select(ends, LoadFloats(L.opacity.data() + i), ag);
    const Float8 total = LoadFloats(totals + (s - s0) * kLanes);
    if constexpr (kInfinite) opaque = ends ? Int8(total < 0.0f) : opaque;
    U = Select(ends, kInfinite ? Select(opaque, -total, total) : total, U);
    const Float8 u = kInfinite ? Select(opaque, w.opaque, w.finite) : w.finite;
    R = Zero(~ends, R) + u;
    const Float8 share = u / (R + (1.0f - ag) * (U - R));  // 1 for a group of one
    const Float8 a = Zero(R > 0.0f, ag * share);
    const Float8 capped = FlushSubnormal(Select(a > 1.0f, Float8{} + 1.0f, a));
    std::memcpy(L.opacity.data() + i, &capped, sizeof capped);
  }
}

template <bool kOneTable>
[[gnu::always_inline]] inline void ComposeBlocks(LaneLists& L, const float* t_table, int tables,
                                                 std::size_t b0, std::size_t b1, float* totals,
                                                 bool* single) {
  for (std::size_t b = b0; b < b1; ++b) {
    const std::size_t s0 = L.block_step[b], s1 = L.block_step[b + 1];
    switch (L.block_kind[b]) {
      case 0:
        SinglePieces<false, kOneTable>(L, t_table, tables, s0, s1);
        break;
      case LaneLists::kHasInfinite:
        SinglePieces<true, kOneTable>(L, t_table, tables, s0, s1);
        break;
      case LaneLists::kHasGroups:
        GroupedPieces<false, kOneTable>(L, t_table, tables, s0, s1, totals, single);
        break;
      default:
        GroupedPieces<true, kOneTable>(L, t_table, tables, s0, s1, totals, single);
        break;
    }
  }
}

SUPERZ_AVX2_CLONE void ComposeBlockRange(LaneLists& L, const float* t_table, int tables,
                                         std::size_t b0, std::size_t b1, float* totals,
                                         bool* single) {
  if (tables == 1) {
    ComposeBlocks<true>(L, t_table, tables, b0, b1, totals, single);
  } else {
    ComposeBlocks<false>(L, t_table, tables, b0, b1, totals, single);
  }
}

float TransparencyOf(std::span<const float> transparency, int m) {
  return m < int(transparency.size()) ? transparency[m] : 1.0f;
}

}  // namespace

void ComposeOpacities(LaneLists& lanes, std::size_t b0, std::size_t b1) {
  SUPERZ_CHECK(lanes.mode == CompositeMode::kExact && b0 <= b1 &&
               b1 + 1 <= lanes.block_step.size() && lanes.opacity.size() == lanes.value.size() &&
               lanes.opacity_t.size() >= std::size_t(lanes.num_materials));
  const int tables = std::max(1, (lanes.num_materials + kLanes - 1) / kLanes);
  scratch.t.assign(std::size_t(tables) * kLanes, 0.0f);
  std::copy(lanes.opacity_t.begin(), lanes.opacity_t.begin() + lanes.num_materials,
            scratch.t.begin());
  std::size_t longest = 0;
  for (std::size_t b = b0; b < b1; ++b)
    longest = std::max<std::size_t>(longest, lanes.block_step[b + 1] - lanes.block_step[b]);
  if (scratch.totals.size() < longest * kLanes) scratch.totals.resize(longest * kLanes);
  if (scratch.single_size < longest) {
    scratch.single = std::make_unique<bool[]>(longest);
    scratch.single_size = longest;
  }
  ComposeBlockRange(lanes, scratch.t.data(), tables, b0, b1, scratch.totals.data(),
                    scratch.single.get());
}

bool TransparenciesDiffer(const LaneLists& lanes, std::span<const float> transparency) {
  for (int m = 0; m < lanes.num_materials; ++m)
    if (lanes.opacity_t[m] != TransparencyOf(transparency, m)) return true;
  return false;
}

std::size_t SetTransparencies(LaneLists& lanes, std::span<const float> transparency) {
  std::uint64_t changed = 0;
  for (int m = 0; m < lanes.num_materials; ++m) {
    const float t = TransparencyOf(transparency, m);
    if (lanes.opacity_t[m] != t) changed |= LaneLists::MaterialBit(m);
    lanes.opacity_t[m] = t;
  }
  if (!changed) return 0;
  // Runs of blocks to compose again, each in one call.
  std::size_t composed = 0;
  const std::size_t blocks = lanes.block_kind.size();
  for (std::size_t b = 0; b < blocks;) {
    if (!(lanes.block_materials[b] & changed)) {
      ++b;
      continue;
    }
    std::size_t end = b + 1;
    while (end < blocks && (lanes.block_materials[end] & changed)) ++end;
    ComposeOpacities(lanes, b, end);
    composed += end - b;
    b = end;
  }
  return composed;
}

}  // namespace superz
