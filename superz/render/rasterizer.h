#pragma once
// Rasterizes polygonal objects with OSMesa using exactly the ray caster's camera (DESIGN.md §6):
// per pixel premultiplied RGBA and linear depth in mm from the near plane, k layers by depth
// peeling when some object is translucent (one when all are opaque), inside a rectangle only.

#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "superz/render/camera.h"
#include "superz/render/mesh_object.h"
#include "superz/render/pixel_rect.h"

namespace superz {

/** Fragments of one rasterization, front to back per pixel: layer l holds each pixel's l-th
 * nearest surface (none: depth = +inf, rgba = 0). A pixel covered in layer l is covered in all
 * layers before l. */
struct FragmentLayers {
  static constexpr float kNone = std::numeric_limits<float>::infinity();

  PixelRect rect;            // image pixels held, row 0 at the image top
  int layers = 0;            // layers filled (≤ capacity)
  long fragments = 0;        // covered (layer, pixel) pairs
  std::vector<float> rgba;   // (layers × rect.height × rect.width × 4), premultiplied, linear
  std::vector<float> depth;  // (layers × rect.height × rect.width), mm from the near plane

  /** Index of image pixel (x, y) of layer l; (x, y) must lie in rect. */
  std::size_t Index(int layer, int x, int y) const {
    return (std::size_t(layer) * std::size_t(rect.height()) + std::size_t(y - rect.y0)) *
               std::size_t(rect.width()) +
           std::size_t(x - rect.x0);
  }
};

/** Depth peeling keeps each pixel's max_layers nearest surfaces; surfaces behind those are
 * dropped (a closed convex object has two). Peeling stops at the first empty layer. */
struct RasterizerOptions {
  int max_layers = 4;          // depth-peeling layers when some object is translucent
  double peel_epsilon = 1e-3;  // mm: a peeled surface lies at least this far behind the last
};

class Rasterizer {
 public:
  /** Creates the GL context (one per rasterizer) and uploads the meshes. Throws
   * NotCompiledError when superz was built without OSMesa, InputError for an object without a
   * mesh or with opacity outside [0, 1] or max_layers < 1. light_direction_W: the direction the
   * light travels. */
  Rasterizer(const Camera& camera, const Eigen::Vector3d& light_direction_W,
             std::vector<MeshObject> objects, const RasterizerOptions& options = {});
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  const Camera& camera() const;
  int num_objects() const;
  const MeshObject& object(int i) const;
  /** Changes an object's look (opacity, colour, wireframe) for the next rasterization. */
  void SetMaterial(int i, const MeshMaterial& material);
  /** Layers the next rasterization peels: 1 when every object is opaque, else max_layers. */
  int layers_needed() const;

  /** Rasterizes every object i posed at X_WB[i] (one pose per object) inside rect (clipped to
   * the image) into out, whose storage is reused: no allocation after the first call. */
  void Rasterize(std::span<const Eigen::Isometry3d> X_WB, const PixelRect& rect,
                 FragmentLayers* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace superz
