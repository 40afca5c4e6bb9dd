#pragma once
// What changes as a scene runs (the data to SceneRuntime's model): the frame renderer and its
// image, the scene's device, the proxies of the haptic step, and the two clocks. Both clocks are
// simulated, so a replay is bit-reproducible: haptic step k happens at k·T (T = 1/haptic_rate),
// and a frame at time t takes every step due by t first (frame 0 takes step 0).

#include <Eigen/Geometry>
#include <functional>
#include <limits>
#include <memory>

#include "superz/devices/haptic_device.h"
#include "superz/render/frame_renderer.h"
#include "superz/sim/haptic_step.h"
#include "superz/sim/scene_runtime.h"

namespace superz {

class SimState {
 public:
  /** Makes the frame renderer (a GL context only when the scene has geometry) and, when the
   * runtime has haptics, the scene's device, opened, with a proxy per contact sphere. The
   * runtime must outlive the state. */
  explicit SimState(const SceneRuntime& runtime, const HapticOptions& haptics = {});
  /** The same with a device of the caller's (any HapticDevice: real hardware, a replay, a
   * stub), opened here. Throws std::invalid_argument for a null device or a runtime without
   * contact runs (RuntimeHaptics::kAlways builds them whatever the scene says). */
  SimState(const SceneRuntime& runtime, std::unique_ptr<HapticDevice> device,
           const HapticOptions& haptics = {});
  ~SimState();
  SimState(const SimState&) = delete;
  SimState& operator=(const SimState&) = delete;

  /** Takes the haptic steps due by time t (s), at most up to `step_limit` steps in all, each
   * handed to `on_step` (may be empty). The scene's injected stall ([sim] stall) holds up the
   * steps it covers. Without a device, nothing. */
  void StepHapticsUntil(double t, const std::function<void(const HapticRecord&)>& on_step = {},
                        long step_limit = std::numeric_limits<long>::max());
  /** The next frame at the probe's pose now (the whole image the first time). */
  const FrameStats& RenderFrame();
  /** The scene's device made anew and the proxies back at it: the replay (or the virtual hand)
   * from its start; a caller's device is kept, the proxies back at its pose. The clocks go back
   * to 0; the frame renderer keeps its image. */
  void Restart();

  const SceneRuntime& runtime() const { return *runtime_; }
  FrameRenderer& frame_renderer() { return *frame_renderer_; }
  const FrameRenderer& frame_renderer() const { return *frame_renderer_; }
  HapticDevice* device() { return device_.get(); }
  const HapticDevice* device() const { return device_.get(); }
  /** Null without a device. */
  const HapticStepper* stepper() const { return stepper_.get(); }
  /** The device's trajectory length (s); 0 for other devices and without one. */
  double trajectory_duration() const { return trajectory_duration_; }
  /** The probe pose X_WP now (the device's, else the scene's). */
  Eigen::Isometry3d ProbePose() const { return runtime_->ProbePose(device_.get()); }
  double haptic_period() const { return period_; }  // s
  long haptic_steps() const { return haptic_steps_; }

 private:
  void MakeFrameRendererAndClocks();
  void Start(std::unique_ptr<HapticDevice> device);

  const SceneRuntime* runtime_;
  HapticOptions haptics_;
  std::unique_ptr<FrameRenderer> frame_renderer_;
  std::unique_ptr<HapticDevice> device_;    // null: no haptic loop
  std::unique_ptr<HapticStepper> stepper_;  // with the device
  bool own_device_ = false;                 // the caller's: a restart keeps it
  double trajectory_duration_ = 0;          // s
  double period_ = 1e-3;                    // s, 1/haptic_rate
  long haptic_steps_ = 0;                   // taken
  long stall_step_ = -1;                    // the first step the scene's stall holds up
  long stall_ticks_ = 0;                    // how many it holds up
};

}  // namespace superz
