#include "superz/render/mesh_object.h"

#include <algorithm>
#include <cmath>

namespace superz {

Eigen::Vector4f ShadeSurface(const MeshMaterial& material, Eigen::Vector3d n_W,
                             const Eigen::Vector3d& view_W,
                             const Eigen::Vector3d& light_direction_W) {
  const double n_len = n_W.norm();
  n_W = n_len > 0 ? Eigen::Vector3d(n_W / n_len) : Eigen::Vector3d(-view_W);
  if (n_W.dot(view_W) > 0) n_W = -n_W;  // two-sided: face the eye
  const Eigen::Vector3d l = -light_direction_W.normalized();
  const Eigen::Vector3d h = (l - view_W).normalized();
  const Shading& s = material.shading;
  const double diffuse = s.ambient + s.diffuse * std::max(0.0, n_W.dot(l));
  const double specular = s.specular * std::pow(std::max(0.0, n_W.dot(h)), s.shininess);
  const double a = material.opacity;
  Eigen::Vector4f rgba;
  for (int c = 0; c < 3; ++c) rgba[c] = float(a * (material.color[c] * diffuse + specular));
  rgba[3] = float(a);
  return rgba;
}

PixelRect ScreenRect(const Camera& camera, const Mesh& mesh, const Eigen::Isometry3d& X_WB) {
  const PixelRect full = PixelRect::Full(camera.width(), camera.height());
  if (mesh.num_vertices() == 0) return {};
  const Eigen::AlignedBox3f box = mesh.Bounds();
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p_B = box.corner(Eigen::AlignedBox3f::CornerType(corner)).cast<double>();
    const Eigen::Vector3d p_W = X_WB * p_B;
    if (camera.spec().projection == Projection::kPerspective &&
        (p_W - camera.spec().from).dot(camera.forward()) <= camera.spec().near)
      return full;
    const Eigen::Vector3d q = camera.Project(p_W);
    x0 = std::min(x0, q.x());
    y0 = std::min(y0, q.y());
    x1 = std::max(x1, q.x());
    y1 = std::max(y1, q.y());
  }
  // Pixel i is covered when its centre i + 0.5 may lie inside; one pixel of margin for rounding.
  auto clamp = [](double v) { return int(std::clamp(v, -1e6, 1e6)); };
  const PixelRect r{clamp(std::floor(x0)) - 1, clamp(std::floor(y0)) - 1, clamp(std::ceil(x1)) + 1,
                    clamp(std::ceil(y1)) + 1};
  return r.Intersect(full);
}

}  // namespace superz
