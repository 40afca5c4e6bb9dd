#pragma once
// One material sampled along camera rays, fast: the ray walks the field in index space (no world
// to index division per sample), whole empty macro cells are skipped and uniform ones known
// (macro_cell_grid.h), and interior samples need no log1p/expm1. The builder and the reference
// renderer both sample through it; its samples equal MaterialClassifier's at the same points.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "superz/render/camera.h"
#include "superz/render/classification.h"
#include "superz/render/internal/macro_cell_grid.h"
#include "superz/render/internal/ray_samples.h"

namespace superz {

/** A material's classifier and its macro-cell grid. Immutable; safe to share between threads. */
class MaterialSampler {
 public:
  /** Samples whose opacity is below `skip_below` (or zero) may be skipped: the builder passes
   * render.alpha_min (such samples close segments like empty ones), the reference 0 or the same. */
  MaterialSampler(const RenderMaterial& material, const RenderSettings& settings, double skip_below)
      : classifier_(material, settings),
        grid_(classifier_, skip_below),
        axis_aligned_(classifier_.field().geometry().axis_aligned()) {}

  const MaterialClassifier& classifier() const { return classifier_; }
  const MacroCellGrid& grid() const { return grid_; }
  const Eigen::AlignedBox3d& bounds() const { return classifier_.bounds(); }
  /** Whether the field's grid is not turned (its gradients need no turn into W). */
  bool axis_aligned() const { return axis_aligned_; }

 private:
  MaterialClassifier classifier_;
  MacroCellGrid grid_;
  bool axis_aligned_;
};

/** What a cursor needs of a ray's direction alone, for one material, kept from ray to ray by one
 * caller (one per material and thread): every ray of an orthographic camera shares it, so its
 * divisions and square root are taken once instead of once a ray. Computed again whenever the
 * sampler, the direction or the step differs from the last call's. */
class RayDirectionTerms {
 public:
  /** The terms for `sampler`'s rays along `direction` (unit, W). */
  const RayDirectionTerms& For(const MaterialSampler& sampler, const Eigen::Vector3d& direction,
                               double step);

  Eigen::Vector3d half_vector;  // the shading's
  Eigen::Vector3d dq, inv_dq;   // one step in index space, and 1 / dq (inf where dq is 0)
  // Steps kept short of a cell's exit face per axis: 1e-9 voxels, far above the rounding of a
  // sample's position, so that no sample counted in a cell lies across its face.
  Eigen::Vector3d exit_margin;

 private:
  const MaterialSampler* sampler_ = nullptr;
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();
  double step_ = 0.0;
};

/** One material's samples along one ray (the global grid of ray_samples.h), visited in increasing
 * k. Sample k sits at index-space q0 + k·dq of the material's field (its grid may be turned:
 * dq follows the ray in the grid frame). */
class MaterialRayCursor {
 public:
  /** `terms`: the caller's for this material (RayDirectionTerms::For is called here). */
  MaterialRayCursor(const MaterialSampler& sampler, const Ray& ray, double step, double s_max,
                    RayDirectionTerms& terms);

  const SampleRange& range() const { return range_; }
  /** The first sample k' >= k that may reach the threshold (range().k1 + 1 when none is left);
   * every sample in [k, k') is below it. Calls must not go back in k. */
  long NextCandidate(long k) {
    while (true) {
      if (k < known_end_) {
        if (known_kind_ != CellKind::kEmpty) return k;
        k = known_end_;
        continue;
      }
      if (k > range_.k1) return range_.k1 + 1;
      LearnCell(k);
    }
  }
  /** When candidate k lies in a uniform cell: the end of the run [k, end) of samples that all hold
   * the field value `value` and a zero gradient (so OpacityOfValue(value) and ambient shade);
   * k otherwise. Call after NextCandidate(k) returned k. */
  long UniformRun(long k, float& value) const {
    if (known_kind_ != CellKind::kUniform || k >= known_end_) return k;
    value = known_value_;
    return known_end_;
  }
  /** Opacity over one step at sample k, with its optical depth. */
  MaterialClassifier::Opacity OpacityAt(long k) const {
    return sampler_->classifier().OpacityOfValue(field_->SampleIndex(IndexPoint(k)));
  }
  /** Shade terms at sample k. */
  void Shade(long k, SampleClass& sample) const {
    const Eigen::Vector3d grad_G = field_->GradientIndex(IndexPoint(k));
    sampler_->classifier().ShadeFromGradient(
        axis_aligned_ ? grad_G : field_->geometry().VectorToWorld(grad_G), half_vector_, sample);
  }

 private:
  Eigen::Vector3d IndexPoint(long k) const { return q0_ + double(k) * dq_; }
  // Finds the macro cell at sample k and how far along the ray it reaches.
  void LearnCell(long k);

  const MaterialSampler* sampler_;
  const ScalarVolume* field_;
  Eigen::Vector3d half_vector_;  // the shading's, for this ray
  bool axis_aligned_ = true;     // the field's grid: no turn of its gradient into W
  Eigen::Vector3d q0_, dq_;      // index space: sample 0 and one step
  Eigen::Vector3d inv_dq_;       // 1 / dq (inf on an axis the ray does not move along)
  Eigen::Vector3d exit_margin_;  // RayDirectionTerms::exit_margin
  SampleRange range_;
  // The cell last learnt: samples before known_end_ (from the last query on) are of its kind.
  long known_end_ = std::numeric_limits<long>::min();
  CellKind known_kind_ = CellKind::kMixed;
  float known_value_ = 0.0f;
};

}  // namespace superz
