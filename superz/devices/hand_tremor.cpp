#include "superz/devices/hand_tremor.h"

#include <cmath>
#include <numbers>
#include <random>

namespace superz {

HandTremor::HandTremor(std::uint64_t seed, double rms_mm) {
  std::mt19937_64 engine(seed);
  // Uniform in [0, 1) from the top 53 bits.
  auto uniform = [&engine] { return double(engine() >> 11) * 0x1.0p-53; };
  constexpr double kTwoPi = 2 * std::numbers::pi;
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < kComponents; ++k) {
      omega_[axis][k] = kTwoPi * (8.0 + 4.0 * uniform());
      phase_[axis][k] = kTwoPi * uniform();
    }
  }
  // Each sinusoid has mean square a²/2; three of them give rms² = 3a²/2.
  amplitude_ = rms_mm * std::sqrt(2.0 / kComponents);
}

Eigen::Vector3d HandTremor::position(double t) const {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  if (amplitude_ == 0) return p;
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < kComponents; ++k) {
      p[axis] += amplitude_ * std::sin(omega_[axis][k] * t + phase_[axis][k]);
    }
  }
  return p;
}

Eigen::Vector3d HandTremor::velocity(double t) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (amplitude_ == 0) return v;
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < kComponents; ++k) {
      v[axis] += amplitude_ * omega_[axis][k] * std::cos(omega_[axis][k] * t + phase_[axis][k]);
    }
  }
  return v;
}

}  // namespace superz
