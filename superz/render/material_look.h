#pragma once
// How a material looks at composite time: what a colour or transparency change gives the
// compositor, the merge, the deep EXR writer and the reference renderer, without a re-cast.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "superz/render/material.h"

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

/** Throws InputError naming material i when a transparency is outside [0, 1] or NaN. */
void ValidateLooks(std::span<const MaterialLook> looks);

}  // namespace superz
