#pragma once
// Contact ground truth (DESIGN.md §7): the nearest surface point, signed distance and outward
// normal of a solid, by a search in 3-D, never along one ray. For a phantom, from its analytic
// signed distance function (PhantomMaterial::signed_distance); for a file volume, the iso-surface
// of a material's trilinearly interpolated occupancy. Off the haptic clock: a call costs a
// microsecond (analytic) or tens to a few hundred microseconds (iso-surface: 1,000 to 7,500
// samples), and allocates nothing.

#include <Eigen/Core>
#include <functional>
#include <string>

#include "superz/geometry/volume.h"

namespace superz {

/** The surface point nearest a query point p_W, all in W. */
struct SurfacePoint {
  /** Distance from the query point to the surface, mm: negative inside, positive outside. */
  double signed_distance = 0.0;
  /** Unit outward normal of the surface at closest_W. */
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();
  /** The same, low-passed over a voxel either side (NearestOnIsoSurface; NearestOnAnalytic gives
   * normal_W): the reference for normals estimated at the pixel or voxel scale on smooth parts.
   * The iso-surface of a trilinearly interpolated occupancy ripples at the voxel scale, so its own
   * normal turns from the solid's by 3 to 5 degrees on average (up to 15) on a phantom's
   * anti-aliased occupancy, where this one keeps within 1 to 2 (up to 5 outside a sphere, 8
   * inside it, where the nearest point is least well placed). Within a voxel or two of an edge it
   * blends the faces' normals, and normal_W is the better there. */
  Eigen::Vector3d smoothed_normal_W = Eigen::Vector3d::Zero();
  /** The nearest surface point, mm. */
  Eigen::Vector3d closest_W = Eigen::Vector3d::Zero();
  /** False when there is no answer: no surface within reach (NearestOnIsoSurface: then
   * signed_distance is -max_distance inside or +max_distance outside, a bound, closest_W the query
   * point and normal_W zero), a query point or value that is not finite, or a normal that is not
   * defined (NearestOnAnalytic where the gradient vanishes: the distance is still given). */
  bool valid = false;
  /** Field samples taken: SDF evaluations or occupancy samples (a gradient counts 6). */
  long work = 0;
};

std::string ToString(const SurfacePoint& point);

/** The nearest point of the zero set of `sdf` (an exact signed distance function of W, mm,
 * negative inside) to p_W. The distance is sdf(p_W); the normal is its gradient by central
 * differences (h = 1e-4 mm), renormalised; the closest point is p_W - d n, then projected by
 * Newton steps along the gradient until |sdf| < 1e-10 mm (at most three). Within h of the medial
 * surface (points with two nearest surface points) the differences straddle it and the normal is
 * a blend of the two; valid is false only where the gradient vanishes (a sphere's centre). For an
 * SDF that is only a bound the distance is the bound, not the distance. */
SurfacePoint NearestOnAnalytic(const std::function<double(const Eigen::Vector3d&)>& sdf,
                               const Eigen::Vector3d& p_W);

/** The nearest point of the iso-surface {occupancy = iso} of the trilinearly interpolated
 * occupancy (ScalarVolume::Sample) to p_W. p_W is inside when occupancy(p_W) >= iso. Rays in 160
 * well-spread directions (a Fibonacci sphere) are marched out together in shells half a voxel
 * (the smallest spacing) apart until one crosses the iso-surface; the crossings of that shell and
 * the next are bisected, and the nearest (with up to two others in other directions, for points
 * near an edge) is refined by a pattern search over the direction, each trial ray bisected, until
 * a step moves the surface point by less than resolution / 4; a dense fan of rays around the
 * result then looks for a deeper hollow of the rippled or terraced iso-surface nearby, out to the
 * coarse rays' spacing. The distance matches a dense search (6,000 rays and finer fans) to 0.003
 * mm on the phantoms' anti-aliased occupancies and to 0.03 mm on binary label indicators.
 * max_distance: mm, how far to look; valid is false when no crossing lies within it.
 * resolution: mm, how closely the closest point is placed along the surface; the distance, which
 * is stationary there, is far closer (where the surface is nearly as far over a patch, as from
 * inside a sphere, the closest point may lie anywhere on it). The normal is
 * -ScalarVolume::Gradient at the closest point (central differences one voxel wide, the shading
 * normal), normalised. A feature thinner than half a voxel, or one subtending less than the rays'
 * spacing (about 0.28 rad: 2.8 mm across at 10 mm) where it first comes into reach, may be
 * missed; the phantoms have none. Throws InputError for iso, max_distance or resolution out of
 * range (not finite, max_distance or resolution <= 0). */
SurfacePoint NearestOnIsoSurface(const ScalarVolume& occupancy, const Eigen::Vector3d& p_W,
                                 double iso = 0.5, double max_distance = 10.0,
                                 double resolution = 0.05);

}  // namespace superz
