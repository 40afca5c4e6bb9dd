#include "superz/render/material_look.h"

#include <cstdio>
#include <string>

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

void CheckTransparency(double transparency, std::size_t material, std::string_view name) {
  if (transparency >= 0.0 && transparency <= 1.0) return;  // false for NaN
  char value[32];
  std::snprintf(value, sizeof value, "%g", transparency);
  std::string who = "material " + std::to_string(material);
  if (!name.empty()) who += " (\"" + std::string(name) + "\")";
  throw InputError(who + ": transparency got " + value + ", expected a value in [0, 1]");
}

void ValidateLooks(std::span<const MaterialLook> looks) {
  for (std::size_t i = 0; i < looks.size(); ++i) CheckTransparency(looks[i].transparency, i);
}

}  // namespace superz
