#include "superz/devices/haptic_device.h"

#include <cmath>

namespace superz {
namespace {

bool SensedStateIsFinite(const DeviceState& state, bool with_velocity) {
  if (!state.p_WD.allFinite() || !state.R_WD.coeffs().allFinite()) return false;
  return !with_velocity || (state.v_WD.allFinite() && state.w_WD.allFinite());
}

}  // namespace

HapticDevice::HapticDevice(const DeviceSpec& spec, const SafetyLimits& limits)
    : spec_(spec), safety_(limits) {}

void HapticDevice::Open() {
  if (open_) return;
  safety_.Reset();
  velocity_.Reset();
  command_force_.setZero();
  command_torque_.setZero();
  output_force_.setZero();
  tick_velocity_.setZero();
  zero_next_tick_ = false;
  DoOpen(&state_);
  velocity_.Push(state_.time, state_.p_WD, state_.R_WD);
  open_ = true;
}

void HapticDevice::Close() {
  if (!open_) return;
  DoClose();
  output_force_.setZero();
  open_ = false;
}

void HapticDevice::CommandForce(const Eigen::Vector3d& f_W, const Eigen::Vector3d& tau_W) {
  command_force_ = f_W;
  command_torque_ = tau_W;
}

void HapticDevice::MissedDeadline() {
  if (!open_) return;
  ++counters_.missed_deadlines;
  zero_next_tick_ = true;
}

void HapticDevice::ResetVelocityWindow() {
  velocity_.Reset();
  velocity_.Push(state_.time, state_.p_WD, state_.R_WD);
  tick_velocity_.setZero();
}

void HapticDevice::Step(double T) {
  if (!open_ || !(T > 0) || !std::isfinite(T)) return;
  ++counters_.steps;
  Eigen::Vector3d tau = command_torque_;
  if (zero_next_tick_) {
    zero_next_tick_ = false;
    safety_.ZeroTick(T);
    output_force_.setZero();
    tau.setZero();
  } else {
    output_force_ = safety_.Filter(command_force_, &tau, state_.v_WD, T, &counters_);
  }
  if (!(spec_.max_force > 0)) {
    output_force_.setZero();  // a device without force output (the null device)
    tau.setZero();
  }
  const DeviceState before = state_;
  const bool has_velocity = DoStep(T, output_force_, tau, &state_, &counters_);
  state_.time = before.time + T;
  if (!SensedStateIsFinite(state_, has_velocity)) {
    // Keep the last good pose; the force the application computes from it is stale.
    ++counters_.nan_poses;
    state_.p_WD = before.p_WD;
    state_.R_WD = before.R_WD;
    state_.v_WD = before.v_WD;
    state_.w_WD = before.w_WD;
    tick_velocity_.setZero();
    zero_next_tick_ = true;
    return;
  }
  tick_velocity_ = velocity_restart_pending_ ? Eigen::Vector3d::Zero()
                                             : Eigen::Vector3d((state_.p_WD - before.p_WD) / T);
  if (velocity_restart_pending_) {
    velocity_.Reset();
    velocity_restart_pending_ = false;
  }
  if (!has_velocity) {
    velocity_.Push(state_.time, state_.p_WD, state_.R_WD);
    state_.v_WD = velocity_.linear();
    state_.w_WD = velocity_.angular();
  }
}

NullDevice::NullDevice()
    : HapticDevice(NullPreset().spec, SafetyLimits::FromPreset(NullPreset())) {}

bool NullDevice::DoStep(double, const Eigen::Vector3d&, const Eigen::Vector3d&, DeviceState* state,
                        DeviceCounters*) {
  state->v_WD.setZero();
  state->w_WD.setZero();
  return true;
}

}  // namespace superz
