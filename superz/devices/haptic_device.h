#pragma once
// The interface every haptic device implements (virtual, replayed, null; real hardware later).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "superz/devices/device_spec.h"
#include "superz/devices/force_safety.h"
#include "superz/devices/velocity_estimator.h"

namespace superz {

/** What a device senses, after its latest tick. Poses are of the end effector D in the world W;
 * the probe frame P is D (tip at the origin, shaft along +z). */
struct DeviceState {
  double time = 0;                                           // s, device clock
  Eigen::Vector3d p_WD = Eigen::Vector3d::Zero();            // mm
  Eigen::Quaterniond R_WD = Eigen::Quaterniond::Identity();  // unit
  Eigen::Vector3d v_WD = Eigen::Vector3d::Zero();            // mm/s, in W
  Eigen::Vector3d w_WD = Eigen::Vector3d::Zero();            // rad/s, in W
  std::uint32_t buttons = 0;                                 // bit i: button i pressed
};

/** A haptic device in a servo loop: read the state, CommandForce(), Step(T), repeat.
 * Every command passes ForceSafety (saturation, hold-off and ramp, velocity trip, thermal gain,
 * slew limit) before it reaches the device; Step never throws and never allocates. A device that
 * senses no velocity gets one from a windowed finite difference of its poses.
 * A pose sensed NaN/Inf is not taken: the last good pose is kept, counters().nan_poses counts it
 * and the next tick outputs zero force (the application's force came from a stale pose). */
class HapticDevice {
 public:
  HapticDevice(const DeviceSpec& spec, const SafetyLimits& limits);
  virtual ~HapticDevice() = default;
  HapticDevice(const HapticDevice&) = delete;
  HapticDevice& operator=(const HapticDevice&) = delete;

  /** Starts the device; forces are zero for the safety's hold-off, then ramp up to full.
   * Throws InputError when the device cannot be opened. */
  void Open();
  void Close();
  bool is_open() const { return open_; }

  /** The force (N) and torque (N·mm) in W to output during the next tick. */
  void CommandForce(const Eigen::Vector3d& f_W,
                    const Eigen::Vector3d& tau_W = Eigen::Vector3d::Zero());
  /** One servo tick of period T (s): outputs the checked command, advances, senses. A closed
   * device or a bad T does nothing. */
  void Step(double T);
  /** The loop's haptic step overran its period: the next Step outputs zero force and torque for
   * its tick, counted in counters().missed_deadlines. A force computed late comes from a pose a
   * period old and would be held too long; zero is the passive choice, and the slew limit brings
   * the force back after it. Ignored while closed. */
  void MissedDeadline();

  const DeviceState& state() const { return state_; }
  double time() const { return state_.time; }
  const Eigen::Vector3d& position() const { return state_.p_WD; }
  const Eigen::Quaterniond& rotation() const { return state_.R_WD; }
  const Eigen::Vector3d& linear_velocity() const { return state_.v_WD; }
  const Eigen::Vector3d& angular_velocity() const { return state_.w_WD; }
  /** Mean velocity over the last tick, (p after − p before) / T, mm/s in W: the velocity that
   * goes with the force held over that tick, as a passivity observer needs it (the windowed
   * linear_velocity() lags and hides energy). Zero after open, a seek or a jump. */
  const Eigen::Vector3d& tick_velocity() const { return tick_velocity_; }
  std::uint32_t buttons() const { return state_.buttons; }
  /** Force (N, W) actually output during the last tick, after the safety checks; always zero for
   * a device whose spec has max_force 0. */
  const Eigen::Vector3d& output_force() const { return output_force_; }
  const DeviceSpec& spec() const { return spec_; }
  const DeviceCounters& counters() const { return counters_; }
  const ForceSafety& safety() const { return safety_; }

 protected:
  /** Opens the hardware (or model) and writes its initial pose into *state. */
  virtual void DoOpen(DeviceState* state) {}
  virtual void DoClose() {}
  /** Advances by T with the checked force f_W and torque tau_W and writes the sensed pose and
   * buttons into *state (time is kept by the caller). Returns true when it also wrote the
   * velocities; false lets the finite difference provide them. Must not throw or allocate. */
  virtual bool DoStep(double T, const Eigen::Vector3d& f_W, const Eigen::Vector3d& tau_W,
                      DeviceState* state, DeviceCounters* counters) = 0;
  /** For devices whose pose jumps (seek): restart the velocity window now. */
  void ResetVelocityWindow();
  /** From DoStep, when the pose it writes jumps (a loop wrapping): the window restarts there. */
  void RestartVelocityWindowAfterStep() { velocity_restart_pending_ = true; }
  DeviceState& mutable_state() { return state_; }

 private:
  DeviceSpec spec_;
  ForceSafety safety_;
  VelocityEstimator velocity_;
  DeviceState state_;
  DeviceCounters counters_;
  Eigen::Vector3d command_force_ = Eigen::Vector3d::Zero();   // N
  Eigen::Vector3d command_torque_ = Eigen::Vector3d::Zero();  // N·mm
  Eigen::Vector3d output_force_ = Eigen::Vector3d::Zero();    // N
  Eigen::Vector3d tick_velocity_ = Eigen::Vector3d::Zero();   // mm/s
  bool open_ = false;
  bool velocity_restart_pending_ = false;
  bool zero_next_tick_ = false;  // a missed deadline or a bad pose: the next tick outputs zero
};

/** A device that is always at the origin with identity rotation, never moves, has no buttons and
 * outputs no force. For scenes that need a device slot but no motion. */
class NullDevice final : public HapticDevice {
 public:
  NullDevice();

 protected:
  bool DoStep(double T, const Eigen::Vector3d& f_W, const Eigen::Vector3d& tau_W,
              DeviceState* state, DeviceCounters* counters) override;
};

}  // namespace superz
