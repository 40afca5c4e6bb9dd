#pragma once
// Small analytic test volumes and cameras for the render tests (no phantom.cpp needed).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "superz/geometry/volume.h"
#include "superz/render/camera.h"
#include "superz/render/material.h"
#include "superz/render/render_settings.h"

namespace superz::testing {

/** Anti-aliased ball occupancy on an n³ grid (spacing h, origin 0): a linear ramp of width `ramp`
 * mm across the surface. */
inline std::shared_ptr<ScalarVolume> Ball(int n, double h, const Eigen::Vector3d& centre,
                                          double radius, double ramp = 1.0) {
  GridGeometry g;
  g.dims = Eigen::Vector3i::Constant(n);
  g.spacing = Eigen::Vector3d::Constant(h);
  std::vector<float> v(g.num_voxels());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double d = (g.VoxelCentre(i, j, k) - centre).norm();
        v[g.Index(i, j, k)] = float(std::clamp((radius - d) / ramp + 0.5, 0.0, 1.0));
      }
  return std::make_shared<ScalarVolume>(g, std::move(v));
}

/** Axis-aligned box occupancy (1 inside, 0 outside, voxel centres) on an n³ grid. */
inline std::shared_ptr<ScalarVolume> Box(int n, double h, const Eigen::Vector3d& lo,
                                         const Eigen::Vector3d& hi) {
  GridGeometry g;
  g.dims = Eigen::Vector3i::Constant(n);
  g.spacing = Eigen::Vector3d::Constant(h);
  std::vector<float> v(g.num_voxels());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d p = g.VoxelCentre(i, j, k);
        v[g.Index(i, j, k)] = (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
      }
  return std::make_shared<ScalarVolume>(g, std::move(v));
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

/** Orthographic camera looking along +y at the centre of a `size`-mm cube at the origin. */
inline Camera CubeCamera(double size, int pixels) {
  CameraSpec c;
  c.from = Eigen::Vector3d(0.5 * size, -2.0 * size, 0.5 * size);
  c.at = Eigen::Vector3d(0.5 * size, 0.5 * size, 0.5 * size);
  c.up = Eigen::Vector3d(0, 0, 1);
  c.view_width = size;
  c.width = c.height = pixels;
  c.near = 1.0;
  c.far = 10.0 * size;
  return Camera(c);
}

/** Two overlapping soft balls (red, green) in a 24 mm cube, 1 mm voxels. */
inline std::vector<RenderMaterial> TwoBalls() {
  return {Material("red", Ball(24, 1.0, {10, 12, 12}, 7.0), {0.9f, 0.2f, 0.1f}, 0.3),
          Material("green", Ball(24, 1.0, {14, 12, 13}, 6.0), {0.1f, 0.8f, 0.2f}, 0.5)};
}

}  // namespace superz::testing
