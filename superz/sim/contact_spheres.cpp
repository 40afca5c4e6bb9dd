#include "superz/sim/contact_spheres.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "superz/base/check.h"

namespace superz {

std::vector<ContactSphere> ContactSpheresAlongAxis(const Mesh& mesh, int count) {
  if (mesh.num_vertices() == 0) throw InputError("probe contact spheres: the mesh is empty");
  if (count < 1 || count > 256)
    throw InputError("probe contact spheres: found " + std::to_string(count) + ", expected 1..256");
  double length = 0;
  for (const Eigen::Vector3f& v : mesh.positions()) length = std::max(length, double(v.z()));
  const double spacing = count > 1 ? length / (count - 1) : 0.0;
  const double window = std::max(0.5 * spacing, 0.5);  // mm either side of a centre
  std::vector<ContactSphere> spheres(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    ContactSphere& s = spheres[std::size_t(i)];
    s.centre_P = Eigen::Vector3d(0, 0, i * spacing);
    double radius = 0.1;
    for (const Eigen::Vector3f& v : mesh.positions())
      if (std::abs(v.z() - s.centre_P.z()) <= window)
        radius = std::max(radius, double(std::hypot(v.x(), v.y())));
    s.radius = radius;
  }
  return spheres;
}

}  // namespace superz
