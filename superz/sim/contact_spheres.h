#pragma once
// The probe as a chain of contact spheres along its tip and shaft (DESIGN.md §7).

#include <Eigen/Core>
#include <vector>

#include "superz/geometry/mesh.h"

namespace superz {

struct ContactSphere {
  Eigen::Vector3d centre_P = Eigen::Vector3d::Zero();  // mm, in the probe frame P
  double radius = 0;                                   // mm
};

/** `count` spheres along the probe's axis (+z of P, the tip at P's origin, as the built-in probe
 * and DESIGN.md's probes are): the first at the origin, the last where the mesh ends along +z,
 * evenly spaced; each sphere's radius is the mesh's largest distance from the axis among the
 * vertices within half a spacing of its centre (at least 0.1 mm). Throws InputError for an empty
 * mesh or a count outside 1..256. */
std::vector<ContactSphere> ContactSpheresAlongAxis(const Mesh& mesh, int count);

}  // namespace superz
