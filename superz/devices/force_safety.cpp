#include "superz/devices/force_safety.h"

#include <algorithm>
#include <cmath>

namespace superz {
namespace {

// Timers add T every tick, so after n ticks they sit a few rounding steps off n·T: compare with
// this slack (far below any period) so that a hold-off of 20 ms is 20 ticks of 1 ms, not 21.
constexpr double kTimeSlack = 1e-9;  // s

// A ramp this close to its end is at its end (the timer's rounding again).
constexpr double kRampSnap = 1e-9;

// Below this distance from 1 the recovering thermal gain is taken as 1 (no more thermal ticks).
constexpr double kThermalGainSnap = 1e-6;

}  // namespace

Eigen::Vector3d SaturateForce(const Eigen::Vector3d& f, double max_force) {
  double n = f.norm();
  if (!(n > max_force)) return f;
  Eigen::Vector3d direction = f;
  if (!std::isfinite(n)) {
    // Finite components whose squares overflow: rescale first, the direction is what matters.
    direction /= direction.cwiseAbs().maxCoeff();
    n = direction.norm();
  }
  // One scaling lands within a rounding step or two of max_force, on either side: aim a few
  // representable values lower until the norm is not above it.
  const Eigen::Vector3d unit = direction / n;  // exact along an axis, so is the result
  double aim = max_force;
  Eigen::Vector3d out = unit * aim;
  for (int i = 0; i < 8 && out.norm() > max_force; ++i) {
    aim = std::nextafter(aim, 0.0);
    out = unit * aim;
  }
  if (out.norm() > max_force) out *= 1 - 1e-12;  // never reached in practice; keeps the promise
  return out;
}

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
  limits.engage_hold_off = 0;
  limits.ramp_time = 0;
  return limits;
}

void ForceSafety::Reset() {
  since_hold_off_ = 0;
  tripped_ = false;
  mean_square_command_ = 0;
  thermal_gain_ = 1;
  last_output_.setZero();
}

bool ForceSafety::engaged() const {
  return since_hold_off_ + kTimeSlack >= limits_.engage_hold_off;
}

double ForceSafety::ramp_gain() const {
  if (!engaged()) return 0;
  if (!(limits_.ramp_time > 0)) return 1;
  const double ramp = (since_hold_off_ - limits_.engage_hold_off) / limits_.ramp_time;
  return ramp > 1 - kRampSnap ? 1.0 : std::max(0.0, ramp);
}

void ForceSafety::Trip(Eigen::Vector3d* tau_W) {
  since_hold_off_ = 0;
  tripped_ = true;
  tau_W->setZero();
}

Eigen::Vector3d ForceSafety::Finish(const Eigen::Vector3d& out, const Eigen::Vector3d& pre_thermal,
                                    double T) {
  last_output_ = out;
  since_hold_off_ += T;
  const double limit = limits_.max_continuous_force;
  if (limit > 0 && limits_.thermal_time_constant > 0) {
    // The heat follows the command the thermal gain acts on, not its own output: an open loop
    // that settles at limit / RMS without undershoot (a loop through the output overshoots).
    const double a = std::min(1.0, T / limits_.thermal_time_constant);
    mean_square_command_ += a * (pre_thermal.squaredNorm() - mean_square_command_);
    const double target =
        mean_square_command_ > limit * limit ? limit / std::sqrt(mean_square_command_) : 1.0;
    const double tau = limits_.thermal_gain_time_constant;
    const double b = tau > 0 ? std::min(1.0, T / tau) : 1.0;
    thermal_gain_ += b * (target - thermal_gain_);
    if (target == 1.0 && 1.0 - thermal_gain_ < kThermalGainSnap) thermal_gain_ = 1.0;
  }
  return out;
}

void ForceSafety::ZeroTick(double T) {
  if (!(T > 0) || !std::isfinite(T)) return;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  Finish(zero, zero, T);
}

Eigen::Vector3d ForceSafety::Filter(const Eigen::Vector3d& f_W, Eigen::Vector3d* tau_W,
                                    const Eigen::Vector3d& v_W, double T,
                                    DeviceCounters* counters) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  if (!f_W.allFinite() || !tau_W->allFinite()) {
    // Nothing to render this tick; the slew limit brings the force back from zero after it.
    ++counters->nan_commands;
    tau_W->setZero();
    return Finish(zero, zero, T);
  }
  Eigen::Vector3d f = f_W;
  if (limits_.max_force > 0 && !(f.norm() <= limits_.max_force)) {
    ++counters->saturated;
    f = SaturateForce(f, limits_.max_force);
  }
  const double torque = tau_W->norm();
  if (!(torque <= limits_.max_torque)) {
    *tau_W = limits_.max_torque > 0 ? SaturateForce(*tau_W, limits_.max_torque) : zero;
  }

  if (!engaged()) {
    // As device APIs do on enable: no force for a while, whatever the application commands.
    ++counters->held_off;
    tau_W->setZero();
    return Finish(zero, zero, T);
  }
  if (tripped_) {
    ++counters->reengagements;
    tripped_ = false;
  }
  if (limits_.max_velocity > 0 && v_W.norm() > limits_.max_velocity && f.squaredNorm() > 0) {
    ++counters->velocity_trips;
    Trip(tau_W);
    return Finish(zero, zero, T);
  }

  const Eigen::Vector3d ramped = ramp_gain() * f;
  Eigen::Vector3d out = thermal_gain_ * ramped;
  if (thermal_gain_ < 1 && out.squaredNorm() > 0) ++counters->thermal_limited;
  if (limits_.max_force_step > 0) {
    const Eigen::Vector3d change = out - last_output_;
    const double step = change.norm();
    if (step > limits_.max_force_step) {
      ++counters->slew_limited;
      out = last_output_ + change * (limits_.max_force_step / step);
    }
  }
  // Only a rounding guard: the ramp, the thermal gain and the slew stay inside the ball.
  if (limits_.max_force > 0) out = SaturateForce(out, limits_.max_force);
  return Finish(out, ramped, T);
}

}  // namespace superz
