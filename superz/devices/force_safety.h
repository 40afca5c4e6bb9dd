#pragma once
// The force checks that real device APIs apply (OpenHaptics' max force, force impulse and velocity
// errors, force ramping on enable), done the same way for every superz device, and done so that
// rendering goes on: a saturated or abrupt command is shaped, never refused (DESIGN.md §7).

#include <Eigen/Core>
#include <cstdint>

#include "superz/devices/device_spec.h"

namespace superz {

/** Events of a device's servo ticks. The tick never throws: it counts and goes on. */
struct DeviceCounters {
  std::uint64_t steps = 0;               // servo ticks taken while open
  std::uint64_t nan_commands = 0;        // NaN/Inf force or torque commanded: zero for that tick
  std::uint64_t nan_poses = 0;           // NaN/Inf pose sensed: last good pose kept, next tick zero
  std::uint64_t velocity_trips = 0;      // force while moving above max_velocity: zero, hold-off
  std::uint64_t missed_deadlines = 0;    // haptic steps that overran their period: a zero tick
  std::uint64_t saturated = 0;           // ticks whose |f| was scaled down to max_force
  std::uint64_t slew_limited = 0;        // ticks whose change was limited to max_force_step
  std::uint64_t thermal_limited = 0;     // ticks scaled down by the thermal gain
  std::uint64_t held_off = 0;            // ticks held at zero in a hold-off (after open or a trip)
  std::uint64_t reengagements = 0;       // hold-offs after a trip that ended, forces ramping back
  std::uint64_t workspace_contacts = 0;  // ticks in which the mechanism hit its end stop
  std::uint64_t bad_targets = 0;         // NaN/Inf hand targets ignored (virtual devices)

  /** What really went wrong (the application or the loop failed), not the shaping of a valid
   * command: saturation, slew, thermal limit and hold-offs are not errors. */
  std::uint64_t errors() const {
    return nan_commands + nan_poses + velocity_trips + missed_deadlines;
  }

  /** Calls f(name, value) for every counter, in declaration order, names as the fields': for
   * writers that list them all (summary.json) without a hand-written list. */
  template <class F>
  void ForEach(F&& f) const {
    f("steps", steps);
    f("nan_commands", nan_commands);
    f("nan_poses", nan_poses);
    f("velocity_trips", velocity_trips);
    f("missed_deadlines", missed_deadlines);
    f("saturated", saturated);
    f("slew_limited", slew_limited);
    f("thermal_limited", thermal_limited);
    f("held_off", held_off);
    f("reengagements", reengagements);
    f("workspace_contacts", workspace_contacts);
    f("bad_targets", bad_targets);
  }
};

struct SafetyLimits {
  double max_force = 0;                     // N; commands are saturated to it (0: no limit)
  double max_continuous_force = 0;          // N; the thermal gain holds the RMS to it (0: none)
  double thermal_time_constant = 5;         // s, window of the running mean square
  double thermal_gain_time_constant = 0.5;  // s, how fast the thermal gain moves
  double max_torque = 0;                    // N·mm; torque is scaled to it (0: no torque output)
  double max_force_step = 0;                // N, largest output change between ticks (0: none)
  double max_velocity = 0;                  // mm/s, a force above it trips (0: no limit)
  double engage_hold_off = 0.02;            // s of zero force after open and after a trip
  double ramp_time = 0.1;                   // s, then a linear ramp from 0 to full force

  static SafetyLimits FromPreset(const DevicePreset& preset);
  /** No checks at all (tests of the raw dynamics): full force from the first tick. */
  static SafetyLimits None();
};

/** Shapes commanded forces tick by tick, in this order:
 *  - a NaN/Inf force or torque gives zero for that tick (counted; no trip);
 *  - |f| above max_force is scaled to max_force, its norm never above it (counted, no error);
 *  - after open and after a trip, zero for engage_hold_off, then a linear ramp over ramp_time;
 *  - a force while the device moves faster than max_velocity trips: zero, then the hold-off;
 *  - a smooth thermal gain (see thermal_gain());
 *  - the change from the previous output is limited to max_force_step (a slew limit).
 * No allocation, no exceptions. */
class ForceSafety {
 public:
  explicit ForceSafety(const SafetyLimits& limits = SafetyLimits::None()) : limits_(limits) {}

  /** Returns the force (N, W) to output over the next tick of period T (s), given the command
   * f_W (N) and torque tau_W (N·mm, written back scaled or zeroed) and the device's current
   * velocity v_W (mm/s). */
  Eigen::Vector3d Filter(const Eigen::Vector3d& f_W, Eigen::Vector3d* tau_W,
                         const Eigen::Vector3d& v_W, double T, DeviceCounters* counters);
  /** A tick of period T (s) whose output is forced to zero from outside (a missed deadline, a bad
   * pose): the timers, the thermal state and the slew limit advance as for a zero output. */
  void ZeroTick(double T);

  /** Back to the state after construction: holding off, no thermal history. */
  void Reset();

  /** True once the current hold-off has ended (the ramp may still be rising). */
  bool engaged() const;
  /** Current ramp gain in [0, 1]: 0 in a hold-off. */
  double ramp_gain() const;
  /** Current thermal gain in (0, 1]. It falls only while the running mean square of the command
   * (saturated and ramped, before this gain; time constant thermal_time_constant) is above
   * max_continuous_force², toward max_continuous_force / RMS, by a first-order approach of time
   * constant thermal_gain_time_constant, so it moves at most T / that constant a tick; below the
   * limit it recovers toward 1 the same way. */
  double thermal_gain() const { return thermal_gain_; }
  /** The force output by the last tick (N, W). */
  const Eigen::Vector3d& last_output() const { return last_output_; }
  const SafetyLimits& limits() const { return limits_; }

 private:
  // Ends a tick whose output is out: thermal state, slew memory and timers advance.
  Eigen::Vector3d Finish(const Eigen::Vector3d& out, const Eigen::Vector3d& pre_thermal, double T);
  void Trip(Eigen::Vector3d* tau_W);

  SafetyLimits limits_;
  double since_hold_off_ = 0;       // s since the current hold-off began (open or trip)
  bool tripped_ = false;            // the current hold-off follows a trip
  double mean_square_command_ = 0;  // N², running mean of |command before the thermal gain|²
  double thermal_gain_ = 1;
  Eigen::Vector3d last_output_ = Eigen::Vector3d::Zero();  // N, previous tick's output
};

/** f scaled along itself so that its norm is at most max_force (N, > 0), and equal to it up to a
 * few rounding steps when f is longer; f unchanged when it is not. f must be finite. */
Eigen::Vector3d SaturateForce(const Eigen::Vector3d& f, double max_force);

}  // namespace superz
