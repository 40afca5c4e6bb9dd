#include "superz/devices/velocity_estimator.h"

#include <algorithm>

namespace superz {

VelocityEstimator::VelocityEstimator(int window) : window_(std::clamp(window, 1, kMaxWindow)) {}

void VelocityEstimator::Reset() {
  count_ = 0;
  head_ = 0;
  linear_.setZero();
  angular_.setZero();
}

void VelocityEstimator::Push(double t, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& R_W) {
  const int size = window_ + 1;
  if (count_ > 0 && !(t > samples_[head_].t)) return;
  head_ = count_ == 0 ? 0 : (head_ + 1) % size;
  samples_[head_] = Sample{t, p_W, R_W};
  count_ = std::min(count_ + 1, size);
  if (count_ < 2) {
    linear_.setZero();
    angular_.setZero();
    return;
  }
  const Sample& oldest = samples_[(head_ + size - (count_ - 1)) % size];
  const Sample& newest = samples_[head_];
  const double dt = newest.t - oldest.t;
  linear_ = (newest.p - oldest.p) / dt;
  // R_new = dR · R_old with dR expressed in W; take its short-arc angle-axis.
  Eigen::Quaterniond dR = newest.R * oldest.R.conjugate();
  if (dR.w() < 0) dR.coeffs() = -dR.coeffs();
  const Eigen::AngleAxisd angle_axis(dR.normalized());
  angular_ = angle_axis.axis() * (angle_axis.angle() / dt);
}

}  // namespace superz
