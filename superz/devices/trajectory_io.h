#pragma once
// Reading and writing trajectories: superz CSV and the H3D/HAPI DeviceLog text format.
//
// CSV: a header line naming the columns, in any order: t,x,y,z,qw,qx,qy,qz (required), buttons
// (optional, unsigned integer bit mask), fx,fy,fz (optional, all three). Units s, mm, N; the
// quaternion is R_WD (w first). Rows hold one number per column, comma separated; blank lines are
// skipped. Numbers are read and written locale-independently; written with 9 significant digits.
//
// DeviceLog (HAPI's DeviceLog force effect): a header of space-separated names, e.g.
// "TIME POSITION ORIENTATION", then space-separated rows. TIME 1 value (s); POSITION /
// RAW_POSITION 3 values in metres (HAPI's unit; converted to mm); ORIENTATION / RAW_ORIENTATION
// 4 values, axis x y z and angle (rad); BUTTONS 1 integer; FORCE / RAW_FORCE 3 values (N);
// VELOCITY, RAW_VELOCITY, TORQUE, RAW_TORQUE, ANGULAR_VELOCITY 3 values each, read and ignored.
// The non-raw column wins when both are present.
//
// Checks (each InputError names file:line:column, the value found and what was expected): an
// empty file or one without samples, unknown/duplicate/missing columns, rows with missing or
// extra fields, non-numbers, NaN or Inf, timestamps that do not increase strictly (duplicates
// named as such), and rotations that are not unit: with e = |‖q‖ − 1| (or the axis norm in a
// DeviceLog), e <= kUnitSilentTolerance is normalised silently, e <= kUnitNormaliseTolerance is
// normalised with a warning, larger is rejected.

#include <string>
#include <string_view>
#include <vector>

#include "superz/devices/trajectory.h"

namespace superz {

constexpr double kUnitSilentTolerance = 1e-6;
constexpr double kUnitNormaliseTolerance = 1e-2;
constexpr double kDeviceLogMetresToMm = 1000.0;

/** Reads a CSV or DeviceLog trajectory file (detected from its header line). Warnings (normalised
 * quaternions) are appended to *warnings, or, when warnings is null, reported through the warning
 * channel (base/warnings.h; the first of a file shown, the rest counted). */
Trajectory ReadTrajectory(const std::string& path, std::vector<std::string>* warnings = nullptr);

/** The same from text already in memory; name is used in messages in place of the file name. */
Trajectory ParseTrajectory(std::string_view text, const std::string& name,
                           std::vector<std::string>* warnings = nullptr);

/** "t,x,y,z,qw,qx,qy,qz[,buttons][,fx,fy,fz]\n" */
std::string TrajectoryCsvHeader(bool with_buttons, bool with_force);

/** The most characters one CSV row takes, newline included. */
constexpr std::size_t kMaxCsvRowChars = 12 * 25 + 16;

/** Writes one CSV row (newline included) into out[0, kMaxCsvRowChars); returns its length. No
 * allocation: a recorder may call it in the servo loop. */
std::size_t FormatTrajectoryCsvRow(const TrajectorySample& sample, bool with_buttons,
                                   bool with_force, char* out);

/** The whole trajectory as CSV text (header and rows). */
std::string FormatTrajectoryCsv(const Trajectory& trajectory);
/** Writes FormatTrajectoryCsv to path; throws InputError when the file cannot be written. */
void WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory);

}  // namespace superz
