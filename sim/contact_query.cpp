#include "sim/contact_query.h"

#include <cmath>
#include <optional>

namespace superz {
namespace {

// z_front of the segment of `material` at pixel (x, y) whose front is nearest `near_depth`.
std::optional<double> FrontOf(const SuperZBuffer& b, int x, int y, int material, double near_depth,
                              long& work) {
  if (x < 0 || y < 0 || x >= b.width || y >= b.height) return std::nullopt;
  const std::size_t p = std::size_t(y) * b.width + x;
  std::optional<double> best;
  for (std::uint32_t s = b.offset[p]; s < b.offset[p + 1]; ++s) {
    ++work;
    if (b.material[s] != material) continue;
    if (!best || std::abs(b.z_front[s] - near_depth) < std::abs(*best - near_depth))
      best = b.z_front[s];
  }
  return best;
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
  // Normal of the surface the fronts span: a least-squares plane z = z0 + a·dx + b·dy through
  // the fronts of this material over a (2r + 1)² neighbourhood. Fronts are quantised to the ray
  // step and stair-step with the voxels, so one-pixel differences alone are too noisy.
  constexpr int kRadius = 2;
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int dy = -kRadius; dy <= kRadius; ++dy)
    for (int dx = -kRadius; dx <= kRadius; ++dx) {
      const auto z = FrontOf(buffer, x + dx, y + dy, c.material, depth - c.penetration, c.work);
      if (!z) continue;
      const Eigen::Vector3d row(1.0, dx, dy);
      normal_matrix += row * row.transpose();
      rhs += row * *z;
    }
  const Eigen::Vector3d fit = normal_matrix.ldlt().solve(rhs);  // (z0, a, b)
  const bool fitted = fit.allFinite() && normal_matrix(1, 1) > 0 && normal_matrix(2, 2) > 0;
  const double z0 = fitted ? fit[0] : depth - c.penetration;
  const double a = fitted ? fit[1] : 0.0, b = fitted ? fit[2] : 0.0;
  const Eigen::Vector3d tx =
      camera.Unproject(x + 1.5, y + 0.5, z0 + a) - camera.Unproject(x - 0.5, y + 0.5, z0 - a);
  const Eigen::Vector3d ty =
      camera.Unproject(x + 0.5, y + 1.5, z0 + b) - camera.Unproject(x + 0.5, y - 0.5, z0 - b);
  Eigen::Vector3d n = tx.cross(ty);
  if (!n.allFinite() || n.norm() < 1e-12) n = -camera.forward();
  n.normalize();
  if (n.dot(camera.forward()) > 0) n = -n;  // out of the material, towards the viewer
  c.normal_W = n;
  return c;
}

Contact QueryVolume(const std::vector<RenderMaterial>& materials, const Camera& camera,
                    const Eigen::Vector3d& p_W, double resolution) {
  Contact c;
  double best = 0.5;
  for (std::size_t m = 0; m < materials.size(); ++m) {
    const RenderMaterial& mat = materials[m];
    if (!mat.shown() || !mat.field || mat.is_transfer()) continue;
    ++c.work;
    const double occupancy = mat.field->Sample(p_W);
    if (occupancy >= best) best = occupancy, c.inside = true, c.material = int(m);
  }
  if (!c.inside) return c;
  // March back towards the eye until the occupancy falls below 1/2, then bisect the crossing.
  const ScalarVolume& field = *materials[std::size_t(c.material)].field;
  const Eigen::Vector3d q = camera.Project(p_W);
  const Ray ray = camera.PixelRay(q.x(), q.y());
  const double s_p = q.z() / ray.depth_per_unit_length;  // p's distance along the ray
  const Eigen::AlignedBox3d box = field.geometry().Bounds();
  const double max_back = std::min(s_p, box.diagonal().norm());
  double inside = 0, outside = -1;  // distances back from p, mm
  for (double back = resolution; back <= max_back + resolution; back += resolution) {
    ++c.work;
    if (field.Sample(p_W - std::min(back, max_back) * ray.direction) < 0.5) {
      outside = std::min(back, max_back);
      break;
    }
    inside = back;
  }
  if (outside < 0) outside = max_back;  // inside up to the near plane
  for (int i = 0; i < 20; ++i) {
    const double mid = 0.5 * (inside + outside);
    ++c.work;
    (field.Sample(p_W - mid * ray.direction) >= 0.5 ? inside : outside) = mid;
  }
  const double back = 0.5 * (inside + outside);
  c.penetration = back * ray.depth_per_unit_length;
  const Eigen::Vector3d g = field.Gradient(p_W - back * ray.direction);
  c.normal_W = g.norm() > 1e-9 ? Eigen::Vector3d(-g.normalized()) : -camera.forward();
  return c;
}

}  // namespace superz
