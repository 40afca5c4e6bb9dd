#pragma once
// A recorded device trajectory: timed poses, optional buttons and forces, interpolated at any time.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace superz {

/** One instant of a trajectory: pose of the device end effector D in W. */
struct TrajectorySample {
  double t = 0;                                              // s
  Eigen::Vector3d p_WD = Eigen::Vector3d::Zero();            // mm
  Eigen::Quaterniond R_WD = Eigen::Quaterniond::Identity();  // unit
  std::uint32_t buttons = 0;                                 // bit i: button i pressed
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();             // N, force recorded with the pose
};

/** Samples in strictly increasing time (the readers enforce it). buttons and f_W are either empty
 * or of the same length as t. */
struct Trajectory {
  std::vector<double> t;                 // s (n)
  std::vector<Eigen::Vector3d> p_WD;     // mm (n)
  std::vector<Eigen::Quaterniond> R_WD;  // unit (n)
  std::vector<std::uint32_t> buttons;    // (n) or empty
  std::vector<Eigen::Vector3d> f_W;      // N (n) or empty

  std::size_t size() const { return t.size(); }
  bool empty() const { return t.empty(); }
  bool has_buttons() const { return !buttons.empty(); }
  bool has_force() const { return !f_W.empty(); }
  double start_time() const { return t.empty() ? 0 : t.front(); }
  double end_time() const { return t.empty() ? 0 : t.back(); }
  double duration() const { return end_time() - start_time(); }

  /** Appends the sample at the end (callers keep times increasing); its buttons and force are kept
   * only where with_buttons / with_force (a trajectory has those columns for all or none). */
  void AddSample(const TrajectorySample& sample, bool with_buttons, bool with_force);
  /** The i-th stored sample as it is (no interpolation); i < size(). */
  TrajectorySample StoredSample(std::size_t i) const;

  /** The pose at time t (s), clamped to [start_time, end_time]: exactly the stored sample at a
   * sample's time, else position and force linear and rotation slerp (short arc, unit) between
   * the neighbours; buttons are those of the sample at or before t. O(log n), no allocation.
   * Requires a non-empty trajectory. */
  TrajectorySample SampleAt(double t) const;
};

/** Spherical linear interpolation from a to b by u in [0, 1] along the shorter arc, normalised. */
Eigen::Quaterniond SlerpShortArc(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                 double u);

}  // namespace superz
