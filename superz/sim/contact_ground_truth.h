#pragma once
// The contact ground truth of a scene (DESIGN.md §7), off the haptic clock: for each material the
// signed distance and outward normal of its true surface near a point, by a search in 3-D. A
// phantom's material has its analytic signed distance; a label material of a file volume has the
// 0.5-isosurface of its trilinearly interpolated occupancy (its label indicator). A
// transfer-function material has no solid to measure against and gets no answer.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "superz/geometry/surface_distance.h"
#include "superz/geometry/volume.h"
#include "superz/sim/list_contact.h"
#include "superz/sim/percentiles.h"

namespace superz {

struct SceneModel;

/** How far a list query is from the ground truth at one point. */
struct ContactError {
  bool valid = false;           // both answered, for the same material
  double true_distance = 0;     // mm, < 0 inside
  double depth_error = 0;       // mm, list distance minus true distance
  double normal_error_deg = 0;  // angle between the list's normal and the true one
};

class ContactGroundTruth {
 public:
  /** Keeps the scene's signed distances and occupancies (shared, not copied). */
  explicit ContactGroundTruth(const SceneModel& scene);

  /** Whether material m has a ground truth. */
  bool has(int m) const;
  /** "analytic", "isosurface" or "none": how material m's truth is found. */
  const char* source(int m) const;

  /** Material m's surface nearest p_W; `reach` (mm) bounds the isosurface search. */
  SurfacePoint Nearest(int m, const Eigen::Vector3d& p_W, double reach) const;

  /** The list's answer at p_W against the truth of the same material. */
  ContactError Compare(const ListSurface& list, const Eigen::Vector3d& p_W, double reach) const;

 private:
  struct Truth {
    std::function<double(const Eigen::Vector3d&)> signed_distance;  // phantoms
    std::shared_ptr<const ScalarVolume> occupancy;                  // file volumes
  };
  std::vector<Truth> truths_;  // (num materials)
};

/** The errors of a run's list queries, summarised for summary.json. */
class ContactErrorLog {
 public:
  void Add(const ListSurface& list, const ContactError& error, double list_seconds,
           double truth_seconds);
  std::size_t count() const { return depth_.size(); }
  /** |depth error| (mm) and normal error (deg), over all queries and per surface kind. */
  Percentiles DepthError(SurfaceKind kind = SurfaceKind::kNone) const;
  Percentiles NormalError(SurfaceKind kind = SurfaceKind::kNone) const;
  Percentiles ListMicroseconds() const { return Summarize(list_us_); }
  Percentiles TruthMicroseconds() const { return Summarize(truth_us_); }

 private:
  std::vector<double> depth_, normal_, list_us_, truth_us_;
  std::vector<SurfaceKind> kind_;
};

}  // namespace superz
