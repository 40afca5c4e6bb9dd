#include "superz/render/internal/lane_opacities.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <vector>

#include "superz/base/check.h"
#include "superz/render/internal/lane_shades.h"
#include "superz/render/internal/lane_vector.h"
#include "superz/render/internal/opacity_math.h"
#include "superz/render/internal/worker_pool.h"
#include "superz/render/material_look.h"

namespace superz {
namespace {

using namespace lane_vector;

// The transparencies as lookup tables of eight, and each group's total weight (a block's steps),
// per thread: they only grow, so composing allocates only for a longer block than before.
struct Scratch {
  std::vector<float> t, changed;
  std::vector<float> totals;
  std::unique_ptr<bool[]> single;
  std::size_t single_size = 0;
};
thread_local Scratch scratch;

constexpr std::size_t kItemsPerThread = std::size_t(1) << 16;

// Opacities below float's smallest normal number add nothing visible, and would make every
// vector operation on them take a slow microcode path when compositing.
[[gnu::always_inline]] inline Float8 FlushSubnormal(Float8 a) {
  return Zero(a >= std::numeric_limits<float>::min(), a);
}

// The transparencies, and 1 for each changed material, as lookup tables of eight.
struct Tables {
  const float* t;
  const float* changed;
  int count;
};

// A step's weights u: τ' = t·τ for the pieces of finite τ (`finite`), or x for the visible pieces
// of fully opaque segments, stored as −x (`opaque`); the others 0.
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
// Unless kAll, steps with no piece of a changed material (`changed`: 1 in their tables) are kept.
template <bool kAll, bool kInfinite, bool kOneTable>
[[gnu::always_inline]] inline void SinglePieces(const LaneLists& L, const Tables& tables,
                                                std::size_t s0, std::size_t s1, float* out) {
  for (std::size_t s = s0; s < s1; ++s) {
    const std::size_t i = s * kLanes;
    const Int8 m = LoadMaterials(L.material.data() + i);
    if (!kAll && !Any(Lookup<kOneTable>(tables.changed, tables.count, m) > 0.0f)) continue;
    const Float8 t = Lookup<kOneTable>(tables.t, tables.count, m);
    const Weights u = WeightsOf<kInfinite>(LoadFloats(L.value.data() + i), t);
    Float8 a, e;
    OpacityTransmittance(u.finite, a, e);
    if constexpr (kInfinite) a = Select(u.opaque > 0.0f, Float8{} + 1.0f, a);
    a = FlushSubnormal(a);
    std::memcpy(out + i, &a, sizeof a);
  }
}

// A block with groups, in two passes over its steps. Forward: each group's totals, kept at its last
// piece (a_g in `opacity`, U in `totals`, negative for an opaque group); a step where no lane is in
// a group has only single pieces, done there (`single`; unless kAll, kept where none is of a
// changed material). Backward, over the other steps: the suffix sums R_j and each piece's a'_j
// (lane_opacities.h).
template <bool kAll, bool kInfinite, bool kOneTable>
[[gnu::always_inline]] inline void GroupedPieces(LaneLists& L, const Tables& tables, std::size_t s0,
                                                 std::size_t s1, float* totals, bool* single) {
  Float8 sum_finite = {}, sum_opaque = {};  // of the open groups (0 where none is)
  Int8 open = {};                           // lanes whose previous piece continues a group
  for (std::size_t s = s0; s < s1; ++s) {
    const std::size_t i = s * kLanes;
    const Int8 m = LoadMaterials(L.material.data() + i);
    const Int8 continues = (m & LaneLists::kGroupContinues) != 0;
    const Int8 idx = m & LaneLists::kMaterialMask;
    single[s - s0] = !Any(continues | open);
    open = continues;
    if (!kAll && single[s - s0] &&
        !Any(Lookup<kOneTable>(tables.changed, tables.count, idx) > 0.0f))
      continue;
    const Float8 t = Lookup<kOneTable>(tables.t, tables.count, idx);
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
    if (single[s - s0]) a = FlushSubnormal(a);
    std::memcpy(L.opacity.data() + i, &a, sizeof a);
    std::memcpy(totals + (s - s0) * kLanes, &total, sizeof total);
    sum_finite = Zero(continues, sum_finite);
  }
  // A single-piece step has every lane at the end of a group, so it carries nothing backwards.
  Float8 ag = {}, U = {}, R = {};
  Int8 opaque = {};
  for (std::size_t s = s1; s-- > s0;) {
    if (single[s - s0]) continue;
    const std::size_t i = s * kLanes;
    const Int8 m = LoadMaterials(L.material.data() + i);
    const Int8 ends = (m & LaneLists::kGroupContinues) == 0;
    const Float8 t = Lookup<kOneTable>(tables.t, tables.count, m & LaneLists::kMaterialMask);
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

template <bool kAll, bool kOneTable>
[[gnu::always_inline]] inline std::size_t ComposeBlocks(LaneLists& L, const Tables& tables,
                                                        std::uint64_t changed, std::size_t b0,
                                                        std::size_t b1, float* totals,
                                                        bool* single) {
  std::size_t composed = 0;
  for (std::size_t b = b0; b < b1; ++b) {
    if (!kAll && !(L.block_materials[b] & changed)) continue;
    ++composed;
    const std::size_t s0 = L.block_step[b], s1 = L.block_step[b + 1];
    switch (L.block_kind[b]) {
      case 0:
        SinglePieces<kAll, false, kOneTable>(L, tables, s0, s1, L.opacity.data());
        break;
      case LaneLists::kHasInfinite:
        SinglePieces<kAll, true, kOneTable>(L, tables, s0, s1, L.opacity.data());
        break;
      case LaneLists::kHasGroups:
        GroupedPieces<kAll, false, kOneTable>(L, tables, s0, s1, totals, single);
        break;
      default:
        GroupedPieces<kAll, true, kOneTable>(L, tables, s0, s1, totals, single);
        break;
    }
  }
  return composed;
}

// changed == ~0: every block and piece.
SUPERZ_AVX2_CLONE std::size_t ComposeBlockRange(LaneLists& L, const Tables& tables,
                                                std::uint64_t changed, std::size_t b0,
                                                std::size_t b1, float* totals, bool* single) {
  const bool all = changed == ~std::uint64_t(0);
  if (tables.count == 1)
    return all ? ComposeBlocks<true, true>(L, tables, changed, b0, b1, totals, single)
               : ComposeBlocks<false, true>(L, tables, changed, b0, b1, totals, single);
  return all ? ComposeBlocks<true, false>(L, tables, changed, b0, b1, totals, single)
             : ComposeBlocks<false, false>(L, tables, changed, b0, b1, totals, single);
}

// Every step's pieces as groups of one, into `out`.
SUPERZ_AVX2_CLONE void SinglePieceRange(const LaneLists& L, const Tables& tables, bool infinite,
                                        float* out) {
  const std::size_t steps = L.num_steps();
  if (tables.count == 1)
    infinite ? SinglePieces<true, true, true>(L, tables, 0, steps, out)
             : SinglePieces<true, false, true>(L, tables, 0, steps, out);
  else
    infinite ? SinglePieces<true, true, false>(L, tables, 0, steps, out)
             : SinglePieces<true, false, false>(L, tables, 0, steps, out);
}

float TransparencyOf(std::span<const float> transparency, int m) {
  return m < int(transparency.size()) ? transparency[m] : 1.0f;
}

void CheckComposable(const LaneLists& lanes, std::size_t b0, std::size_t b1) {
  SUPERZ_CHECK(lanes.mode == CompositeMode::kExact && b0 <= b1 &&
               b1 + 1 <= lanes.block_step.size() && lanes.opacity.size() == lanes.value.size() &&
               lanes.opacity_t.size() >= std::size_t(lanes.num_materials));
}

// lanes.opacity_t and `changed` (~0: all) as lookup tables, in this thread's scratch.
Tables MakeTables(const LaneLists& lanes, std::uint64_t changed) {
  const int count = std::max(1, (lanes.num_materials + kLanes - 1) / kLanes);
  scratch.t.assign(std::size_t(count) * kLanes, 0.0f);
  scratch.changed.assign(std::size_t(count) * kLanes, 0.0f);
  for (int m = 0; m < lanes.num_materials; ++m) {
    scratch.t[m] = lanes.opacity_t[m];
    scratch.changed[m] = (changed & LaneLists::MaterialBit(m)) ? 1.0f : 0.0f;
  }
  return {scratch.t.data(), scratch.changed.data(), count};
}

// Composes the blocks of [b0, b1) that hold a material of `changed` (~0: all) at lanes.opacity_t.
std::size_t Compose(LaneLists& lanes, std::uint64_t changed, std::size_t b0, std::size_t b1) {
  const Tables tables = MakeTables(lanes, changed);
  std::size_t longest = 0;
  for (std::size_t b = b0; b < b1; ++b)
    longest = std::max<std::size_t>(longest, lanes.block_step[b + 1] - lanes.block_step[b]);
  if (scratch.totals.size() < longest * kLanes) scratch.totals.resize(longest * kLanes);
  if (scratch.single_size < longest) {
    scratch.single = std::make_unique<bool[]>(longest);
    scratch.single_size = longest;
  }
  return ComposeBlockRange(lanes, tables, changed, b0, b1, scratch.totals.data(),
                           scratch.single.get());
}

}  // namespace

void ComposeOpacities(LaneLists& lanes, std::size_t b0, std::size_t b1) {
  CheckComposable(lanes, b0, b1);
  Compose(lanes, ~std::uint64_t(0), b0, b1);
}

void SinglePieceOpacities(const LaneLists& lanes, std::span<float> out) {
  CheckComposable(lanes, 0, lanes.block_kind.size());
  SUPERZ_CHECK(out.size() == lanes.value.size());
  bool infinite = false;
  for (std::uint8_t kind : lanes.block_kind) infinite |= (kind & LaneLists::kHasInfinite) != 0;
  SinglePieceRange(lanes, MakeTables(lanes, ~std::uint64_t(0)), infinite, out.data());
}

std::uint64_t ChangedTransparencies(const LaneLists& lanes, std::span<const float> transparency) {
  std::uint64_t changed = 0;
  for (int m = 0; m < lanes.num_materials; ++m)
    if (lanes.opacity_t[m] != TransparencyOf(transparency, m)) changed |= LaneLists::MaterialBit(m);
  return changed;
}

void CheckTransparencies(std::span<const float> transparency) {
  for (std::size_t m = 0; m < transparency.size(); ++m) CheckTransparency(transparency[m], m);
}

namespace {

// Composes the blocks of `lanes` that hold a material of `changed` on up to `threads` threads.
std::size_t ComposeChanged(LaneLists& lanes, std::uint64_t changed, int threads) {
  const std::size_t blocks = lanes.block_kind.size();
  // A thread is worth waking (some 10 µs on a loaded machine) only for enough items; one thread
  // needs no pool (made on first use).
  const std::size_t items = std::size_t(lanes.num_steps()) * kLanes;
  if (threads > 1)
    threads = int(std::clamp<std::size_t>(
        items / kItemsPerThread, 1, std::size_t(std::min(threads, WorkerPool::Shared().size()))));
  if (threads <= 1) return Compose(lanes, changed, 0, blocks);
  // Bands of about equal steps, one a thread; each thread has its own scratch.
  const auto band_start = [&](int k) {
    const std::uint64_t target = std::uint64_t(lanes.num_steps()) * k / threads;
    return std::size_t(
        std::lower_bound(lanes.block_step.begin(), lanes.block_step.end() - 1, target) -
        lanes.block_step.begin());
  };
  std::vector<std::size_t> composed(threads, 0);
  std::vector<std::exception_ptr> errors(threads);
  WorkerPool::Shared().Run(threads, [&](int i) {
    try {
      composed[i] =
          Compose(lanes, changed, band_start(i), i + 1 == threads ? blocks : band_start(i + 1));
    } catch (...) {
      errors[i] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  std::size_t total = 0;
  for (std::size_t n : composed) total += n;
  return total;
}

}  // namespace

std::size_t SetTransparencies(LaneLists& lanes, std::span<const float> transparency, int threads) {
  CheckTransparencies(transparency);
  const std::uint64_t changed = ChangedTransparencies(lanes, transparency);
  if (!changed) return 0;
  CheckComposable(lanes, 0, lanes.block_kind.size());
  for (int m = 0; m < lanes.num_materials; ++m)
    lanes.opacity_t[m] = TransparencyOf(transparency, m);
  try {
    const std::size_t composed = ComposeChanged(lanes, changed, threads);
    ComposeShades(lanes, 0, lanes.block_kind.size(), changed);
    return composed;
  } catch (...) {
    // Some blocks may hold the new opacities and some the old: the layout is no longer complete.
    lanes.revision = 0;
    throw;
  }
}

}  // namespace superz
