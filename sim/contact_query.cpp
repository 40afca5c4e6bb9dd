#include "sim/contact_query.h"

#include <cmath>
#include <optional>

namespace superz {
namespace {

// z_front of the first segment of `material` at pixel (x, y), if any.
std::optional<double> FrontOf(const SuperZBuffer& b, int x, int y, int material, long& work) {
  if (x < 0 || y < 0 || x >= b.width || y >= b.height) return std::nullopt;
  const std::size_t p = std::size_t(y) * b.width + x;
  for (std::uint32_t s = b.offset[p]; s < b.offset[p + 1]; ++s) {
    ++work;
    if (b.material[s] == material) return b.z_front[s];
  }
  return std::nullopt;
}

}  // namespace

Contact QuerySuperZ(const SuperZBuffer& buffer, const Camera& camera, const Eigen::Vector3d& p_W) {
  Contact c;
  const Eigen::Vector3d q = camera.Project(p_W);
  if (!q.allFinite()) return c;
  const int x = int(std::floor(q.x())), y = int(std::floor(q.y()));
  if (x < 0 || y < 0 || x >= buffer.width || y >= buffer.height) return c;
  const std::size_t p = std::size_t(y) * buffer.width + x;
  const double depth = q.z();
  for (std::uint32_t s = buffer.offset[p]; s < buffer.offset[p + 1]; ++s) {
    ++c.work;
    if (buffer.z_front[s] > depth) break;  // sorted by z_front: nothing further can hold it
    if (depth <= buffer.z_back[s]) {       // the latest front holding it: the innermost surface
      c.inside = true;
      c.material = buffer.material[s];
      c.penetration = depth - buffer.z_front[s];
    }
  }
  if (!c.inside) return c;
  // Normal from the surface the neighbouring fronts span: central differences where both
  // neighbours have the material, one-sided otherwise.
  auto surface = [&](int i, int j) -> std::optional<Eigen::Vector3d> {
    const auto z = FrontOf(buffer, i, j, c.material, c.work);
    if (!z) return std::nullopt;
    return camera.Unproject(i + 0.5, j + 0.5, *z);
  };
  const auto centre = surface(x, y);
  auto tangent = [&](int dx, int dy) -> Eigen::Vector3d {
    const auto a = surface(x + dx, y + dy), b = surface(x - dx, y - dy);
    if (a && b) return *a - *b;
    if (a && centre) return *a - *centre;
    if (b && centre) return *centre - *b;
    return Eigen::Vector3d::Zero();
  };
  Eigen::Vector3d n = tangent(1, 0).cross(tangent(0, 1));
  if (n.norm() < 1e-12) n = -camera.forward();
  n.normalize();
  if (n.dot(camera.forward()) > 0) n = -n;  // out of the material, towards the viewer
  c.normal_W = n;
  return c;
}

Contact QueryVolume(const std::vector<RenderMaterial>& materials, const Eigen::Vector3d& p_W) {
  Contact c;
  double best = 0.5;
  for (std::size_t m = 0; m < materials.size(); ++m) {
    const RenderMaterial& mat = materials[m];
    if (!mat.shown() || !mat.field || mat.is_transfer()) continue;
    ++c.work;
    const double occupancy = mat.field->Sample(p_W);
    if (occupancy < best) continue;
    best = occupancy;
    const Eigen::Vector3d g = mat.field->Gradient(p_W);
    c.inside = true;
    c.material = int(m);
    const double gn = g.norm();
    c.normal_W = gn > 1e-9 ? Eigen::Vector3d(-g / gn) : Eigen::Vector3d::Zero();
    c.penetration = gn > 1e-9 ? (occupancy - 0.5) / gn : 0.0;
  }
  return c;
}

}  // namespace superz
