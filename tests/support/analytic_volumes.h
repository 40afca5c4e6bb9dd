#pragma once
// Small analytic volumes and their materials, made by the tests themselves (no phantom.cpp
// needed): soft balls, boxes and a bone-like cylinder.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "superz/geometry/volume.h"
#include "superz/render/material.h"

namespace superz::testing {

/** An n³ grid of spacing h (mm) from origin. */
inline GridGeometry Cube(int n, double h, const Eigen::Vector3d& origin) {
  GridGeometry g;
  g.dims = Eigen::Vector3i::Constant(n);
  g.spacing = Eigen::Vector3d::Constant(h);
  g.origin = origin;
  return g;
}

/** The grid's voxels set to occupancy(voxel centre in W), each in [0, 1]. */
template <class Occupancy>
std::shared_ptr<ScalarVolume> Sampled(const GridGeometry& g, const Occupancy& occupancy) {
  std::vector<float> v(g.num_voxels());
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i)
        v[g.Index(i, j, k)] = float(occupancy(g.VoxelCentre(i, j, k)));
  return std::make_shared<ScalarVolume>(g, std::move(v));
}

/** Anti-aliased ball occupancy on an n³ grid (spacing h, origin 0): a linear ramp of width `ramp`
 * mm across the surface. */
inline std::shared_ptr<ScalarVolume> Ball(int n, double h, const Eigen::Vector3d& centre,
                                          double radius, double ramp = 1.0) {
  return Sampled(Cube(n, h, Eigen::Vector3d::Zero()), [&](const Eigen::Vector3d& p) {
    return std::clamp((radius - (p - centre).norm()) / ramp + 0.5, 0.0, 1.0);
  });
}

/** Axis-aligned box occupancy (1 inside, 0 outside, voxel centres) on an n³ grid. */
inline std::shared_ptr<ScalarVolume> Box(int n, double h, const Eigen::Vector3d& lo,
                                         const Eigen::Vector3d& hi) {
  return Sampled(Cube(n, h, Eigen::Vector3d::Zero()), [&](const Eigen::Vector3d& p) {
    return double((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all());
  });
}

inline RenderMaterial Material(const std::string& name, std::shared_ptr<ScalarVolume> field,
                               Eigen::Vector3f color, double opacity) {
  RenderMaterial m;
  m.name = name;
  m.field = std::move(field);
  m.color = color;
  m.opacity = opacity;
  return m;
}

/** Two overlapping soft balls (red, green) in a 24 mm cube, 1 mm voxels. */
inline std::vector<RenderMaterial> TwoBalls() {
  return {Material("red", Ball(24, 1.0, {10, 12, 12}, 7.0), {0.9f, 0.2f, 0.1f}, 0.3),
          Material("green", Ball(24, 1.0, {14, 12, 13}, 6.0), {0.1f, 0.8f, 0.2f}, 0.5)};
}

/** Anti-aliased occupancy of a box-ended cylinder ("bone") along x, or of a ball when half_length
 * is 0, on a grid of `n` voxels a side with 1 mm spacing from `origin`. */
inline std::shared_ptr<const ScalarVolume> BoneField(const Eigen::Vector3d& centre, double radius,
                                                     double half_length, int n,
                                                     const Eigen::Vector3d& origin) {
  return Sampled(Cube(n, 1.0, origin), [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d d = p - centre;
    d.x() = std::max(0.0, std::abs(d.x()) - half_length);
    const double dist = half_length > 0 ? std::hypot(d.y(), d.z()) : d.norm();
    const double end = half_length > 0 ? d.x() : 0.0;
    return std::clamp(0.5 - (dist - radius), 0.0, 1.0) * std::clamp(0.5 - end, 0.0, 1.0);
  });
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
