#pragma once
// Small analytic volumes for the merge tests, made by the tests themselves.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "superz/geometry/volume.h"
#include "superz/render/material.h"

namespace superz::testing {

/** Anti-aliased occupancy of a box-ended cylinder ("bone") along x, or of a ball when half_length
 * is 0, on a grid of `n` voxels a side with 1 mm spacing from `origin`. */
inline std::shared_ptr<const ScalarVolume> BoneField(const Eigen::Vector3d& centre, double radius,
                                                     double half_length, int n,
                                                     const Eigen::Vector3d& origin) {
  GridGeometry g;
  g.dims = Eigen::Vector3i::Constant(n);
  g.origin = origin;
  std::vector<float> v(g.num_voxels());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        Eigen::Vector3d d = g.VoxelCentre(i, j, k) - centre;
        d.x() = std::max(0.0, std::abs(d.x()) - half_length);
        const double dist = half_length > 0 ? std::hypot(d.y(), d.z()) : d.norm();
        const double end = half_length > 0 ? d.x() : 0.0;
        const double occ =
            std::clamp(0.5 - (dist - radius), 0.0, 1.0) * std::clamp(0.5 - end, 0.0, 1.0);
        v[g.Index(i, j, k)] = float(occ);
      }
  return std::make_shared<ScalarVolume>(g, std::move(v));
}

inline RenderMaterial BoneMaterial(std::shared_ptr<const ScalarVolume> field, double opacity) {
  RenderMaterial m;
  m.name = "bone";
  m.color = {0.95f, 0.92f, 0.84f};
  m.opacity = opacity;
  m.field = std::move(field);
  return m;
}

}  // namespace superz::testing
