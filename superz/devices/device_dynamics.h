#pragma once
// The physics of a simulated haptic device: a point mass with physical damping and Coulomb
// friction, motors driven by
// a zero-order hold, saturation, an end stop at the workspace sphere and quantised encoders,
// pulled by a virtual hand (a spring-damper to a target pose).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "superz/devices/device_spec.h"
#include "superz/devices/force_safety.h"

namespace superz {

/** The user's hand holding the device: a spring-damper from the handle to a target. */
struct HandParams {
  double stiffness = 0.5;  // N/mm
  double damping = 0.01;   // N·s/mm, on the velocity relative to the target's
  double max_force = 20;   // N, the most a hand pushes with
};

struct DynamicsParams {
  double mass = 0.045;            // kg
  double damping = 0.004;         // N·s/mm, physical damping b of the mechanism
  double friction = 0;            // N, Coulomb friction f_c of the mechanism (static = sliding)
  double max_force = 0;           // N, motor saturation (0: none)
  double encoder_resolution = 0;  // mm, quantum of sensed positions (0: exact)
  double workspace_radius = 0;    // mm, end stop sphere (0: none)
  Eigen::Vector3d workspace_centre_W = Eigen::Vector3d::Zero();  // mm
  int substeps = 10;  // integration steps within one servo period
  HandParams hand;

  static DynamicsParams FromPreset(const DevicePreset& preset,
                                   const Eigen::Vector3d& workspace_centre_W);
};

/** Integrates m·a = f_motor + f_hand − b·v + f_friction over each servo period T: the motor force
 * is held constant over T (zero-order hold) and each of the substeps integrates the mass-damper
 * exactly with the hand force of the substep's start. Exact integration keeps the mechanism's
 * damping exact, so a wall K rendered at period T behaves as on hardware: passive when
 * b > K·T/2 (Colgate). The friction is isotropic Coulomb friction at the handle, solved
 * implicitly per substep (Kikuuwe et al., "Fixed-step friction simulation", IROS 2005; a Karnopp
 * stick band of width f_c·h/m): it only ever slows the velocity, down to zero but never past it,
 * and holds the mechanism still while the net force is at most f_c, so that the quantised wall
 * stays passive when f_c > K·Δ/2 (Abbott & Okamura). Deterministic, no allocation, no
 * exceptions. */
class DeviceDynamics {
 public:
  explicit DeviceDynamics(const DynamicsParams& params);

  /** Puts the device at rest at p_W with rotation R_W, the hand target there too. */
  void Reset(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& R_W);
  /** Where the hand wants the handle (mm, W), moving at v_W (mm/s); the gimbal is passive, so the
   * rotation follows R_W. Returns false (and keeps the old target) when any value is not finite. */
  bool SetHandTarget(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& R_W,
                     const Eigen::Vector3d& v_W, std::uint32_t buttons);
  /** A released handle feels no hand force. */
  void set_hand_attached(bool attached) { hand_attached_ = attached; }

  /** Advances by T (s) with the motor force f_W (N) held constant; counts end-stop contacts. */
  void Step(double T, const Eigen::Vector3d& f_W, DeviceCounters* counters);

  /** What the encoders read: the position quantised to the encoder resolution. */
  Eigen::Vector3d sensed_position() const;
  const Eigen::Vector3d& position() const { return x_; }  // mm, true
  const Eigen::Vector3d& velocity() const { return v_; }  // mm/s, true
  const Eigen::Quaterniond& rotation() const { return R_; }
  std::uint32_t buttons() const { return buttons_; }
  /** ½ m v², N·mm (mJ). */
  double kinetic_energy() const;
  /** Hand force (N, W) at the end of the last step. */
  const Eigen::Vector3d& hand_force() const { return hand_force_; }
  const DynamicsParams& params() const { return params_; }

 private:
  Eigen::Vector3d HandForce() const;

  DynamicsParams params_;
  double mass_;  // N·s²/mm
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d target_p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d hand_force_ = Eigen::Vector3d::Zero();
  std::uint32_t buttons_ = 0;
  bool hand_attached_ = true;
};

}  // namespace superz
