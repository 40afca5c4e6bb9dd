#pragma once
// Eight-lane helpers shared by the kernels over LaneLists (compositing and composing opacities):
// masks, lookups in tables of eight held in vectors, and one step's items as vectors. Inline only:
// their 32-byte vectors never cross a call, so the AVX calling convention never matters.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "superz/render/internal/lane_lists.h"
#include "superz/render/internal/opacity_math.h"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace superz::lane_vector {

constexpr int kLanes = LaneLists::kLanes;
using U16x8 = std::uint16_t __attribute__((vector_size(16)));
using U64x4 = std::uint64_t __attribute__((vector_size(32)));

[[gnu::always_inline]] inline bool Any(Int8 mask) {
#if defined(__SSE2__)  // one movemask instead of a chain of scalar moves
  Int4 lo, hi;
  std::memcpy(&lo, &mask, sizeof lo);
  std::memcpy(&hi, reinterpret_cast<const char*>(&mask) + sizeof lo, sizeof hi);
  return _mm_movemask_ps(__m128(lo | hi)) != 0;
#else
  const U64x4 v = std::bit_cast<U64x4>(mask);
  return (v[0] | v[1] | v[2] | v[3]) != 0;
#endif
}

[[gnu::always_inline]] inline Float8 Select(Int8 mask, Float8 a, Float8 b) { return mask ? a : b; }
[[gnu::always_inline]] inline Float8 Zero(Int8 keep, Float8 a) {  // a where keep, 0 elsewhere
  return opacity_math::FromBits(opacity_math::Bits(a) & keep);
}

[[gnu::always_inline]] inline Float8 Table(const float* table, int k) {
  Float8 v;
  std::memcpy(&v, table + kLanes * k, sizeof v);
  return v;
}

// Lane k gets entry idx[k] of the tables (a permute a table of eight): entry idx[k] mod 8 of
// table idx[k] / 8, clamped to the tables there are.
template <bool kOneTable>
[[gnu::always_inline]] inline Float8 Lookup(const float* table, int tables, Int8 idx) {
#if defined(__clang__)
  // Clang's shuffles take constant indices only: the same entries, read lane by lane.
  Float8 v = {};
  for (int lane = 0; lane < kLanes; ++lane) {
    int k = 0;
    if constexpr (!kOneTable) {
      k = idx[lane] >> 3;
      k = k < tables ? k : tables - 1;
      k = k > 0 ? k : 0;
    }
    v[lane] = table[kLanes * k + (idx[lane] & (kLanes - 1))];
  }
  return v;
#else
  Float8 v = __builtin_shuffle(Table(table, 0), idx);
  if constexpr (!kOneTable)
    for (int k = 1; k < tables; ++k)
      v = Select(idx >= kLanes * k, __builtin_shuffle(Table(table, k), idx), v);
  return v;
#endif
}

[[gnu::always_inline]] inline Float8 LoadFloats(const float* p) {
  Float8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// The materials of eight items, zero-extended as an interleave with zeros, which GCC makes one
// vpmovzxwd (a convertvector becomes four instructions).
[[gnu::always_inline]] inline Int8 LoadMaterials(const std::uint16_t* p) {
  U16x8 m;
  std::memcpy(&m, p, sizeof m);
  static_assert(std::endian::native == std::endian::little);
  return std::bit_cast<Int8>(
      __builtin_shufflevector(m, U16x8{}, 0, 8, 1, 8, 2, 8, 3, 8, 4, 8, 5, 8, 6, 8, 7, 8));
}

}  // namespace superz::lane_vector

// x86-64-v3 is AVX2 with FMA; the kernels' files are compiled with -ffp-contract=fast, so that
// clone fuses their multiply-adds (a fifth fewer instructions in the exp). Not under
// ThreadSanitizer, which instruments the clones' resolver, run by the loader before the
// sanitizer's runtime is up.
#if defined(__SANITIZE_THREAD__)
#define SUPERZ_AVX2_CLONE
#elif defined(__x86_64__) && defined(__GNUC__)  // GCC, and Clang from 14
#define SUPERZ_AVX2_CLONE __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define SUPERZ_AVX2_CLONE
#endif
