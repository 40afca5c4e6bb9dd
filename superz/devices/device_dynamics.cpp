#include "superz/devices/device_dynamics.h"

#include <algorithm>
#include <cmath>

namespace superz {

DynamicsParams DynamicsParams::FromPreset(const DevicePreset& preset,
                                          const Eigen::Vector3d& workspace_centre_W) {
  DynamicsParams params;
  params.mass = preset.mass;
  params.damping = preset.spec.physical_damping;
  params.friction = preset.spec.physical_friction;
  params.max_force = preset.spec.max_force;
  params.encoder_resolution = preset.spec.position_resolution;
  params.workspace_radius = preset.spec.workspace_radius;
  params.workspace_centre_W = workspace_centre_W;
  return params;
}

DeviceDynamics::DeviceDynamics(const DynamicsParams& params)
    : params_(params), mass_(std::max(params.mass, 1e-9) * kKilogram) {
  params_.substeps = std::max(1, params_.substeps);
  params_.damping = std::max(0.0, params_.damping);
  params_.friction = std::max(0.0, params_.friction);
  Reset(params_.workspace_centre_W, Eigen::Quaterniond::Identity());
}

void DeviceDynamics::Reset(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& R_W) {
  x_ = p_W;
  v_.setZero();
  R_ = R_W;
  target_p_ = p_W;
  target_v_.setZero();
  hand_force_.setZero();
}

bool DeviceDynamics::SetHandTarget(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& R_W,
                                   const Eigen::Vector3d& v_W, std::uint32_t buttons) {
  if (!p_W.allFinite() || !R_W.coeffs().allFinite() || !v_W.allFinite() ||
      !(R_W.squaredNorm() > 0)) {
    return false;
  }
  target_p_ = p_W;
  target_v_ = v_W;
  R_ = R_W.normalized();
  buttons_ = buttons;
  return true;
}

Eigen::Vector3d DeviceDynamics::HandForce() const {
  if (!hand_attached_) return Eigen::Vector3d::Zero();
  const HandParams& hand = params_.hand;
  Eigen::Vector3d f = hand.stiffness * (target_p_ - x_) + hand.damping * (target_v_ - v_);
  const double magnitude = f.norm();
  if (hand.max_force > 0 && magnitude > hand.max_force) f *= hand.max_force / magnitude;
  return f;
}

void DeviceDynamics::Step(double T, const Eigen::Vector3d& f_W, DeviceCounters* counters) {
  Eigen::Vector3d motor = f_W.allFinite() ? f_W : Eigen::Vector3d::Zero();
  const double magnitude = motor.norm();
  if (params_.max_force > 0 && magnitude > params_.max_force) {
    motor *= params_.max_force / magnitude;  // amplifier saturation
  }
  const double h = T / params_.substeps;
  const double b = params_.damping;
  // Exact solution of m·dv/dt = F − b·v over h with F constant: decay e = exp(−b·h/m), and
  // v(h) = v_free + gain·F_friction, x(h) = x_free + reach·F_friction, linear in the friction.
  const double rate = b / mass_;
  const double decay = std::exp(-rate * h);
  const double travel = rate > 0 ? -std::expm1(-rate * h) / rate : h;  // ∫ e^{−rate·s} ds
  const double gain = travel / mass_;
  const double reach = b > 0 ? (h - travel) / b : 0.5 * h * h / mass_;
  const double stop = travel - decay * reach / gain;  // x(h) − x(0) per v(0) when it sticks
  const double f_c = params_.friction;
  bool hit = false;
  for (int s = 0; s < params_.substeps; ++s) {
    const Eigen::Vector3d force = motor + HandForce();
    const Eigen::Vector3d x0 = x_, v0 = v_;
    if (b > 0) {
      const Eigen::Vector3d v_terminal = force / b;
      x_ += v_terminal * h + (v_ - v_terminal) * travel;
      v_ = v_terminal + (v_ - v_terminal) * decay;
    } else {
      const Eigen::Vector3d a = force / mass_;
      x_ += v_ * h + 0.5 * h * h * a;
      v_ += a * h;
    }
    const double speed = v_.norm();
    if (f_c > 0 && speed > 0) {
      // Implicit Coulomb friction against the frictionless velocity: where a friction up to f_c
      // stops the mechanism within the substep it sticks (it takes the net force, so a mechanism
      // at rest under |F| ≤ f_c stays exactly where it is); beyond, it slides against f_c. It
      // never reverses the velocity.
      if (speed <= gain * f_c) {
        x_ = x0 + stop * v0;
        v_.setZero();
      } else {
        const Eigen::Vector3d f = -f_c / speed * v_;
        x_ += reach * f;
        v_ += gain * f;
      }
    }
    if (params_.workspace_radius > 0) {
      // End stop: an inelastic sphere, the outward velocity is lost.
      const Eigen::Vector3d r = x_ - params_.workspace_centre_W;
      const double distance = r.norm();
      if (distance > params_.workspace_radius) {
        const Eigen::Vector3d n = r / distance;
        x_ = params_.workspace_centre_W + params_.workspace_radius * n;
        v_ -= std::max(0.0, v_.dot(n)) * n;
        hit = true;
      }
    }
  }
  hand_force_ = HandForce();
  if (hit) ++counters->workspace_contacts;
}

Eigen::Vector3d DeviceDynamics::sensed_position() const {
  const double q = params_.encoder_resolution;
  if (!(q > 0)) return x_;
  const Eigen::Vector3d& c = params_.workspace_centre_W;
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = c[i] + std::round((x_[i] - c[i]) / q) * q;
  return p;
}

double DeviceDynamics::kinetic_energy() const { return 0.5 * mass_ * v_.squaredNorm(); }

}  // namespace superz
