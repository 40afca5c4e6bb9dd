#pragma once
// A run as it goes, for what is made outside the loop (the program's animated preview and contact
// sheet): Simulation::Run calls an observer, when given one, with each haptic step and each
// frame. The frames it sees are the pure composites that frames/ holds.

#include <Eigen/Geometry>

#include "superz/devices/force_safety.h"
#include "superz/render/image.h"
#include "superz/sim/haptic_step.h"

namespace superz {

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /** Before the first step: the frames the run will render and their period, s. */
  virtual void Start(long num_frames, double frame_period) = 0;
  /** A haptic step's record, the one haptics.csv writes. */
  virtual void HapticStep(const HapticRecord& record) = 0;
  /** Frame `frame` at time t, s, was rendered into `image` with the probe at X_WP (mm, W);
   * `counters` as they stand after the frame's steps (null without a device). */
  virtual void Frame(long frame, double t, const Image& image, const Eigen::Isometry3d& X_WP,
                     const DeviceCounters* counters) = 0;
};

}  // namespace superz
