#include "superz/devices/waypoint_script.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "superz/base/check.h"
#include "superz/base/input_limits.h"
#include "superz/base/source_location.h"
#include "superz/base/text_fields.h"
#include "superz/base/warnings.h"
#include "superz/devices/trajectory.h"
#include "superz/devices/trajectory_io.h"
#include "superz/devices/unit_rotation.h"

namespace superz {
namespace {

std::string_view StripComment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

void ExpectFieldCount(const std::vector<TextField>& fields, std::size_t n, const TextLine& line,
                      const std::string& name, const char* usage) {
  if (fields.size() == n) return;
  const int column = fields.size() > n ? fields[n].column : int(line.text.size()) + 1;
  throw InputError(FileLocation(name, line.number, column) + "'" + std::string(fields[0].text) +
                   "' takes " + std::to_string(n - 1) + " value(s), found " +
                   std::to_string(fields.size() - 1) + "; expected '" + usage + "'");
}

}  // namespace

HandPose WaypointScript::PoseAt(double t) const {
  SUPERZ_DCHECK(!waypoints.empty(), "PoseAt on an empty script");
  HandPose pose;
  if (!(t > waypoints.front().t)) {
    pose.p_W = waypoints.front().p_W;
    pose.R_W = waypoints.front().R_W;
    return pose;
  }
  if (t >= waypoints.back().t) {
    pose.p_W = waypoints.back().p_W;
    pose.R_W = waypoints.back().R_W;
    return pose;
  }
  const auto next = std::upper_bound(waypoints.begin(), waypoints.end(), t,
                                     [](double time, const Waypoint& w) { return time < w.t; });
  const Waypoint& b = *next;
  const Waypoint& a = *(next - 1);
  const double duration = b.t - a.t;
  const double u = (t - a.t) / duration;
  // Minimum jerk (Flash & Hogan): position s(u), speed s'(u)/duration.
  const double s = u * u * u * (10 + u * (-15 + 6 * u));
  const double ds = 30 * u * u * (1 - u) * (1 - u) / duration;
  pose.p_W = a.p_W + s * (b.p_W - a.p_W);
  pose.v_W = ds * (b.p_W - a.p_W);
  pose.R_W = SlerpShortArc(a.R_W, b.R_W, s);
  return pose;
}

Eigen::Vector3d WaypointScript::WorkspaceCentre() const {
  if (workspace_centre_W) return *workspace_centre_W;
  Eigen::Vector3d lo = waypoints.front().p_W, hi = lo;
  for (const Waypoint& w : waypoints) {
    lo = lo.cwiseMin(w.p_W);
    hi = hi.cwiseMax(w.p_W);
  }
  return 0.5 * (lo + hi);
}

WaypointScript ParseWaypointScript(std::string_view text, const std::string& name,
                                   std::vector<std::string>* warnings) {
  std::vector<std::string> local_warnings;
  std::vector<std::string>* sink = warnings ? warnings : &local_warnings;
  WaypointScript script;
  script.name = name;
  int previous_line = 0;
  for (const TextLine& line : SplitLines(text)) {
    const std::vector<TextField> fields = SplitBlankFields(StripComment(line.text));
    if (fields.empty()) continue;
    const std::string_view keyword = fields[0].text;
    auto number = [&](std::size_t i, const char* what) {
      return ParseFiniteNumber(fields[i], what, name, line.number);
    };
    if (keyword == "preset") {
      ExpectFieldCount(fields, 2, line, name, "preset NAME");
      script.preset = std::string(fields[1].text);
    } else if (keyword == "rate") {
      ExpectFieldCount(fields, 2, line, name, "rate HZ");
      script.rate = number(1, "rate");
      if (!(script.rate > 0)) {
        throw InputError(FileLocation(name, line.number, fields[1].column) + "rate " +
                         std::string(fields[1].text) + " must be positive (Hz)");
      }
    } else if (keyword == "seed") {
      ExpectFieldCount(fields, 2, line, name, "seed N");
      const TextField& f = fields[1];
      const auto result =
          std::from_chars(f.text.data(), f.text.data() + f.text.size(), script.seed);
      if (result.ec != std::errc() || result.ptr != f.text.data() + f.text.size()) {
        throw InputError(FileLocation(name, line.number, f.column) +
                         "seed: expected an unsigned integer, found '" + std::string(f.text) + "'");
      }
    } else if (keyword == "tremor") {
      ExpectFieldCount(fields, 2, line, name, "tremor MM");
      script.tremor = number(1, "tremor");
      if (script.tremor < 0) {
        throw InputError(FileLocation(name, line.number, fields[1].column) + "tremor " +
                         std::string(fields[1].text) + " must be >= 0 (mm RMS)");
      }
    } else if (keyword == "centre") {
      ExpectFieldCount(fields, 4, line, name, "centre X Y Z");
      script.workspace_centre_W =
          Eigen::Vector3d(number(1, "centre x"), number(2, "centre y"), number(3, "centre z"));
    } else {
      const char first = keyword.front();
      if (!(std::isdigit(static_cast<unsigned char>(first)) || first == '-' || first == '+' ||
            first == '.')) {
        throw InputError(FileLocation(name, line.number, fields[0].column) + "unknown statement '" +
                         std::string(keyword) +
                         "'; expected preset, rate, seed, tremor, centre or a waypoint 'T X Y Z "
                         "[QW QX QY QZ]'");
      }
      if (fields.size() != 4 && fields.size() != 8) {
        const int column = fields.size() > 8   ? fields[8].column
                           : fields.size() > 4 ? fields[fields.size() - 1].column
                                               : int(line.text.size()) + 1;
        throw InputError(FileLocation(name, line.number, column) + "waypoint has " +
                         std::to_string(fields.size()) +
                         " values; expected 4 (T X Y Z) or 8 (T X Y Z QW QX QY QZ)");
      }
      Waypoint w;
      w.t = number(0, "waypoint time");
      w.p_W = Eigen::Vector3d(number(1, "waypoint x"), number(2, "waypoint y"),
                              number(3, "waypoint z"));
      if (fields.size() == 8) {
        const Eigen::Quaterniond q(number(4, "waypoint qw"), number(5, "waypoint qx"),
                                   number(6, "waypoint qy"), number(7, "waypoint qz"));
        CheckUnitNorm(q.norm(), "waypoint quaternion", name, line.number, fields[4].column,
                      kUnitSilentTolerance, kUnitNormaliseTolerance, sink);
        w.R_W = q.normalized();
      } else if (!script.waypoints.empty()) {
        w.R_W = script.waypoints.back().R_W;
      }
      if (!script.waypoints.empty() && !(w.t > script.waypoints.back().t)) {
        throw InputError(FileLocation(name, line.number, fields[0].column) + "waypoint time " +
                         std::string(fields[0].text) + " is not after the previous one, " +
                         FormatNumber9(script.waypoints.back().t) + " (line " +
                         std::to_string(previous_line) + "); times must increase strictly");
      }
      // A recording steps the haptic loop through the whole span.
      if (!script.waypoints.empty() &&
          !(w.t - script.waypoints.front().t <= DefaultInputLimits().max_duration_s)) {
        throw InputError(
            FileLocation(name, line.number, fields[0].column) + "waypoint time " +
            std::string(fields[0].text) + " is " + FormatNumber9(w.t - script.waypoints.front().t) +
            " s after the first; expected a span of at most " +
            CapText("SUPERZ_MAX_DURATION_S", DefaultInputLimits().max_duration_s) + " s");
      }
      script.waypoints.push_back(w);
      previous_line = line.number;
    }
  }
  if (script.waypoints.empty()) {
    throw InputError(FileLocation(name, 1, 1) +
                     "no waypoints; expected lines 'T X Y Z [QW QX QY QZ]'");
  }
  // Unasked-for warnings go to the channel: the first of this file shown, the rest counted.
  if (!warnings)
    for (const std::string& w : local_warnings) Warn("devices.rotation_normalised:" + name, w);
  return script;
}

WaypointScript ReadWaypointScript(const std::string& path, std::vector<std::string>* warnings) {
  return ParseWaypointScript(ReadTextFile(path, "a waypoint script"), path, warnings);
}

}  // namespace superz
