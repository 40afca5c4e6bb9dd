#include "superz/render/internal/material_sampler.h"

#include <algorithm>

namespace superz {

namespace {

// The ray's samples inside the material's support: a turned grid clips the ray in its own frame
// G (a rotation keeps lengths, so s is the same), where the support is an exact box.
SampleRange SupportRange(const MaterialSampler& sampler, const Ray& ray, double step,
                         double s_max) {
  if (sampler.axis_aligned()) return RaySampleRange(ray, sampler.bounds(), step, s_max);
  const GridGeometry& g = sampler.classifier().field().geometry();
  Ray ray_G = ray;
  ray_G.origin = g.VectorToGrid(ray.origin - g.origin);
  ray_G.direction = g.VectorToGrid(ray.direction);
  return RaySampleRange(ray_G, sampler.classifier().grid_bounds(), step, s_max);
}

}  // namespace

const RayDirectionTerms& RayDirectionTerms::For(const MaterialSampler& sampler,
                                                const Eigen::Vector3d& direction, double step) {
  if (&sampler == sampler_ && direction == direction_ && step == step_) return *this;
  const GridGeometry& g = sampler.classifier().field().geometry();
  half_vector = sampler.classifier().HalfVector(direction);
  dq = (step * g.VectorToGrid(direction)).cwiseQuotient(g.spacing);
  for (int a = 0; a < 3; ++a) {
    inv_dq[a] = dq[a] != 0.0 ? 1.0 / dq[a] : std::numeric_limits<double>::infinity();
    exit_margin[a] = dq[a] != 0.0 ? 1e-9 * std::abs(inv_dq[a]) : 0.0;
  }
  sampler_ = &sampler;
  direction_ = direction;
  step_ = step;
  return *this;
}

MaterialRayCursor::MaterialRayCursor(const MaterialSampler& sampler, const Ray& ray, double step,
                                     double s_max, RayDirectionTerms& terms)
    : sampler_(&sampler),
      field_(&sampler.classifier().field()),
      axis_aligned_(sampler.axis_aligned()),
      range_(SupportRange(sampler, ray, step, s_max)) {
  // Index-space walk; the shading's gradient comes back to W through the direction.
  const RayDirectionTerms& t = terms.For(sampler, ray.direction, step);
  half_vector_ = t.half_vector;
  dq_ = t.dq;
  inv_dq_ = t.inv_dq;
  exit_margin_ = t.exit_margin;
  q0_ = field_->geometry().ToIndex(ray.origin);
  known_end_ = range_.k0;
}

void MaterialRayCursor::LearnCell(long k) {
  const MacroCellGrid& grid = sampler_->grid();
  const Eigen::Vector3d q = IndexPoint(k);
  Eigen::Vector3d low;
  const long cell = grid.Locate(q, low);
  if (cell < 0) {  // outside the grid: classify the sample itself
    known_end_ = k + 1;
    known_kind_ = CellKind::kMixed;
    return;
  }
  // Where the ray leaves the cell, in units of k: the nearest exit face over the three axes.
  double t_exit = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (dq_[a] == 0.0) continue;
    const double face = dq_[a] > 0.0 ? low[a] + MacroCellGrid::kCell : low[a];
    t_exit = std::min(t_exit, (face - q0_[a]) * inv_dq_[a] - exit_margin_[a]);
  }
  if (!(t_exit <= double(range_.k1))) {  // NaN too
    known_end_ = range_.k1 + 1;
  } else if (!(t_exit > double(k))) {  // at the face already (or a margin beyond any long)
    known_end_ = k + 1;
  } else {  // ceil by truncation (towards zero: ceil for negatives), far cheaper than std::ceil
    long end = long(t_exit);
    if (double(end) < t_exit) ++end;
    known_end_ = std::max(k + 1, end);
  }
  known_kind_ = grid.kind(cell);
  known_value_ = grid.uniform_value(cell);
}

}  // namespace superz
