#pragma once
// The hand-built cameras of the render tests.

#include <Eigen/Core>

#include "superz/render/camera.h"

namespace superz::testing {

/** Orthographic, from 100 mm in front of the origin (−y) looking along +y, z up, `view_width` mm
 * across `width` × `height` pixels; the other fields CameraSpec's defaults. */
inline CameraSpec FrontSpec(double view_width, int width, int height) {
  CameraSpec s;
  s.from = {0, -100, 0};
  s.at = {0, 0, 0};
  s.up = {0, 0, 1};
  s.view_width = view_width;
  s.width = width;
  s.height = height;
  return s;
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

}  // namespace superz::testing
