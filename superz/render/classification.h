#pragma once
// Classification of one material at a point (DESIGN.md §3): the sample's opacity over one ray
// step (partial-volume occupancy or a transfer function, then step correction) and its Phong shade
// terms from the field's gradient. The builder and the reference renderer share this, so the two
// agree sample for sample.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "superz/render/material.h"
#include "superz/render/render_settings.h"

namespace superz {

/** One classified sample. Colour of the sample (unpremultiplied, linear RGB) is
 * material.color · diffuse + specular (white highlights). */
struct SampleClass {
  double alpha = 0.0;     // opacity over one step, in [0, 1]
  double diffuse = 0.0;   // ambient + diffuse·max(0, n·l)
  double specular = 0.0;  // specular·max(0, n·h)^shininess
};

/** Samples one material. Immutable after construction; safe to share between threads. */
class MaterialClassifier {
 public:
  /** `material.field` must be set; throws InputError naming the material otherwise. The light
   * direction (the way the light travels, W) comes from `settings`. */
  MaterialClassifier(const RenderMaterial& material, const RenderSettings& settings);

  /** Opacity over one step at p_W (mm, W): α₀ = opacity·occupancy (label) or TF(intensity), then
   * α = 1 − (1 − α₀)^(step / 1 mm). No shading (cheap). */
  double Alpha(const Eigen::Vector3d& p_W) const;
  /** Shade terms at p_W for a ray travelling along `ray_direction` (unit, W). The normal is
   * −∇field normalised; where |∇field| is near zero only the ambient term is kept. */
  void Shade(const Eigen::Vector3d& p_W, const Eigen::Vector3d& ray_direction,
             SampleClass& sample) const;
  /** Alpha and shade together. */
  SampleClass Classify(const Eigen::Vector3d& p_W, const Eigen::Vector3d& ray_direction) const;

  /** Opacity over one step of a sample whose field value is v: Alpha(p) = AlphaOfValue(field at
   * p). */
  double AlphaOfValue(double v) const { return OpacityOfValue(v).alpha; }
  /** The same opacity with its transmittance 1 − α, each computed without cancellation: the
   * cast multiplies transmittances and takes one log per segment for its optical depth instead
   * of one per sample. */
  struct Opacity {
    double alpha = 0.0;
    double keep = 1.0;  // 1 − alpha
  };
  Opacity OpacityOfValue(double v) const;
  /** The largest AlphaOfValue(v) for v in [lo, hi]: what empty-space skipping compares with the
   * threshold (trilinear values lie between their eight voxels' smallest and largest). */
  double MaxAlphaOver(float lo, float hi) const;
  /** Blinn's half vector between the light and the eye for a ray along `ray_direction`: one per
   * ray, not per sample. */
  Eigen::Vector3d HalfVector(const Eigen::Vector3d& ray_direction) const {
    return (to_light_ - ray_direction).normalized();
  }
  /** Shade terms from the field's gradient `grad` (per mm) at the sample, with the ray's
   * HalfVector. */
  void ShadeFromGradient(const Eigen::Vector3d& grad, const Eigen::Vector3d& half_vector,
                         SampleClass& sample) const;
  const ScalarVolume& field() const { return *field_; }

  /** World box outside which the material is empty, mm: the non-zero voxels' centres ± one voxel
   * (trilinear sampling reaches that far) for a label material, the whole grid ± one voxel for a
   * transfer-function material (outside it no sample is taken). Empty for an empty field. */
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  /** The same support in the field's grid frame G (GridGeometry), mm: exact where the grid is
   * turned and bounds() only holds it. */
  const Eigen::AlignedBox3d& grid_bounds() const { return grid_bounds_; }
  const RenderMaterial& material() const { return *material_; }

 private:
  double SpecularPower(double nh) const;  // nh^shininess

  const RenderMaterial* material_;
  const ScalarVolume* field_;
  Eigen::AlignedBox3d bounds_;       // W
  Eigen::AlignedBox3d grid_bounds_;  // G
  Eigen::Vector3d to_light_;         // unit, towards the light
  double step_exponent_;             // step / 1 mm
  double opacity_;
  Opacity full_;  // OpacityOfValue(1) of a label material: every interior sample
  Shading shading_;
  int integer_shininess_;  // shininess when a whole number up to 1024, else −1
  bool transfer_;
};

/** Step correction α = 1 − (1 − α₀)^exponent, stable for small α₀ and exact for α₀ = 1. */
double StepCorrectedAlpha(double alpha0, double exponent);
/** The same with its transmittance (1 − α₀)^exponent. Exponents 1 and ½ (the 1 mm and 0.5 mm
 * steps) take a square root at most instead of a log1p and an expm1. */
inline MaterialClassifier::Opacity StepCorrectedOpacity(double alpha0, double exponent);

/** Throws InputError naming the field when settings are out of range: step not positive and
 * finite, alpha_min, delta or early_termination outside [0, 1] or NaN. */
void ValidateRenderSettings(const RenderSettings& settings);
/** Throws InputError when a material's opacity or transparency is outside [0, 1] or NaN, or its
 * field is missing. `index` names it in the message. */
void ValidateMaterial(const RenderMaterial& material, int index);

// Inline: the ray casters classify and shade every sample through these.

inline MaterialClassifier::Opacity StepCorrectedOpacity(double alpha0, double exponent) {
  if (!(alpha0 > 0.0)) return {0.0, 1.0};
  if (alpha0 >= 1.0) return {1.0, 0.0};
  if (exponent == 1.0) return {alpha0, 1.0 - alpha0};
  if (exponent == 0.5) {  // 1 − √(1 − α₀) = α₀ / (1 + √(1 − α₀))
    const double keep = std::sqrt(1.0 - alpha0);
    return {alpha0 / (1.0 + keep), keep};
  }
  const double log_keep = exponent * std::log1p(-alpha0);
  return {-std::expm1(log_keep), std::exp(log_keep)};
}

inline MaterialClassifier::Opacity MaterialClassifier::OpacityOfValue(double v) const {
  if (transfer_) return StepCorrectedOpacity(material_->transfer.Opacity(float(v)), step_exponent_);
  if (v >= 1.0) return full_;  // the interior: no log1p/expm1 per sample
  if (!(v > 0.0)) return {};
  return StepCorrectedOpacity(opacity_ * v, step_exponent_);
}

inline void MaterialClassifier::ShadeFromGradient(const Eigen::Vector3d& grad,
                                                  const Eigen::Vector3d& half_vector,
                                                  SampleClass& sample) const {
  const double norm2 = grad.squaredNorm();
  sample.diffuse = shading_.ambient;
  sample.specular = 0.0;
  // A near-zero gradient (uniform interior) has no direction: ambient only. Tested before the
  // square root, so that the branch does not wait for it.
  if (!(norm2 > 1e-12)) return;
  const Eigen::Vector3d n = grad * (-1.0 / std::sqrt(norm2));
  const double nl = n.dot(to_light_);
  if (nl > 0.0) sample.diffuse += shading_.diffuse * nl;
  const double nh = n.dot(half_vector);
  if (nh > 0.0 && shading_.specular > 0.0) sample.specular = shading_.specular * SpecularPower(nh);
}

inline double MaterialClassifier::SpecularPower(double nh) const {
  if (integer_shininess_ < 0) return std::pow(nh, shading_.shininess);
  // An integer exponent (the usual 20) by squaring: a few multiplies instead of a log and an exp
  // for every shaded sample.
  double result = 1.0, base = nh;
  for (int e = integer_shininess_; e > 0; e >>= 1, base *= base)
    if (e & 1) result *= base;
  return result;
}

}  // namespace superz
