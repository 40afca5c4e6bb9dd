#pragma once
// Hannaford & Ryu's time-domain passivity observer and controller for an impedance-type haptic
// display (DESIGN.md §7): it watches the energy the virtual environment exchanges with the
// device and, when the environment has given out more than it took, adds just enough damping to
// take it back, capped at what the device can render.

#include <Eigen/Core>
#include <cstdint>

namespace superz {

/** The observer integrates the energy flowing into the virtual environment,
 *   E_n = E_{n−1} + T·(−f_n · v_n)   (N·mm),
 * f_n the environment's force (N, W) held over tick n by the zero-order hold and v_n the device's
 * mean velocity over that tick (mm/s): a passive environment keeps E >= 0. Because v_n is known
 * only once tick n is over, each Apply pairs the velocity it is given with the force of the
 * previous call; pairing it with the new force instead would hide the energy the zero-order hold
 * generates (a sampled spring would look passive while it rings up).
 * When E < 0 the controller adds a damping α = −E / (T·|v|²) (force −α·v, N·s/mm), capped at
 * max_damping, and credits the energy it will dissipate, α·T·|v|², back to E. Below
 * kMinSpeed no damping is added (no division blow-up; E stays negative until the device moves).
 * Positions come in steps of the encoders' resolution q: a device at rest whose position flips
 * by a count shows a tick velocity of q/T that no motion made (10 mm/s on an omega.3), and a
 * sampled wall's energy creeps down by k·q² a flip. Damping that velocity would turn encoder
 * counts into force pulses of α·q/T (0.3 N on an omega.3). So the damping opposes the tick
 * velocity only when it is more than kNoiseCounts counts a tick (flips in all three axes at once
 * make √3), and below that a smoother estimate where it is the smaller (the device's windowed
 * velocity, about q/(8T) at rest; after a fast move it lags, and the tick velocity is taken). The
 * observer always keeps the tick velocity, which alone pairs exactly with the held force. No
 * allocation, no exceptions; never returns NaN for finite inputs. */
class PassivityController {
 public:
  /** Below this speed (mm/s) the controller does not act. */
  static constexpr double kMinSpeed = 1e-6;
  /** Tick velocities up to this many encoder counts a tick may be quantisation alone. */
  static constexpr double kNoiseCounts = 2.0;

  /** max_damping: N·s/mm, the device's max_virtual_damping; position_resolution: mm, its
   * encoders' step (DeviceSpec; 0: exact). Negative or NaN is taken as 0. */
  explicit PassivityController(double max_damping, double position_resolution = 0);

  /** One servo tick of period T (s): f_W is the environment's force (N, W) for the coming tick,
   * v_W the device's mean velocity (mm/s, W) over the tick that just ended, during which the
   * previous call's f_W was held (HapticDevice::tick_velocity()); smooth_W a smoother estimate
   * (HapticDevice::linear_velocity(); default v_W) that the damping opposes where v_W is within
   * encoder noise. Returns the force to command: f_W, or f_W minus the damping force when the
   * observed energy is negative and the controller is enabled.
   * A non-finite input or T changes nothing and returns f_W when finite, else zero. */
  Eigen::Vector3d Apply(const Eigen::Vector3d& f_W, const Eigen::Vector3d& v_W, double T,
                        const Eigen::Vector3d* smooth_W = nullptr);

  /** Back to the state after construction (energy zero, no history); keeps enabled(). */
  void Reset();
  /** Off: observes only (energy() is then the observer's raw energy). */
  void set_enabled(bool enabled) { enabled_ = enabled; }
  bool enabled() const { return enabled_; }

  /** N·mm, the observer's energy after this tick's correction. */
  double energy() const { return energy_; }
  /** N·mm, the lowest energy the observer saw over the run, before the corrections of its tick. */
  double min_energy() const { return min_energy_; }
  /** N·s/mm, the damping added by the last tick (0 when it did not act). */
  double damping() const { return damping_; }
  /** Ticks in which the controller added damping. */
  std::uint64_t acted_steps() const { return acted_steps_; }
  /** Ticks in which the damping it wanted was above max_damping (it then added max_damping). */
  std::uint64_t capped_steps() const { return capped_steps_; }
  double max_damping() const { return max_damping_; }

 private:
  double max_damping_;          // N·s/mm
  double position_resolution_;  // mm
  bool enabled_ = true;
  double energy_ = 0;      // N·mm
  double min_energy_ = 0;  // N·mm
  double damping_ = 0;     // N·s/mm
  std::uint64_t acted_steps_ = 0;
  std::uint64_t capped_steps_ = 0;
  Eigen::Vector3d previous_force_ = Eigen::Vector3d::Zero();  // N, environment force held now
};

}  // namespace superz
