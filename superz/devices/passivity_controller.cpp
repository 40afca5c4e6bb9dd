#include "superz/devices/passivity_controller.h"

#include <algorithm>
#include <cmath>

namespace superz {

namespace {

double NonNegative(double x) { return x > 0 && std::isfinite(x) ? x : 0.0; }

}  // namespace

PassivityController::PassivityController(double max_damping, double position_resolution)
    : max_damping_(NonNegative(max_damping)),
      position_resolution_(NonNegative(position_resolution)) {}

void PassivityController::Reset() {
  energy_ = 0;
  min_energy_ = 0;
  damping_ = 0;
  acted_steps_ = 0;
  capped_steps_ = 0;
  previous_force_.setZero();
}

Eigen::Vector3d PassivityController::Apply(const Eigen::Vector3d& f_W, const Eigen::Vector3d& v_W,
                                           double T, const Eigen::Vector3d* smooth_W) {
  damping_ = 0;
  if (!f_W.allFinite()) return Eigen::Vector3d::Zero();
  if (!v_W.allFinite() || !(T > 0) || !std::isfinite(T)) return f_W;
  const double noise = kNoiseCounts * position_resolution_ / T;  // mm/s
  // Within the noise, the smoother estimate where it is the smaller: at rest it tells a flip from
  // motion, while after a fast move its window still remembers speed the device no longer has.
  const bool noisy = v_W.squaredNorm() <= noise * noise && smooth_W && smooth_W->allFinite() &&
                     smooth_W->squaredNorm() < v_W.squaredNorm();
  const Eigen::Vector3d& v_d = noisy ? *smooth_W : v_W;  // the velocity the damping opposes

  // Observer: the energy the environment took over the tick that just ended.
  energy_ += T * -previous_force_.dot(v_W);
  previous_force_ = f_W;
  min_energy_ = std::min(min_energy_, energy_);
  const double speed_sq = v_d.squaredNorm();
  if (!enabled_ || !(energy_ < 0) || !(speed_sq > kMinSpeed * kMinSpeed)) return f_W;

  // Controller: damping that dissipates the deficit over the coming tick, as far as it may.
  const double wanted = -energy_ / (T * speed_sq);
  damping_ = std::min(wanted, max_damping_);
  if (!(damping_ > 0)) {
    damping_ = 0;
    return f_W;
  }
  if (wanted > max_damping_) ++capped_steps_;
  ++acted_steps_;
  energy_ += damping_ * T * speed_sq;
  return f_W - damping_ * v_d;
}

}  // namespace superz
