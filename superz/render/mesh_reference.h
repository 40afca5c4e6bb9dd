#pragma once
// Ground truth for geometry (DESIGN.md §6): exact ray–mesh intersections with a CGAL AABB tree per
// object, shaded as the rasterizer shades its fragments, and a per-sample reference ray cast that
// composites them at their depths between the volume samples.

#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <vector>

#include "superz/render/camera.h"
#include "superz/render/image.h"
#include "superz/render/material.h"
#include "superz/render/material_look.h"
#include "superz/render/mesh_object.h"
#include "superz/render/reference_renderer.h"
#include "superz/render/render_settings.h"

namespace superz {

/** One surface crossing along a pixel ray. */
struct SurfaceHit {
  double depth = 0;      // mm from the near plane
  Eigen::Vector4f rgba;  // premultiplied, ShadeSurface() with the interpolated vertex normal
  int object = 0;        // index of the object hit
};

class MeshReference {
 public:
  /** Builds one AABB tree per object, in the object's own frame (poses change nothing). */
  MeshReference(const Camera& camera, const Eigen::Vector3d& light_direction_W,
                std::vector<MeshObject> objects);
  ~MeshReference();
  MeshReference(const MeshReference&) = delete;
  MeshReference& operator=(const MeshReference&) = delete;

  int num_objects() const;
  void SetMaterial(int i, const MeshMaterial& material);

  /** Every crossing of pixel (i, j)'s centre ray with the objects posed at X_WB (one per object),
   * between the near and far planes, sorted by depth. Wireframe objects are hit as surfaces. */
  void Hits(int i, int j, std::span<const Eigen::Isometry3d> X_WB,
            std::vector<SurfaceHit>* hits) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/** One volume sample of a pixel ray: the depth interval it stands for and its premultiplied
 * colour and opacity. */
struct VolumeSample {
  double z_front = 0, z_back = 0;  // mm from the near plane
  double alpha = 0;
  Eigen::Vector3d color = Eigen::Vector3d::Zero();  // premultiplied
};

/** Composites samples (sorted by z_front, disjoint) and surface hits (sorted by depth) front to
 * back: a hit inside a sample's interval splits it there, each part keeping opacity
 * 1 − (1 − α)^x for its fraction x of the length and colour scaled alike. Stops at
 * early_termination. Returns premultiplied RGBA over nothing. */
Eigen::Vector4d CompositeSamplesAndHits(std::span<const VolumeSample> samples,
                                        std::span<const SurfaceHit> hits, double early_termination);

/** The reference image with geometry: every pixel's per-sample ray cast on the builder's sample
 * grid with its classification, composited exactly as ReferenceRenderer composites (looks,
 * transparency per `mode`, coincident materials merged by optical depth in kExact, alpha_min per
 * options), with the exact surface hits of `meshes` at their depths (a hit inside a sample's
 * interval splits it), over settings.background. Only `rect` is rendered (the rest stays 0). */
Image RenderReferenceWithGeometry(const Camera& camera, const RenderSettings& settings,
                                  const std::vector<RenderMaterial>& materials,
                                  std::span<const MaterialLook> looks, CompositeMode mode,
                                  const MeshReference& meshes,
                                  std::span<const Eigen::Isometry3d> X_WB,
                                  const ReferenceOptions& options, const PixelRect& rect);

}  // namespace superz
