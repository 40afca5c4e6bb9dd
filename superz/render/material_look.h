#pragma once
// How a material looks at composite time: what a colour or transparency change gives the
// compositor, the merge, the deep EXR writer and the reference renderer, without a re-cast. A
// segment's (or a sample's) colour under a look and the check of a transparency are here, once.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "superz/render/material.h"
#include "superz/render/render_settings.h"
#include "superz/render/shade_moment.h"

namespace superz {

/** How a material looks at composite time (index = SuperZBuffer::material). Segment colour
 * (premultiplied, before transparency) = color·shade_diffuse + specular_color·shade_specular. */
struct MaterialLook {
  Eigen::Vector3f color{0.8f, 0.8f, 0.8f};           // linear RGB
  Eigen::Vector3f specular_color{1.0f, 1.0f, 1.0f};  // linear RGB of highlights
  double transparency = 1.0;                         // t in [0, 1]: 0 hides, 1 as classified
};

MaterialLook LookOf(const RenderMaterial& material);
std::vector<MaterialLook> LooksOf(const std::vector<RenderMaterial>& materials);

/** The premultiplied colour, before transparency, of a segment or sample with shades `diffuse`
 * and `specular` (SuperZBuffer::shade_diffuse, shade_specular) under `look`:
 * color·diffuse + specular_color·specular. */
inline Eigen::Vector3d ShadedColor(const MaterialLook& look, double diffuse, double specular) {
  return look.color.cast<double>() * diffuse + look.specular_color.cast<double>() * specular;
}

/** Premultiplied RGBA of a segment of optical depth `tau` (may be +inf) and shades `diffuse`,
 * `specular` under `look`, with its transparency t applied as `mode` composites it: kPaper
 * a → t·a, c → t·c (Eq. 11); kExact τ → t·τ, c → c(t)·a'/a, where c(t) is the colour at t from
 * the segment's shade `moment` and `weights` = MomentWeightsAt(t) (shade_moment.h; none: c(t) =
 * c, as without the moment). Zero for t = 0. Inline: the merge calls it for every segment of
 * every pixel of a frame's rectangle. */
inline Eigen::Vector4d LookedSegmentRgba(const MaterialLook& look, CompositeMode mode, double tau,
                                         double diffuse, double specular,
                                         const ShadeMoment& moment = {},
                                         const MomentWeights& weights = {}) {
  const double t = look.transparency;
  if (!(t > 0)) return Eigen::Vector4d::Zero();
  const double a0 = -std::expm1(-tau);
  if (mode == CompositeMode::kPaper) {
    const Eigen::Vector3d c = ShadedColor(look, diffuse, specular);
    return {t * c.x(), t * c.y(), t * c.z(), t * a0};
  }
  if (!(a0 > 0)) return Eigen::Vector4d::Zero();
  if (t == 1.0) {  // a' = a: no second exponential, and the stored colour
    const Eigen::Vector3d c = ShadedColor(look, diffuse, specular);
    return {c.x(), c.y(), c.z(), a0};
  }
  if (!weights.none()) {
    diffuse = a0 * ShadeAt(diffuse / a0, moment.diffuse, weights);
    specular = a0 * ShadeAt(specular / a0, moment.specular, weights);
  }
  const Eigen::Vector3d c = ShadedColor(look, diffuse, specular);
  const double a = -std::expm1(-t * tau), f = a / a0;  // c' = c·a'/a
  return {c.x() * f, c.y() * f, c.z() * f, a};
}

/** Throws InputError when `transparency` is outside [0, 1] or NaN: "material 2 (\"bone\"):
 * transparency got 1.5, expected a value in [0, 1]" (without a name: "material 2: …"). */
void CheckTransparency(double transparency, std::size_t material, std::string_view name = {});

/** CheckTransparency for each look, material i the i-th. */
void ValidateLooks(std::span<const MaterialLook> looks);

}  // namespace superz
