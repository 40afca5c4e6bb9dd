#pragma once
// Velocity of a device that reports only its pose: a finite difference over a sliding window.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace superz {

/** Windowed finite difference: v = (p_k − p_{k−n}) / (t_k − t_{k−n}) over the last n + 1 samples
 * (fewer right after a reset), and likewise the angular velocity from the rotation between the
 * window's ends. A wider window trades lag for less encoder-quantisation noise. No allocation. */
class VelocityEstimator {
 public:
  static constexpr int kMaxWindow = 63;

  /** window n: the difference spans n sample intervals, 1 <= n <= kMaxWindow. */
  explicit VelocityEstimator(int window = 8);

  void Reset();
  /** A new sample at time t (s, increasing), position p_W (mm), rotation R_W. Samples whose time
   * does not increase are ignored. */
  void Push(double t, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& R_W);

  Eigen::Vector3d linear() const { return linear_; }    // mm/s in W
  Eigen::Vector3d angular() const { return angular_; }  // rad/s in W
  int window() const { return window_; }

 private:
  struct Sample {
    double t = 0;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Quaterniond R = Eigen::Quaterniond::Identity();
  };
  int window_;
  int count_ = 0;  // samples held, <= window_ + 1
  int head_ = 0;   // index of the newest sample
  std::array<Sample, kMaxWindow + 1> samples_;
  Eigen::Vector3d linear_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_ = Eigen::Vector3d::Zero();
};

}  // namespace superz
