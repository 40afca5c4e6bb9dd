#pragma once
// What the heads-up display (run_hud.h) says at each frame, followed from the haptic steps: the
// state after the frame's last step, and the events (yield, saturation) of the last
// kHudEventHold seconds. `run`'s preview and `view`'s window each keep one.
//
//   HudTracker tracker(runtime.materials());
//   state.StepHapticsUntil(t, [&](const HapticRecord& r) { tracker.HapticStep(r); });
//   DrawFrameWithHud(canvas, image, tracker.Frame(t, X_WP.translation(), counters), camera);

#include <cstdint>
#include <vector>

#include "app/run_hud.h"
#include "superz/devices/force_safety.h"
#include "superz/render/material.h"
#include "superz/sim/haptic_step.h"

namespace superz {

class HudTracker {
 public:
  /** `materials` name the contacts (a record's material index); must outlive the tracker. */
  explicit HudTracker(const std::vector<RenderMaterial>& materials) : materials_(materials) {}

  void HapticStep(const HapticRecord& record);
  /** The display of a frame at time t, s, that drew the probe's tip at tip_W (mm, W: the arrow
   * starts there); `counters` as they stand after its steps (null without a device: no
   * forces). */
  FrameHud Frame(double t, const Eigen::Vector3d& tip_W, const DeviceCounters* counters);
  /** Forgets every step and event: the clock and the device's counters start again. */
  void Reset();

 private:
  const std::vector<RenderMaterial>& materials_;
  bool has_step_ = false;
  HapticRecord last_;
  double last_yield_t_ = -1e300, last_saturation_t_ = -1e300;  // s
  std::uint64_t saturated_seen_ = 0;
};

}  // namespace superz
