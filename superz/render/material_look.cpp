#include "superz/render/material_look.h"

#include <cstdio>

#include "superz/base/check.h"

namespace superz {

MaterialLook LookOf(const RenderMaterial& material) {
  MaterialLook look;
  look.color = material.color;
  look.transparency = material.transparency;
  return look;
}

std::vector<MaterialLook> LooksOf(const std::vector<RenderMaterial>& materials) {
  std::vector<MaterialLook> looks;
  looks.reserve(materials.size());
  for (const RenderMaterial& m : materials) looks.push_back(LookOf(m));
  return looks;
}

void ValidateLooks(std::span<const MaterialLook> looks) {
  for (std::size_t i = 0; i < looks.size(); ++i) {
    const double t = looks[i].transparency;
    if (!(t >= 0.0 && t <= 1.0)) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "material %zu: transparency got %g, expected a value in [0, 1]", i, t);
      throw InputError(buf);
    }
  }
}

}  // namespace superz
