#pragma once
// The global sample grid along a camera ray, shared by the builder and the reference renderer so
// that segments of every material and the reference's samples lie on the same positions.
//
// Convention: sample k is taken at s_k = k·step (mm along the ray from the near plane, k >= 0) and
// stands for the interval [s_k, s_k + step); its depth interval is [s_k, s_k + step]·dpul, with
// dpul = Ray::depth_per_unit_length. So a segment of samples k0..k1 has z_front = k0·step·dpul and
// z_back = (k1 + 1)·step·dpul (render/superz_buffer.h).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "superz/render/camera.h"

namespace superz {

/** Inclusive range of sample indices [k0, k1]; empty when k1 < k0. */
struct SampleRange {
  long k0 = 0;
  long k1 = -1;
  bool empty() const { return k1 < k0; }
};

/** Samples of `ray` that lie inside `box` (mm, W) and before the far plane (s < s_max). */
inline SampleRange RaySampleRange(const Ray& ray, const Eigen::AlignedBox3d& box, double step,
                                  double s_max) {
  SampleRange r;
  if (box.isEmpty()) return r;
  double t0 = 0.0, t1 = s_max;
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a], d = ray.direction[a];
    if (std::abs(d) < 1e-15) {
      if (o < box.min()[a] || o > box.max()[a]) return r;
      continue;
    }
    double ta = (box.min()[a] - o) / d, tb = (box.max()[a] - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t1 >= t0)) return r;
  r.k0 = long(std::ceil(t0 / step));
  r.k1 = long(std::floor(t1 / step));
  // Stay strictly before the far plane.
  while (r.k1 >= r.k0 && double(r.k1) * step >= s_max) --r.k1;
  return r;
}

/** Distance along the ray to the far plane, mm. */
inline double RayFarDistance(const Camera& camera, const Ray& ray) {
  return (camera.spec().far - camera.spec().near) / ray.depth_per_unit_length;
}

/** Depth of sample boundary k (mm from the near plane), as stored in segments (float). */
inline float SampleDepth(long k, double step, const Ray& ray) {
  return float(double(k) * step * ray.depth_per_unit_length);
}

}  // namespace superz
