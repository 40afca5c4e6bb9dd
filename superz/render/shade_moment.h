#pragma once
// A segment's colour at any transparency t, from what the cast stores (DESIGN.md §5, exact mode;
// render.color_moment).
//
// At t each sample's opacity becomes 1 − (1 − α)^t, so a segment's shade per unit opacity k(t)
// moves toward its deeper samples as t falls: one stored shade is exact at t = 1 only. With the
// moment the cast also composites the segment at t = 1/2, 1/4 and 1/8 (keep^t by square roots) and
// stores k there, as differences from k(1). k(t) is then the cubic through the four in log2(1/t):
// its weights depend on t alone, so a re-composite pays one small sum per segment, and at t = 1
// they are exactly 0 (the colour as without the moment, bit for bit). Below t = 1/10 the weights
// stay those of 1/10 (the segment's opacity, and so the colour's weight, is small there).
//
// The differences are stored as 16-bit fixed point of step 2^-13 (±4: a scene's shading
// coefficients are each at most 1, so a shade per unit opacity is at most 2), 12 bytes a segment.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace superz {

/** The transparencies at which the cast composites a segment besides t = 1. */
inline constexpr std::array<double, 3> kMomentTransparencies = {0.5, 0.25, 0.125};

/** A segment's shades per unit opacity at kMomentTransparencies minus those at t = 1, diffuse
 * then specular, in fixed point (ShadeMoment::Encode). All zero: the colour as at t = 1. */
struct ShadeMoment {
  static constexpr double kStep = 1.0 / 8192.0;
  std::array<std::int16_t, 3> diffuse{}, specular{};

  /** The nearest step, saturated at ±32767 steps; NaN (a hostile file's) gives 0. */
  static std::int16_t Encode(double difference) {
    const double q = std::nearbyint(difference / kStep);
    if (!(q == q)) return 0;
    return std::int16_t(std::clamp(q, -32767.0, 32767.0));
  }
  static double Decode(std::int16_t q) { return double(q) * kStep; }
  bool operator==(const ShadeMoment&) const = default;
};

/** Weights of the three differences in k(t) = k(1) + Σ w_j·(k(t_j) − k(1)): the Lagrange cubic
 * through L = 0, 1, 2, 3 at L = log2(1/t), L clamped to [0, log2 10]. */
struct MomentWeights {
  std::array<double, 3> w{};
  bool none() const { return w[0] == 0 && w[1] == 0 && w[2] == 0; }
};

inline MomentWeights MomentWeightsAt(double t) {
  if (!(t < 1.0)) return {};
  const double L = std::clamp(-std::log2(std::max(t, 1e-300)), 0.0, std::log2(10.0));
  // ℓ_j(L) = Π_{i≠j} (L − i)/(j − i) over the nodes 0..3; ℓ_0 is 1 − Σ ℓ_j.
  return {{L * (L - 2) * (L - 3) / 2.0, -L * (L - 1) * (L - 3) / 2.0, L * (L - 1) * (L - 2) / 6.0}};
}

/** A shade per unit opacity at the weights `w`: `at_1` plus the weighted stored differences, never
 * negative (the cubic may overshoot a little between its nodes). */
inline double ShadeAt(double at_1, const std::array<std::int16_t, 3>& difference,
                      const MomentWeights& w) {
  const double k = at_1 + w.w[0] * ShadeMoment::Decode(difference[0]) +
                   w.w[1] * ShadeMoment::Decode(difference[1]) +
                   w.w[2] * ShadeMoment::Decode(difference[2]);
  return std::max(0.0, k);
}

}  // namespace superz
