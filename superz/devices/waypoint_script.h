#pragma once
// Scripted hand motion: timed waypoints joined by minimum-jerk paths, read from a text file.
//
// Format (one statement a line; '#' starts a comment; blank lines are skipped):
//   preset NAME        device preset to record with (touch | falcon | omega3), default touch
//   rate HZ            rows written per second, must divide the 1 kHz haptic rate, default 250
//   seed N             seed of the hand's tremor noise (unsigned integer), default 1
//   tremor MM          RMS tremor per axis (mm), 0 for none, default 0.03
//   centre X Y Z       workspace centre in W (mm), default the middle of the waypoints' box
//   T X Y Z [QW QX QY QZ]
//                      a waypoint: time (s, strictly increasing), hand position in W (mm) and
//                      optionally the probe rotation R_WP (unit quaternion, w first; a missing
//                      one repeats the previous waypoint's, identity at the start)
// Between waypoints the hand moves on the minimum-jerk profile s(u) = 10u³ − 15u⁴ + 6u⁵ (at rest
// at every waypoint; two equal positions hold), rotation slerped by the same s. Quaternion norms
// follow the trajectory readers' tolerance (devices/trajectory_io.h).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace superz {

struct Waypoint {
  double t = 0;                                             // s
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();            // mm
  Eigen::Quaterniond R_W = Eigen::Quaterniond::Identity();  // unit
};

/** Where the scripted hand is at one time. */
struct HandPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // mm
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // mm/s
  Eigen::Quaterniond R_W = Eigen::Quaterniond::Identity();
};

struct WaypointScript {
  std::string name;  // the file it came from, for messages
  std::vector<Waypoint> waypoints;
  std::string preset = "touch";
  double rate = 250;                                  // Hz
  std::uint64_t seed = 1;                             // tremor seed
  double tremor = 0.03;                               // mm RMS per axis
  std::optional<Eigen::Vector3d> workspace_centre_W;  // mm

  double start_time() const { return waypoints.front().t; }
  double end_time() const { return waypoints.back().t; }
  /** The minimum-jerk hand pose at time t (s), clamped to the script's time range. */
  HandPose PoseAt(double t) const;
  /** The middle of the waypoints' bounding box, or the centre statement when given. */
  Eigen::Vector3d WorkspaceCentre() const;
};

/** Throws InputError naming file:line:column, the value found and what was expected: unknown
 * statements, wrong field counts, non-numbers, NaN/Inf, times that do not increase, non-unit
 * quaternions, a non-positive rate, a negative tremor, or no waypoint at all. Nearly unit
 * quaternions are normalised with a warning, appended to *warnings or, when it is null, reported
 * through the warning channel (base/warnings.h). */
WaypointScript ParseWaypointScript(std::string_view text, const std::string& name,
                                   std::vector<std::string>* warnings = nullptr);
WaypointScript ReadWaypointScript(const std::string& path,
                                  std::vector<std::string>* warnings = nullptr);

}  // namespace superz
