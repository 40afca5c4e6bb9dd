#pragma once
// Depth and contact queries at a probe point (DESIGN.md §7): the paper's 2.5-D query on the super-z
// lists, and the 3-D ground truth on the volume, reported side by side.

#include <Eigen/Core>
#include <vector>

#include "render/camera.h"
#include "render/material.h"
#include "render/superz_buffer.h"

namespace superz {

struct Contact {
  bool inside = false;
  int material = -1;                                   // index of the material the point is in
  double penetration = 0;                              // mm below the material's surface
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  // unit, out of the material
  long work = 0;  // segments (super-z) or samples (volume) looked at
};

/** The super-z query: the pixel under p_W, the segment whose [z_front, z_back] holds its depth
 * gives the material and the penetration along the view ray (depth − z_front); the normal comes
 * from z_front of that material at the neighbouring pixels. O(list length). */
Contact QuerySuperZ(const SuperZBuffer& buffer, const Camera& camera, const Eigen::Vector3d& p_W);

/** The volume query (ground truth at `resolution`): the point is inside the shown label material
 * of largest occupancy when that is at least 1/2; the penetration is measured as the super-z
 * query's, along the view ray back to the iso-surface occupancy = 1/2 (marched at `resolution`
 * mm, then bisected), and the normal is −∇occupancy there. */
Contact QueryVolume(const std::vector<RenderMaterial>& materials, const Camera& camera,
                    const Eigen::Vector3d& p_W, double resolution = 0.1);

}  // namespace superz
