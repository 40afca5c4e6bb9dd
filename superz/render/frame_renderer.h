#pragma once
// Every graphics frame (DESIGN.md §6): rasterize the geometry inside the dirty rectangle = the
// moving objects' screen rectangle now ∪ last frame's, merge it with the super-z lists there and
// leave every other pixel of the image as it was. The first frame renders the whole image.
// A scene without geometry makes no GL context: frames then only re-composite what was
// invalidated (looks changed, buffer re-cast).
//
//   FrameRenderer renderer(camera, settings, buffer, LooksOf(materials), {probe});
//   for (...) { const FrameStats& s = renderer.RenderFrame(X_WP); show(renderer.image()); }

#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "superz/render/camera.h"
#include "superz/render/compositor.h"
#include "superz/render/image.h"
#include "superz/render/merge.h"
#include "superz/render/mesh_object.h"
#include "superz/render/pixel_rect.h"
#include "superz/render/rasterizer.h"
#include "superz/render/render_settings.h"
#include "superz/render/superz_buffer.h"

namespace superz {

/** Counters and timings of one frame. */
struct FrameStats {
  long frame = 0;                           // 0: the first, full frame
  MergeMethod merge = MergeMethod::kExact;  // which merge produced the pixels
  PixelRect rect;                           // dirty rectangle re-composited
  std::size_t pixels = 0;                   // pixels touched (rect area)
  std::size_t segments = 0;                 // segments of the touched pixels
  std::size_t fragments = 0;                // fragments merged
  int layers = 0;                           // rasterized layers
  double rasterize_seconds = 0;
  double merge_seconds = 0;
  double total_seconds = 0;
  std::string ToString() const;
};

struct FrameRendererOptions {
  RasterizerOptions rasterizer;
};

class FrameRenderer {
 public:
  /** `buffer` must outlive the renderer and match the camera; looks: one per material of the
   * buffer. Objects with `moving` take a pose every frame; the others stay at their X_WB.
   * Creates a GL context only when `objects` is not empty. Throws InputError for a buffer of
   * another size than the camera, too few looks, or bad objects (see Rasterizer). */
  FrameRenderer(const Camera& camera, const RenderSettings& settings, const SuperZBuffer& buffer,
                std::vector<MaterialLook> looks, std::vector<MeshObject> objects,
                const FrameRendererOptions& options = {});
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  /** Renders a frame with X_WB_moving[i] the pose of the i-th moving object (in object order).
   * Allocates nothing after the first frame. Throws InputError for a wrong number of poses. */
  const FrameStats& RenderFrame(std::span<const Eigen::Isometry3d> X_WB_moving);
  /** The common case: exactly one moving object (the probe, X_WP). */
  const FrameStats& RenderFrame(const Eigen::Isometry3d& X_WP);
  /** No moving object: only what was invalidated (or the first frame). */
  const FrameStats& RenderFrame();

  /** The current frame: linear RGBA, rgb over the background, row 0 at the top. */
  const Image& image() const { return image_; }
  const FrameStats& last_stats() const { return stats_; }
  bool has_geometry() const { return rasterizer_ != nullptr; }
  int num_moving() const { return num_moving_; }

  /** New material looks: the next frame also re-composites the changed materials' rectangles. */
  void SetLooks(std::vector<MaterialLook> looks);
  /** A new look for object i: the next frame renders the whole image. */
  void SetObjectMaterial(int i, const MeshMaterial& material);
  /** The buffer changed (re-cast, spliced) inside `rect`: re-merged next frame. */
  void BufferChanged(const PixelRect& rect);
  /** The next frame also re-composites `rect`. */
  void Invalidate(const PixelRect& rect);

 private:
  PixelRect MovingRect() const;

  Camera camera_;
  RenderSettings settings_;
  const SuperZBuffer& buffer_;
  std::vector<MaterialLook> looks_;
  std::vector<MeshObject> objects_;
  std::vector<Eigen::Isometry3d> poses_;  // (num objects) this frame
  int num_moving_ = 0;
  std::unique_ptr<Rasterizer> rasterizer_;  // null: no geometry, no GL context
  Merger merger_;
  Compositor compositor_;
  FragmentLayers fragments_;
  Image image_;
  PixelRect last_rect_;  // moving objects' rectangle last frame
  PixelRect pending_;    // invalidated since the last frame
  bool first_ = true;
  long frame_ = 0;
  FrameStats stats_;
};

}  // namespace superz
