#pragma once
// Procedural, anti-aliased phantoms with analytic occupancy and an exact signed distance per
// material, the contact ground truth (the paper's Fig. 15 solids, Fig. 28 concentric spheres, and
// a knee-like phantom for the haptic scenes). The layouts (centres and radii in mm, relative to
// the grid centre; the knee's femur, tibia, cartilage, patella and skin) are written out at the
// top of geometry/phantom.cpp. The grid origin is 0: voxel (i, j, k) is at spacing * (i, j, k) mm.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "superz/geometry/volume.h"

namespace superz {

enum class PhantomKind { kSphere, kCone, kBar, kSpheres, kSolids, kKnee };

/** Parses "sphere" | "cone" | "bar" | "spheres" | "solids" | "knee"; throws InputError naming the
 * value and the accepted names. */
PhantomKind ParsePhantomKind(const std::string& name);
std::string ToString(PhantomKind kind);

struct PhantomSpec {
  PhantomKind kind = PhantomKind::kSpheres;
  Eigen::Vector3i size = Eigen::Vector3i::Constant(128);  // voxels
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();      // mm
};

struct PhantomMaterial {
  std::uint16_t label = 0;
  std::string name;            // e.g. "femur", "skin", "sphere"
  ScalarVolume occupancy;      // anti-aliased fraction of each voxel inside, cropped to its box
  double analytic_volume = 0;  // mm^3, exact volume of the solid inside the grid
  /** Signed distance from a point in W (mm) to this solid's surface, mm: negative inside,
   * positive outside. Exact everywhere, not a bound, for every phantom (the knee's femur, femoral
   * cartilage and skin included; phantom.cpp says why each is), so it is the contact ground truth
   * (NearestOnAnalytic in geometry/surface_distance.h). Its gradient is the outward unit normal
   * except on the medial surface (points with two nearest surface points, e.g. a sphere's centre or
   * a cylinder's axis). The solid alone: other materials, overlapping or nested, are ignored. Its
   * occupancy is the anti-aliased indicator of this function's negative set. */
  std::function<double(const Eigen::Vector3d& p_W)> signed_distance;
};

/** Labels (each voxel takes the label of its largest occupancy, 0 when all are below 1/2) and the
 * per-material anti-aliased occupancy. Each material's occupancy is its own, so solids may
 * interpenetrate (the Fig. 15 solids do); nested solids (concentric spheres, the knee's shells) are
 * disjoint shells. */
struct Phantom {
  LabelVolume labels;
  std::vector<PhantomMaterial> materials;
};

Phantom MakePhantom(const PhantomSpec& spec);

}  // namespace superz
