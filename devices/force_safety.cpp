#include "devices/force_safety.h"

#include <algorithm>
#include <cmath>

namespace superz {

SafetyLimits SafetyLimits::FromPreset(const DevicePreset& preset) {
  SafetyLimits limits;
  limits.max_force = preset.spec.max_force;
  limits.max_continuous_force = preset.spec.max_continuous_force;
  limits.max_torque = preset.spec.max_torque;
  limits.max_force_step = preset.max_force_step;
  limits.max_velocity = preset.max_velocity;
  return limits;
}

SafetyLimits SafetyLimits::None() {
  SafetyLimits limits;
  limits.max_torque = 1e300;
  limits.engage_threshold = 1e300;
  limits.ramp_time = 0;
  return limits;
}

void ForceSafety::Reset() {
  engaged_ = false;
  ramp_elapsed_ = 0;
  mean_square_force_ = 0;
  last_command_.setZero();
}

double ForceSafety::ramp_gain() const {
  if (!engaged_) return 0;
  if (limits_.ramp_time <= 0) return 1;
  return std::min(1.0, ramp_elapsed_ / limits_.ramp_time);
}

void ForceSafety::Trip(Eigen::Vector3d* tau_W) {
  engaged_ = false;
  ramp_elapsed_ = 0;
  last_command_.setZero();
  tau_W->setZero();
}

Eigen::Vector3d ForceSafety::Filter(const Eigen::Vector3d& f_W, Eigen::Vector3d* tau_W,
                                    const Eigen::Vector3d& v_W, double T,
                                    DeviceCounters* counters) {
  return Thermal(Check(f_W, tau_W, v_W, T, counters), T, counters);
}

Eigen::Vector3d ForceSafety::Check(const Eigen::Vector3d& f_W, Eigen::Vector3d* tau_W,
                                   const Eigen::Vector3d& v_W, double T, DeviceCounters* counters) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  if (!f_W.allFinite() || !tau_W->allFinite()) {
    ++counters->nan_commands;
    Trip(tau_W);
    return zero;
  }
  Eigen::Vector3d f = f_W;
  const double magnitude = f.norm();
  if (limits_.max_force > 0 && magnitude > limits_.max_force) {
    if (!limits_.clamp_max_force) {
      ++counters->exceeded_max_force;
      Trip(tau_W);
      return zero;
    }
    ++counters->clamped_force;
    f *= limits_.max_force / magnitude;
  }
  const double torque = tau_W->norm();
  if (torque > limits_.max_torque) {
    *tau_W =
        limits_.max_torque > 0 ? Eigen::Vector3d(*tau_W * (limits_.max_torque / torque)) : zero;
  }

  if (!engaged_) {
    // As device APIs do on enable: wait until the application's force is small, then ramp.
    if (f.norm() >= limits_.engage_threshold) {
      ++counters->waiting_to_engage;
      tau_W->setZero();
      return zero;
    }
    engaged_ = true;
    ramp_elapsed_ = 0;
    last_command_ = f;
  }
  if (limits_.max_velocity > 0 && v_W.norm() > limits_.max_velocity && f.squaredNorm() > 0) {
    ++counters->exceeded_max_velocity;
    Trip(tau_W);
    return zero;
  }
  if (limits_.max_force_step > 0 && (f - last_command_).norm() > limits_.max_force_step) {
    ++counters->exceeded_force_impulse;
    Trip(tau_W);
    return zero;
  }
  last_command_ = f;

  const Eigen::Vector3d out = ramp_gain() * f;
  ramp_elapsed_ += T;
  return out;
}

Eigen::Vector3d ForceSafety::Thermal(Eigen::Vector3d out, double T, DeviceCounters* counters) {
  if (!(limits_.max_continuous_force > 0) || !(limits_.thermal_time_constant > 0)) return out;
  // Running mean square with weight a per tick; zero outputs (refusals too) let it cool.
  const double a = std::min(1.0, T / limits_.thermal_time_constant);
  const double limit_sq = limits_.max_continuous_force * limits_.max_continuous_force;
  if (mean_square_force_ + a * (out.squaredNorm() - mean_square_force_) > limit_sq) {
    ++counters->thermal_limited;
    // Scale so that the running mean square stays at the limit.
    const double allowed_sq = std::max(0.0, (limit_sq - (1 - a) * mean_square_force_) / a);
    out *= std::sqrt(allowed_sq / out.squaredNorm());
  }
  mean_square_force_ += a * (out.squaredNorm() - mean_square_force_);
  return out;
}

}  // namespace superz
