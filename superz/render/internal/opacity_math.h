#pragma once
// Opacity and transmittance of an optical depth in float, scalar or four or eight lanes at once
// (GCC/Clang vector extensions: SSE2 on x86-64 and NEON on ARM without target flags; eight lanes
// are two registers there, one in an AVX2 clone).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

// 32-byte vectors pass through inline helpers only, so the AVX calling convention never matters.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace superz {

using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
using Float8 = float __attribute__((vector_size(32)));
using Int8 = std::int32_t __attribute__((vector_size(32)));

namespace opacity_math {
inline std::int32_t Bits(float x) { return std::bit_cast<std::int32_t>(x); }
inline Int4 Bits(Float4 x) { return std::bit_cast<Int4>(x); }
inline float FromBits(std::int32_t i) { return std::bit_cast<float>(i); }
inline Float4 FromBits(Int4 i) { return std::bit_cast<Float4>(i); }
inline std::int32_t ToInt(float x) { return std::int32_t(x); }
inline Int4 ToInt(Float4 x) { return __builtin_convertvector(x, Int4); }
inline Int8 Bits(Float8 x) { return std::bit_cast<Int8>(x); }
inline Float8 FromBits(Int8 i) { return std::bit_cast<Float8>(i); }
inline Int8 ToInt(Float8 x) { return __builtin_convertvector(x, Int8); }
}  // namespace opacity_math

/** 1 − e^(−x) and e^(−x) for x >= 0 (F = float, Float4 or Float8), each to ~1.2e-7 relative:
 * e^(−x) = 2^n·e^f with a Cody-Waite reduction, and 1 − e^(−x) from e^f − 1 without
 * cancellation. Branch-free: the clamp is an integer min on the bits of a non-negative float.
 * x >= 80, +inf included, gives a = 1 and e = e^-80 ≈ 1.8e-35: capped there so that no step
 * underflows to a subnormal number, which vector units handle on a slow microcode path. */
template <typename F>
inline void OpacityTransmittance(F x, F& a, F& e) {
  using namespace opacity_math;
  auto xi = Bits(x);
  const auto cap = decltype(xi){} + Bits(80.0f);
  xi = xi < cap ? xi : cap;
  const F xc = FromBits(xi);
  const F n = (-xc * 1.44269504089f + 12582912.0f) - 12582912.0f;  // round(−x / ln 2)
  const F f = (-xc - n * 0.693359375f) - n * -2.12194440e-4f;      // in [−0.35, 0.35]
  // (e^f − 1)/f on [−ln 2/2, ln 2/2], Chebyshev fit of degree 5 (1.2e-8 relative, below float's
  // rounding; the Taylor series needs degree 6 for the same).
  F p = F{} + 1.3933770e-3f;
  p = p * f + 8.3692521e-3f;
  p = p * f + 4.1666464e-2f;
  p = p * f + 1.6666504e-1f;
  p = p * f + 0.5f;
  p = p * f + 1.0f;
  const F em1 = p * f;  // e^f − 1
  const F scale = FromBits((ToInt(n) + 127) << 23);
  e = scale + scale * em1;
  a = -(scale * em1 + (scale - 1.0f));
}

/** a[i] = 1 − e^(−x[i]) for n values x >= 0 (+inf gives 1), four at a time; `a` may be `x`. */
inline void Opacities(const float* x, std::size_t n, float* a) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    Float4 xi, ai, ei;
    std::memcpy(&xi, x + i, sizeof xi);
    OpacityTransmittance(xi, ai, ei);
    std::memcpy(a + i, &ai, sizeof ai);
  }
  for (float e; i < n; ++i) OpacityTransmittance(x[i], a[i], e);
}

}  // namespace superz

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
