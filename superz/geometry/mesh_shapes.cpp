// Built-in meshes: the paper's probe (Fig. 18: a cylinder with a hemispherical tip) and a UV sphere
// (Fig. 15's 1200-triangle sphere). Both are closed, manifold and oriented counter-clockwise seen
// from outside.

#include <cmath>
#include <limits>
#include <sstream>

#include "superz/base/check.h"
#include "superz/geometry/mesh.h"

namespace superz {
namespace {

constexpr double kPi = 3.14159265358979323846;

/** Rings of `segments` vertices stacked along z, closed by a single vertex at each end (a pole
 * below the first ring, a centre above the last). */
Mesh RevolvedMesh(const std::vector<std::pair<double, double>>& rings,  // (radius, z)
                  double bottom_z, double top_z, int segments) {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3i> triangles;
  positions.emplace_back(0.0f, 0.0f, float(bottom_z));
  for (const auto& [radius, z] : rings)
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * kPi * j / segments;
      positions.emplace_back(float(radius * std::cos(phi)), float(radius * std::sin(phi)),
                             float(z));
    }
  const int top = int(positions.size());
  positions.emplace_back(0.0f, 0.0f, float(top_z));
  auto ring = [&](int r, int j) { return 1 + r * segments + (j % segments); };
  const int n = int(rings.size());
  for (int j = 0; j < segments; ++j) triangles.emplace_back(0, ring(0, j + 1), ring(0, j));
  for (int r = 0; r + 1 < n; ++r)
    for (int j = 0; j < segments; ++j) {
      triangles.emplace_back(ring(r, j), ring(r, j + 1), ring(r + 1, j + 1));
      triangles.emplace_back(ring(r, j), ring(r + 1, j + 1), ring(r + 1, j));
    }
  for (int j = 0; j < segments; ++j)
    triangles.emplace_back(ring(n - 1, j), ring(n - 1, j + 1), top);
  return Mesh(std::move(positions), std::move(triangles));
}

}  // namespace

Mesh MakeProbeMesh(const ProbeShape& shape) {
  if (!(shape.radius > 0.0) || !(shape.length > 0.0) || !std::isfinite(shape.radius) ||
      !std::isfinite(shape.length) || shape.segments < 3 || shape.shaft_rings < 1 ||
      shape.tip_rings < 1) {
    std::ostringstream s;
    s << "probe shape: found radius " << shape.radius << " mm, length " << shape.length
      << " mm, segments " << shape.segments << ", shaft_rings " << shape.shaft_rings
      << ", tip_rings " << shape.tip_rings
      << "; expected radius and length > 0, segments >= 3, rings >= 1";
    throw InputError(s.str());
  }
  // Tip: rings from near the pole (0, 0, -r) up to the equator at z = 0; then the shaft's rings
  // up to z = length, closed by a flat cap. Triangles: 2 * segments * (tip_rings + shaft_rings).
  std::vector<std::pair<double, double>> rings;
  for (int t = 1; t <= shape.tip_rings; ++t) {
    const double theta = 0.5 * kPi * t / shape.tip_rings;  // from the pole
    rings.emplace_back(shape.radius * std::sin(theta), -shape.radius * std::cos(theta));
  }
  rings.back() = {shape.radius, 0.0};
  for (int s = 1; s <= shape.shaft_rings; ++s)
    rings.emplace_back(shape.radius, shape.length * s / shape.shaft_rings);
  return RevolvedMesh(rings, -shape.radius, shape.length, shape.segments);
}

Mesh MakeSphereMesh(double radius, int target_triangles) {
  if (!(radius > 0.0) || !std::isfinite(radius) || target_triangles < 8) {
    std::ostringstream s;
    s << "sphere mesh: found radius " << radius << " mm and " << target_triangles
      << " triangles, expected radius > 0 and at least 8 triangles";
    throw InputError(s.str());
  }
  // stacks bands of latitude and `slices` of longitude give 2 * slices * (stacks - 1) triangles;
  // pick the pair nearest the target with slices near 2 * stacks (square-ish quads).
  int best_stacks = 2, best_slices = 4;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int stacks = 2; 2 * 3 * (stacks - 1) <= 2 * target_triangles; ++stacks) {
    const int slices =
        std::max(3, int(std::lround(double(target_triangles) / (2.0 * (stacks - 1)))));
    const double cost = 10.0 * std::abs(2.0 * slices * (stacks - 1) - target_triangles) +
                        std::abs(slices - 2.0 * stacks);
    if (cost < best_cost) {
      best_cost = cost;
      best_stacks = stacks;
      best_slices = slices;
    }
  }
  std::vector<std::pair<double, double>> rings;
  for (int s = 1; s < best_stacks; ++s) {
    const double theta = kPi * s / best_stacks;  // from the south pole
    rings.emplace_back(radius * std::sin(theta), -radius * std::cos(theta));
  }
  return RevolvedMesh(rings, -radius, radius, best_slices);
}

}  // namespace superz
