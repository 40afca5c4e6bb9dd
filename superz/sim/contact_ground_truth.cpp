#include "superz/sim/contact_ground_truth.h"

#include <algorithm>
#include <cmath>

#include "superz/sim/scene.h"

namespace superz {

ContactGroundTruth::ContactGroundTruth(const SceneModel& scene) {
  for (const SceneMaterial& m : scene.materials) {
    Truth truth;
    if (m.signed_distance)
      truth.signed_distance = m.signed_distance;
    else if (m.label >= 0)
      truth.occupancy = m.look.field;
    truths_.push_back(std::move(truth));
  }
}

bool ContactGroundTruth::has(int m) const {
  if (m < 0 || std::size_t(m) >= truths_.size()) return false;
  const Truth& t = truths_[std::size_t(m)];
  return t.signed_distance || t.occupancy;
}

const char* ContactGroundTruth::source(int m) const {
  if (!has(m)) return "none";
  return truths_[std::size_t(m)].signed_distance ? "analytic" : "isosurface";
}

SurfacePoint ContactGroundTruth::Nearest(int m, const Eigen::Vector3d& p_W, double reach) const {
  if (!has(m)) return {};
  const Truth& t = truths_[std::size_t(m)];
  if (t.signed_distance) return NearestOnAnalytic(t.signed_distance, p_W);
  const double resolution = 0.1 * t.occupancy->geometry().spacing.minCoeff();
  SurfacePoint s = NearestOnIsoSurface(*t.occupancy, p_W, 0.5, reach, resolution);
  // The isosurface of a trilinear field ripples at the voxel scale; its low-passed normal is the
  // fair reference for a normal the lists estimate over pixels.
  if (s.valid) s.normal_W = s.smoothed_normal_W;
  return s;
}

ContactError ContactGroundTruth::Compare(const ListSurface& list, const Eigen::Vector3d& p_W,
                                         double reach) const {
  ContactError e;
  if (!list.found() || !has(list.material)) return e;
  // The search must reach as deep as the lists say the point is.
  const SurfacePoint truth = Nearest(list.material, p_W, std::max(reach, std::abs(list.distance)));
  if (!truth.valid) return e;
  e.valid = true;
  e.true_distance = truth.signed_distance;
  e.depth_error = list.distance - truth.signed_distance;
  const double c = std::clamp(list.normal_W.dot(truth.normal_W), -1.0, 1.0);
  e.normal_error_deg = std::acos(c) * 180.0 / M_PI;
  return e;
}

void ContactErrorLog::Add(const ListSurface& list, const ContactError& error, double list_seconds,
                          double truth_seconds) {
  if (!error.valid) return;
  depth_.push_back(std::abs(error.depth_error));
  normal_.push_back(error.normal_error_deg);
  kind_.push_back(list.kind);
  list_us_.push_back(list_seconds * 1e6);
  truth_us_.push_back(truth_seconds * 1e6);
}

namespace {

Percentiles OfKind(const std::vector<double>& values, const std::vector<SurfaceKind>& kinds,
                   SurfaceKind kind) {
  if (kind == SurfaceKind::kNone) return Summarize(values);
  std::vector<double> chosen;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (kinds[i] == kind) chosen.push_back(values[i]);
  return Summarize(std::move(chosen));
}

}  // namespace

Percentiles ContactErrorLog::DepthError(SurfaceKind kind) const {
  return OfKind(depth_, kind_, kind);
}

Percentiles ContactErrorLog::NormalError(SurfaceKind kind) const {
  return OfKind(normal_, kind_, kind);
}

}  // namespace superz
