#include "superz/render/classification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "superz/base/check.h"
#include "superz/render/material_look.h"

namespace superz {
namespace {

bool InUnit(double v) { return v >= 0.0 && v <= 1.0; }  // false for NaN

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

double StepCorrectedAlpha(double alpha0, double exponent) {
  return StepCorrectedOpacity(alpha0, exponent).alpha;
}

void ValidateRenderSettings(const RenderSettings& s) {
  if (!(s.step > 0.0) || !std::isfinite(s.step))
    throw InputError("render.step: got " + Num(s.step) + ", expected a positive number of mm");
  if (!InUnit(s.alpha_min))
    throw InputError("render.alpha_min: got " + Num(s.alpha_min) + ", expected a value in [0, 1]");
  if (!InUnit(s.delta))
    throw InputError("render.delta: got " + Num(s.delta) + ", expected a value in [0, 1]");
  if (!InUnit(s.early_termination))
    throw InputError("render.early_termination: got " + Num(s.early_termination) +
                     ", expected a value in [0, 1]");
  if (!s.light_direction.allFinite() || s.light_direction.norm() < 1e-12)
    throw InputError("light.direction: expected a finite non-zero vector");
}

void ValidateMaterial(const RenderMaterial& m, int index) {
  const std::string who = "material " + std::to_string(index) + " (\"" + m.name + "\")";
  if (!InUnit(m.opacity))
    throw InputError(who + ": opacity got " + Num(m.opacity) + ", expected a value in [0, 1]");
  CheckTransparency(m.transparency, std::size_t(index), m.name);
  if (m.shown() && !m.field)
    throw InputError(who + ": has no field (occupancy or intensity volume)");
}

MaterialClassifier::MaterialClassifier(const RenderMaterial& material,
                                       const RenderSettings& settings)
    : material_(&material), field_(material.field.get()) {
  if (!field_) throw InputError("material \"" + material.name + "\": has no field");
  const GridGeometry& g = field_->geometry();
  // Support of the field: voxels that can give a non-zero opacity. A label material's occupancy
  // is zero elsewhere; a transfer function may map any value (and the outside value) to
  // non-zero opacity, so its support is the whole grid.
  Eigen::Vector3i lo = Eigen::Vector3i::Zero(), hi = g.dims - Eigen::Vector3i::Ones();
  if (!material.is_transfer() && g.num_voxels() > 0) {
    lo = g.dims;
    hi = Eigen::Vector3i::Constant(-1);
    const std::vector<float>& v = field_->values();
    for (int k = 0; k < g.dims.z(); ++k)
      for (int j = 0; j < g.dims.y(); ++j) {
        const float* row = &v[g.Index(0, j, k)];
        int i0 = -1, i1 = -1;
        for (int i = 0; i < g.dims.x(); ++i)
          if (row[i] > 0.0f) {
            if (i0 < 0) i0 = i;
            i1 = i;
          }
        if (i0 < 0) continue;
        lo = lo.cwiseMin(Eigen::Vector3i(i0, j, k));
        hi = hi.cwiseMax(Eigen::Vector3i(i1, j, k));
      }
  }
  if (g.num_voxels() == 0 || (hi.array() < lo.array()).any()) {
    bounds_.setEmpty();
    grid_bounds_.setEmpty();
  } else {
    // Trilinear sampling is non-zero up to one voxel beyond the outer non-zero voxel centres.
    const Eigen::Vector3d q_lo = (lo.array() - 1).matrix().cast<double>(),
                          q_hi = (hi.array() + 1).matrix().cast<double>();
    bounds_ = g.WorldBox(q_lo, q_hi);
    grid_bounds_ = Eigen::AlignedBox3d(g.spacing.cwiseProduct(q_lo), g.spacing.cwiseProduct(q_hi));
  }
  to_light_ = -settings.light_direction.normalized();
  step_exponent_ = settings.step / 1.0;
  opacity_ = material.opacity;
  shading_ = material.shading;
  transfer_ = material.is_transfer();
  full_ = StepCorrectedOpacity(opacity_, step_exponent_);
  const double whole = std::round(shading_.shininess);
  integer_shininess_ = whole == shading_.shininess && whole <= 1024 ? int(whole) : -1;
}

double MaterialClassifier::Alpha(const Eigen::Vector3d& p_W) const {
  return AlphaOfValue(field_->Sample(p_W));
}

double MaterialClassifier::MaxAlphaOver(float lo, float hi) const {
  if (!transfer_) return AlphaOfValue(hi);  // non-decreasing in v
  const TransferFunction& tf = material_->transfer;
  float a0 = std::max(tf.Opacity(lo), tf.Opacity(hi));
  for (const auto& [v, a] : tf.points)
    if (v > lo && v < hi) a0 = std::max(a0, a);  // piecewise linear: extremes at the knots
  return StepCorrectedAlpha(a0, step_exponent_);
}

void MaterialClassifier::Shade(const Eigen::Vector3d& p_W, const Eigen::Vector3d& ray_direction,
                               SampleClass& sample) const {
  ShadeFromGradient(field_->Gradient(p_W), HalfVector(ray_direction), sample);
}

SampleClass MaterialClassifier::Classify(const Eigen::Vector3d& p_W,
                                         const Eigen::Vector3d& ray_direction) const {
  SampleClass s;
  s.alpha = Alpha(p_W);
  if (s.alpha > 0.0) Shade(p_W, ray_direction, s);
  return s;
}

}  // namespace superz
