#pragma once
// A scene's second camera for `run`'s preview ([preview] side_camera): its own super-z lists, cast
// once from that camera with the scene's materials and settings, and its own FrameRenderer that
// merges the scene's objects, the probe at each frame's pose, as the main view's does.
//
//   SideView side(runtime, *scene.description.side_camera);   // the one cast
//   const Image& image = side.Render(X_WP);                   // per frame

#include <Eigen/Geometry>
#include <memory>

#include "superz/render/camera.h"
#include "superz/render/frame_renderer.h"
#include "superz/render/superz_buffer.h"
#include "superz/render/superz_builder.h"
#include "superz/sim/scene_runtime.h"

namespace superz {

class SideView {
 public:
  /** Casts the lists from `spec` (progress on stderr). `runtime` must outlive the view. */
  SideView(const SceneRuntime& runtime, const CameraSpec& spec);
  ~SideView();
  SideView(const SideView&) = delete;
  SideView& operator=(const SideView&) = delete;

  /** The view with the probe at X_WP (mm, W); only its dirty rectangle after the first. */
  const Image& Render(const Eigen::Isometry3d& X_WP);

  const Camera& camera() const { return camera_; }
  /** The cast of the side lists: its time and segments. */
  const BuildStats& build_stats() const { return build_stats_; }

 private:
  Camera camera_;
  SuperZBuffer buffer_;
  BuildStats build_stats_;
  std::unique_ptr<FrameRenderer> renderer_;
};

}  // namespace superz
