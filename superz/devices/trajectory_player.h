#pragma once
// Replays a recorded trajectory as a haptic device, on the simulated clock (bit-reproducible).

#include <string>

#include "superz/devices/device_dynamics.h"
#include "superz/devices/haptic_device.h"
#include "superz/devices/trajectory.h"
#include "superz/devices/virtual_device.h"

namespace superz {

/** kinematic: the pose is imposed (forces are checked and reported but move nothing);
 * dynamic: the trajectory is the virtual hand's target and the simulated device (the preset's
 * mass, physical damping, ...) follows it, pushed back by the commanded forces.
 * A NaN/Inf sample (readers reject them; a trajectory built in code may hold one) is a sensed
 * pose in kinematic mode, so HapticDevice keeps the last good pose and counts a nan_poses; in
 * dynamic mode it is a hand target, ignored and counted in bad_targets (see VirtualDevice). */
enum class ReplayMode { kKinematic, kDynamic };
/** "kinematic" | "dynamic"; throws InputError naming the value otherwise. */
ReplayMode ParseReplayMode(const std::string& name);
std::string ToString(ReplayMode mode);

struct PlayerOptions {
  ReplayMode mode = ReplayMode::kKinematic;
  double speed = 1;  // trajectory seconds per device second; negative plays backwards
  bool loop = false;
  VirtualDeviceOptions device;  // spec and safety in both modes, the mechanism in dynamic mode
};

class TrajectoryPlayer final : public HapticDevice {
 public:
  /** Throws InputError when the trajectory is empty. */
  TrajectoryPlayer(Trajectory trajectory, const PlayerOptions& options);

  /** Moves the playhead to trajectory time t (s), clamped to its range (wrapped when looping).
   * In dynamic mode the device is put at rest at the new pose. */
  void Seek(double t);
  void set_speed(double speed) { speed_ = speed; }
  void set_loop(bool loop) { loop_ = loop; }
  double speed() const { return speed_; }
  bool loop() const { return loop_; }
  ReplayMode mode() const { return mode_; }
  /** Trajectory time (s) of the current pose. */
  double playhead() const { return playhead_; }
  /** True once a non-looping replay has reached its end (its start when playing backwards). */
  bool finished() const;
  /** The trajectory's sample at the playhead (the hand target in dynamic mode). */
  const TrajectorySample& target() const { return target_; }
  const Trajectory& trajectory() const { return trajectory_; }
  /** The simulated mechanism (dynamic mode). */
  const DeviceDynamics& dynamics() const { return dynamics_; }

 protected:
  void DoOpen(DeviceState* state) override;
  bool DoStep(double T, const Eigen::Vector3d& f_W, const Eigen::Vector3d& tau_W,
              DeviceState* state, DeviceCounters* counters) override;

 private:
  double Wrap(double t) const;
  void Sense(DeviceState* state) const;

  Trajectory trajectory_;
  ReplayMode mode_;
  double speed_;
  bool loop_;
  double playhead_;
  TrajectorySample target_;
  DeviceDynamics dynamics_;
};

}  // namespace superz
