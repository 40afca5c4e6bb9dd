#pragma once
// Seeded physiological tremor for the scripted hand: bit-reproducible on any platform.

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace superz {

/** Per axis, the sum of three sinusoids with frequencies drawn in the 8–12 Hz band of
 * physiological tremor and random phases, scaled to an RMS amplitude. The draws use the raw
 * std::mt19937_64 sequence (fixed by the standard), never the library's distributions, so a seed
 * gives the same tremor everywhere. */
class HandTremor {
 public:
  HandTremor(std::uint64_t seed, double rms_mm);

  Eigen::Vector3d position(double t) const;  // mm
  Eigen::Vector3d velocity(double t) const;  // mm/s

 private:
  static constexpr int kComponents = 3;
  double amplitude_ = 0;                                    // mm per sinusoid
  std::array<std::array<double, kComponents>, 3> omega_{};  // rad/s, [axis][component]
  std::array<std::array<double, kComponents>, 3> phase_{};  // rad, [axis][component]
};

}  // namespace superz
