#pragma once
// Records a trajectory from the virtual device following a scripted hand: what
// `superz record SCENE --out TRAJ.csv` calls, and how scenes/trajectories/*.csv are made.

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "superz/devices/device_dynamics.h"
#include "superz/devices/device_spec.h"
#include "superz/devices/trajectory.h"
#include "superz/devices/waypoint_script.h"

namespace superz {

struct RecordOptions {
  double rate = 250;                                  // Hz, rows recorded; must divide haptic_rate
  double haptic_rate = 1000;                          // Hz, servo and physics rate
  std::uint64_t seed = 1;                             // tremor seed
  double tremor = 0.03;                               // mm RMS per axis
  std::optional<Eigen::Vector3d> workspace_centre_W;  // mm; default the script's
  HandParams hand;

  /** rate, seed, tremor and centre as the script's statements (or their defaults) give them. */
  static RecordOptions FromScript(const WaypointScript& script);
};

/** Runs a VirtualDevice of the preset at haptic_rate, its hand target the script's
 * minimum-jerk path plus seeded tremor, no force commanded, and records the sensed device pose
 * (quantised encoders, as a real recording) at rate, from the script's first time to its last.
 * Timing-free and seeded: the same inputs give the same trajectory bit for bit. Throws
 * InputError when rate does not divide haptic_rate. */
Trajectory RecordScript(const WaypointScript& script, const DevicePreset& preset,
                        const RecordOptions& options);
/** The same with the preset and options named in the script. */
Trajectory RecordScript(const WaypointScript& script);

}  // namespace superz
