#pragma once
// Contact queries on the super-z lists (DESIGN.md §7): the inside test on runs of a material, and
// the nearest surface of a material near a point with its normal, from the runs' fronts (front
// surfaces), backs (back surfaces) and the pixels where runs start or end (silhouettes). All of it
// is δ-independent; none of it allocates.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "superz/render/camera.h"
#include "superz/render/material.h"
#include "superz/render/superz_buffer.h"
#include "superz/sim/material_runs.h"

namespace superz {

/** Which part of a material's boundary the lists found nearest. */
enum class SurfaceKind : std::uint8_t { kNone, kFront, kBack, kSide };
const char* ToString(SurfaceKind kind);

/** The nearest surface of one material near a point, as the lists see it. */
struct ListSurface {
  int material = -1;                                   // -1: no surface within reach
  double distance = 0;                                 // mm, point to surface, < 0 inside
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  // unit, out of the material
  SurfaceKind kind = SurfaceKind::kNone;
  long work = 0;  // runs looked at
  bool found() const { return material >= 0; }
};

class ListContact {
 public:
  /** Farthest a surface query looks sideways, in pixels. */
  static constexpr int kMaxReachPixels = 8;

  /** Merges the buffer's runs and moves a label material's run ends to the 0.5-isosurface of its
   * occupancy (MaterialRuns). The buffer and materials are read here only; the camera must
   * outlive this object. */
  ListContact(const SuperZBuffer& buffer, const Camera& camera,
              const std::vector<RenderMaterial>& materials);

  /** The innermost material whose run holds p_W (-1: none): the paper's inside test, along the
   * pixel's centre ray. */
  int MaterialAt(const Eigen::Vector3d& p_W, long* work) const;

  /** The nearest surface within `reach` mm of p_W, over the materials m with blocking[m] != 0
   * (blocking has one entry per material). Inside a material the distance is negative; a point
   * deeper than `reach` is still found, with the depth its runs' columns give. */
  ListSurface Nearest(const Eigen::Vector3d& p_W, double reach,
                      const std::vector<std::uint8_t>& blocking) const;

  /** False only when no run lies within `reach` mm of the segment from a_W to b_W. */
  bool MayTouch(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double reach) const;

  const MaterialRuns& runs() const { return runs_; }
  const Camera& camera() const { return *camera_; }

 private:
  struct Fit {
    bool ok = false;
    double depth = 0;                                  // mm, of the run field at the point
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // W, out of the material
    Eigen::Vector3d point = Eigen::Vector3d::Zero();   // W, on the surface the lists see
  };
  struct Column {
    double distance = INFINITY;  // mm, < 0 inside
    int material = -1;           // -1: none
    std::uint32_t run = 0;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // image (px, px, mm), column − point
  };
  // The nearest run of a blocking material within `reach` mm of image point (u, v) at depth z,
  // seen as a column (a pixel's square × [front, back] of the surface the lists see), over the
  // pixels within rp of the point's.
  Column NearestColumn(double u, double v, double z, double pixel, double reach, int rp,
                       const std::vector<std::uint8_t>& blocking, long* work) const;
  // Least-squares plane through the fronts (or backs) of material m's runs over the pixels
  // around image point (u, v) (5 × 5), each the run whose front (back) is nearest z_ref.
  Fit FitRunField(int m, double u, double v, double z_ref, bool front, long* work) const;
  struct Silhouette {
    bool ok = false;
    double inside = 0;                                 // px from the silhouette, > 0 inside
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // W, across the view, out of m
    double middle = 0;                                 // mm, depth of the runs' middles
    double radius = 0;                                 // mm, the rim's radius of curvature
  };
  // Where material m's silhouette passes image point (u, v) at depth z: near a smooth rim of
  // radius R a run's length L (back − front) falls to zero as √(8·R·s) at s inside it, so L² is
  // linear in s. A least-squares plane through L² over the 5 × 5 pixels that have a run of m
  // about z gives the silhouette's direction across the view (its gradient), its place to a
  // fraction of a pixel (where L² extrapolates to zero) and R (the gradient over 8). The pixels
  // are those around pixel (cx, cy): the point's, or outside the nearest column's.
  Silhouette FitSilhouette(int m, double u, double v, double z, int cx, int cy, long* work) const;
  // No run of m at pixel (x, y) comes within `slack` mm of depth z: an exit sideways, where a
  // sloped front or back would still have a run near z.
  bool IsSilhouette(int m, int x, int y, double z, double slack, long* work) const;
  double PixelSize(double u, double v, double z) const;  // mm across one pixel at depth z
  // mm added to material m's run ends for its surface: none on the isosurface; for sample
  // depths, half a step back (the crossing lies on average half a step before the first sample
  // of a front and half a step before a back, which is the last sample plus one step).
  double EndShift(int m) const { return runs_.on_isosurface(m) ? 0.0 : -0.5 * runs_.step(); }

  const Camera* camera_;
  MaterialRuns runs_;
};

}  // namespace superz
