#pragma once
// The force checks that real device APIs apply (OpenHaptics' max force, force impulse and velocity
// errors, force ramping on enable), done the same way for every superz device.

#include <Eigen/Core>
#include <cstdint>

#include "devices/device_spec.h"

namespace superz {

/** Events of a device's servo ticks. The tick never throws: it counts and goes on. */
struct DeviceCounters {
  std::uint64_t steps = 0;                   // servo ticks taken while open
  std::uint64_t nan_commands = 0;            // NaN or Inf force/torque commanded (zeroed)
  std::uint64_t exceeded_max_force = 0;      // |f| above max_force, refused (zeroed)
  std::uint64_t exceeded_force_impulse = 0;  // force jump above max_force_step, refused
  std::uint64_t exceeded_max_velocity = 0;   // force while moving above max_velocity, refused
  std::uint64_t clamped_force = 0;           // |f| above max_force, scaled (clamp mode)
  std::uint64_t thermal_limited = 0;         // ticks scaled down to the continuous force
  std::uint64_t waiting_to_engage = 0;       // ticks with force held at zero before engaging
  std::uint64_t workspace_contacts = 0;      // ticks in which the mechanism hit its end stop
  std::uint64_t bad_targets = 0;             // NaN/Inf hand targets ignored (virtual devices)

  /** Refusals: the counters that mean the application commanded something unsafe. */
  std::uint64_t errors() const {
    return nan_commands + exceeded_max_force + exceeded_force_impulse + exceeded_max_velocity;
  }
};

struct SafetyLimits {
  double max_force = 0;              // N; above it a command is refused (0: no limit)
  bool clamp_max_force = false;      // true: scale down to max_force instead of refusing
  double max_continuous_force = 0;   // N; the force's running RMS is held below it (0: none)
  double thermal_time_constant = 5;  // s, window of that running RMS
  double max_torque = 0;             // N·mm; torque is scaled to it (0: no torque output)
  double max_force_step = 0;         // N, largest change between ticks (0: no limit)
  double max_velocity = 0;           // mm/s, forces refused above it (0: no limit)
  double engage_threshold = 0.1;     // N, forces engage once the command falls below it
  double ramp_time = 0.1;            // s, then ramp linearly from 0 to full over this time

  static SafetyLimits FromPreset(const DevicePreset& preset);
  /** No checks at all (tests of the raw dynamics). */
  static SafetyLimits None();
};

/** Filters commanded forces tick by tick. Any refusal zeroes the output and disengages: forces
 * come back only after the command falls below engage_threshold, then ramp up over ramp_time.
 * No allocation, no exceptions. */
class ForceSafety {
 public:
  explicit ForceSafety(const SafetyLimits& limits = SafetyLimits::None()) : limits_(limits) {}

  /** Returns the force (N, W) to output over the next tick of period T (s), given the command
   * f_W (N) and torque tau_W (N·mm, written back scaled or zeroed) and the device's current
   * velocity v_W (mm/s). */
  Eigen::Vector3d Filter(const Eigen::Vector3d& f_W, Eigen::Vector3d* tau_W,
                         const Eigen::Vector3d& v_W, double T, DeviceCounters* counters);

  /** Back to the state after construction: disengaged, no thermal history. */
  void Reset();

  bool engaged() const { return engaged_; }
  /** Current ramp gain in [0, 1]. */
  double ramp_gain() const;
  const SafetyLimits& limits() const { return limits_; }

 private:
  // The checks and the ramp; then the thermal limit on what they let through.
  Eigen::Vector3d Check(const Eigen::Vector3d& f_W, Eigen::Vector3d* tau_W,
                        const Eigen::Vector3d& v_W, double T, DeviceCounters* counters);
  Eigen::Vector3d Thermal(Eigen::Vector3d out, double T, DeviceCounters* counters);
  void Trip(Eigen::Vector3d* tau_W);

  SafetyLimits limits_;
  bool engaged_ = false;
  double ramp_elapsed_ = 0;                                 // s since engaging
  double mean_square_force_ = 0;                            // N², running mean of |output|²
  Eigen::Vector3d last_command_ = Eigen::Vector3d::Zero();  // N, previous accepted command
};

}  // namespace superz
