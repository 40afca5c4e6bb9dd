#pragma once
// Polygonal objects merged with the volume (DESIGN.md §6): the probe, tools and surface models.
// The shading here is the one the rasterizer's fragment shader computes, so that the CPU
// reference (mesh_reference.h) and the rasterized fragments agree.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "superz/geometry/mesh.h"
#include "superz/render/camera.h"
#include "superz/render/material.h"
#include "superz/render/pixel_rect.h"

namespace superz {

/** How a polygonal object looks. */
struct MeshMaterial {
  Eigen::Vector3f color{0.2f, 0.4f, 0.9f};  // linear RGB
  double opacity = 1.0;                     // per fragment (a surface), in [0, 1]
  Shading shading;
  bool wireframe = false;  // edges only, one pixel wide
};

/** One object: a mesh in its own frame B, posed in W by X_WB per frame. */
struct MeshObject {
  std::string name;                  // e.g. "probe", "skin"
  std::shared_ptr<const Mesh> mesh;  // vertices in B, mm
  MeshMaterial material;
  bool moving = true;  // false: a static surface model, always at X_WB below
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // pose of a static object (and the
                                                           // first pose of a moving one)
};

/** Premultiplied RGBA of a surface point lit by a directional light: Phong with two-sided
 * normals, ambient + diffuse·max(0, n·l) times the colour plus specular·max(0, n·h)^shininess,
 * all times the opacity. n_W: surface normal (any length); view_W: unit direction from the eye
 * to the point; light_direction_W: the direction the light travels. */
Eigen::Vector4f ShadeSurface(const MeshMaterial& material, Eigen::Vector3d n_W,
                             const Eigen::Vector3d& view_W,
                             const Eigen::Vector3d& light_direction_W);

/** Pixels the mesh posed at X_WB may cover: its bounding box projected, grown by one pixel and
 * clipped to the image. A box reaching behind a perspective eye gives the whole image. */
PixelRect ScreenRect(const Camera& camera, const Mesh& mesh, const Eigen::Isometry3d& X_WB);

}  // namespace superz
