#include "superz/devices/trajectory_io.h"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>

#include "superz/base/check.h"
#include "superz/base/input_limits.h"
#include "superz/base/output_file.h"
#include "superz/base/source_location.h"
#include "superz/base/text_fields.h"
#include "superz/base/warnings.h"
#include "superz/devices/unit_rotation.h"

namespace superz {
namespace {

// What a column of a file means once parsed.
enum Role : int {
  kTime,
  kX,
  kY,
  kZ,
  kQw,
  kQx,
  kQy,
  kQz,
  kButtons,
  kFx,
  kFy,
  kFz,
  kAxisX,
  kAxisY,
  kAxisZ,
  kAngle,  // DeviceLog orientation, axis-angle
  kNumRoles,
  kIgnore = -1,
};

struct Column {
  Role role = kIgnore;
  std::string name;  // for messages
  double scale = 1;  // applied to the parsed value (DeviceLog metres to mm)
};

// The layout of a file: its columns and how rows are split.
struct Layout {
  std::vector<Column> columns;
  bool csv = true;
  bool has_buttons = false;
  bool has_force = false;
  bool has_quaternion = false;
  bool has_axis_angle = false;
};

const char* kCsvRequired[] = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
const char* kCsvExpected = "t,x,y,z,qw,qx,qy,qz, optionally buttons and fx,fy,fz";

Layout ParseCsvHeader(const TextLine& line, const std::string& name) {
  static const std::pair<const char*, Role> kNames[] = {
      {"t", kTime},          {"x", kX},   {"y", kY},   {"z", kZ},
      {"qw", kQw},           {"qx", kQx}, {"qy", kQy}, {"qz", kQz},
      {"buttons", kButtons}, {"fx", kFx}, {"fy", kFy}, {"fz", kFz}};
  Layout layout;
  std::array<int, kNumRoles> seen;
  seen.fill(0);
  for (const TextField& field : SplitCommaFields(line.text)) {
    Role role = kIgnore;
    for (const auto& [column_name, r] : kNames) {
      if (field.text == column_name) role = r;
    }
    if (role == kIgnore) {
      throw InputError(FileLocation(name, line.number, field.column) + "unknown column '" +
                       std::string(field.text) + "'; expected " + kCsvExpected);
    }
    if (seen[role]) {
      throw InputError(FileLocation(name, line.number, field.column) + "column '" +
                       std::string(field.text) + "' appears twice (first at column " +
                       std::to_string(seen[role]) + ")");
    }
    seen[role] = field.column;
    layout.columns.push_back({role, std::string(field.text), 1.0});
  }
  for (int r = kTime; r <= kQz; ++r) {
    if (!seen[r]) {
      throw InputError(FileLocation(name, line.number, 1) + "header lacks column '" +
                       kCsvRequired[r] + "'; expected " + kCsvExpected);
    }
  }
  const int forces = (seen[kFx] > 0) + (seen[kFy] > 0) + (seen[kFz] > 0);
  if (forces != 0 && forces != 3) {
    throw InputError(FileLocation(name, line.number, 1) +
                     "force columns must be all of fx,fy,fz or none; found " +
                     std::to_string(forces) + " of them");
  }
  layout.has_buttons = seen[kButtons] > 0;
  layout.has_force = forces == 3;
  layout.has_quaternion = true;
  return layout;
}

Layout ParseDeviceLogHeader(const TextLine& line, const std::string& name) {
  struct Entry {
    const char* name;
    int width;
    Role first;  // role of the first value (the rest follow), kIgnore: read and dropped
    double scale;
    int priority;  // 2: preferred, 1: raw fallback
  };
  static const Entry kEntries[] = {
      {"TIME", 1, kTime, 1.0, 2},
      {"POSITION", 3, kX, kDeviceLogMetresToMm, 2},
      {"RAW_POSITION", 3, kX, kDeviceLogMetresToMm, 1},
      {"ORIENTATION", 4, kAxisX, 1.0, 2},
      {"RAW_ORIENTATION", 4, kAxisX, 1.0, 1},
      {"BUTTONS", 1, kButtons, 1.0, 2},
      {"FORCE", 3, kFx, 1.0, 2},
      {"RAW_FORCE", 3, kFx, 1.0, 1},
      {"VELOCITY", 3, kIgnore, 1.0, 0},
      {"RAW_VELOCITY", 3, kIgnore, 1.0, 0},
      {"ANGULAR_VELOCITY", 3, kIgnore, 1.0, 0},
      {"TORQUE", 3, kIgnore, 1.0, 0},
      {"RAW_TORQUE", 3, kIgnore, 1.0, 0},
  };
  Layout layout;
  layout.csv = false;
  std::vector<const Entry*> entries;
  std::array<int, kNumRoles> best;
  best.fill(0);
  for (const TextField& field : SplitBlankFields(line.text)) {
    const Entry* found = nullptr;
    for (const Entry& e : kEntries) {
      if (field.text == e.name) found = &e;
    }
    if (!found) {
      throw InputError(FileLocation(name, line.number, field.column) +
                       "unknown DeviceLog column '" + std::string(field.text) +
                       "'; expected TIME, POSITION, ORIENTATION, BUTTONS, FORCE, VELOCITY, "
                       "TORQUE (or their RAW_ forms)");
    }
    for (const Entry* e : entries) {
      if (e == found) {
        throw InputError(FileLocation(name, line.number, field.column) + "column '" +
                         std::string(field.text) + "' appears twice");
      }
    }
    entries.push_back(found);
    if (found->first != kIgnore) best[found->first] = std::max(best[found->first], found->priority);
  }
  for (const Entry* e : entries) {
    const bool used = e->first != kIgnore && e->priority == best[e->first];
    for (int k = 0; k < e->width; ++k) {
      Column c;
      c.role = used ? Role(e->first + k) : kIgnore;
      c.name = e->name;
      if (e->width > 1) c.name.append("[").append(std::to_string(k)).append("]");
      c.scale = e->scale;
      layout.columns.push_back(c);
    }
  }
  if (!best[kTime] || !best[kX]) {
    throw InputError(FileLocation(name, line.number, 1) + "DeviceLog header '" +
                     std::string(line.text) + "' lacks " + (best[kTime] ? "POSITION" : "TIME") +
                     "; expected at least TIME and POSITION (or RAW_POSITION)");
  }
  layout.has_buttons = best[kButtons] > 0;
  layout.has_force = best[kFx] > 0;
  layout.has_axis_angle = best[kAxisX] > 0;
  return layout;
}

double ParseNumber(const TextField& f, const Column& c, const std::string& name, int line) {
  return ParseFiniteNumber(f, "column '" + c.name + "'", name, line) * c.scale;
}

std::uint32_t ParseButtons(const TextField& f, const Column& c, const std::string& name, int line) {
  std::uint32_t v = 0;
  const char* last = f.text.data() + f.text.size();
  const auto result = std::from_chars(f.text.data(), last, v);
  if (f.text.empty() || result.ec != std::errc() || result.ptr != last) {
    throw InputError(FileLocation(name, line, f.column) + "column '" + c.name +
                     "': expected an unsigned integer bit mask, found '" + std::string(f.text) +
                     "'");
  }
  return v;
}

void CheckUnit(double norm, const char* what, const std::string& name, int line, int column,
               std::vector<std::string>* warnings) {
  CheckUnitNorm(norm, what, name, line, column, kUnitSilentTolerance, kUnitNormaliseTolerance,
                warnings);
}

Trajectory ParseRows(const std::vector<TextLine>& lines, std::size_t first_row,
                     const Layout& layout, const std::string& name,
                     std::vector<std::string>* warnings) {
  const InputLimits& limits = DefaultInputLimits();
  Trajectory trajectory;
  int previous_line = 0, first_line = 0;
  int rotation_column = 1;
  std::array<double, kNumRoles> values;
  for (std::size_t li = first_row; li < lines.size(); ++li) {
    const TextLine& line = lines[li];
    if (IsBlank(line.text)) continue;
    const std::vector<TextField> fields =
        layout.csv ? SplitCommaFields(line.text) : SplitBlankFields(line.text);
    const std::size_t expected = layout.columns.size();
    if (fields.size() < expected) {
      throw InputError(FileLocation(name, line.number, int(line.text.size()) + 1) + "row has " +
                       std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(expected) + " (missing '" +
                       layout.columns[fields.size()].name + "')");
    }
    if (fields.size() > expected) {
      throw InputError(FileLocation(name, line.number, fields[expected].column) + "row has " +
                       std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(expected) + " (extra field '" +
                       std::string(fields[expected].text) + "')");
    }
    values.fill(0);
    TrajectorySample s;
    for (std::size_t k = 0; k < expected; ++k) {
      const Column& c = layout.columns[k];
      if (c.role == kButtons) {
        s.buttons = ParseButtons(fields[k], c, name, line.number);
        continue;
      }
      const double v = ParseNumber(fields[k], c, name, line.number);
      if (c.role == kIgnore) continue;
      values[c.role] = v;
      if (c.role == kQw || c.role == kAxisX) rotation_column = fields[k].column;
    }
    s.t = values[kTime];
    if (!trajectory.empty() && !(s.t > trajectory.t.back())) {
      const int column = fields[0].column;
      if (s.t == trajectory.t.back()) {
        throw InputError(FileLocation(name, line.number, column) + "duplicate timestamp " +
                         FormatNumber9(s.t) + " (line " + std::to_string(previous_line) +
                         " has the same); timestamps must increase strictly");
      }
      throw InputError(FileLocation(name, line.number, column) + "timestamp " + FormatNumber9(s.t) +
                       " is before the previous one, " + FormatNumber9(trajectory.t.back()) +
                       " (line " + std::to_string(previous_line) +
                       "); timestamps must increase strictly");
    }
    // Caps: a replay steps the haptic loop through the whole span (1e6 s is 1e9 steps at 1 kHz).
    if (!trajectory.empty() && !(s.t - trajectory.t.front() <= limits.max_duration_s)) {
      throw InputError(FileLocation(name, line.number, fields[0].column) + "timestamp " +
                       FormatNumber9(s.t) + " is " + FormatNumber9(s.t - trajectory.t.front()) +
                       " s after the first (line " + std::to_string(first_line) +
                       "); expected a span of at most " +
                       CapText("SUPERZ_MAX_DURATION_S", limits.max_duration_s) + " s");
    }
    if (trajectory.t.size() >= limits.max_trajectory_samples) {
      throw InputError(FileLocation(name, line.number, 1) + "more than " +
                       std::to_string(limits.max_trajectory_samples) +
                       " samples; expected at most " +
                       CapText("SUPERZ_MAX_TRAJECTORY_SAMPLES", limits.max_trajectory_samples));
    }
    if (trajectory.empty()) first_line = line.number;
    s.p_WD = Eigen::Vector3d(values[kX], values[kY], values[kZ]);
    if (layout.has_quaternion) {
      Eigen::Quaterniond q(values[kQw], values[kQx], values[kQy], values[kQz]);
      CheckUnit(q.norm(), "quaternion (qw,qx,qy,qz)", name, line.number, rotation_column, warnings);
      s.R_WD = q.normalized();
    } else if (layout.has_axis_angle) {
      const Eigen::Vector3d axis(values[kAxisX], values[kAxisY], values[kAxisZ]);
      if (values[kAngle] != 0) {
        CheckUnit(axis.norm(), "ORIENTATION axis", name, line.number, rotation_column, warnings);
        s.R_WD = Eigen::Quaterniond(Eigen::AngleAxisd(values[kAngle], axis.normalized()));
      }
    }
    s.f_W = Eigen::Vector3d(values[kFx], values[kFy], values[kFz]);
    trajectory.AddSample(s, layout.has_buttons, layout.has_force);
    previous_line = line.number;
  }
  return trajectory;
}

}  // namespace

Trajectory ParseTrajectory(std::string_view text, const std::string& name,
                           std::vector<std::string>* warnings) {
  std::vector<std::string> local_warnings;
  std::vector<std::string>* sink = warnings ? warnings : &local_warnings;
  const std::vector<TextLine> lines = SplitLines(text);
  std::size_t header = 0;
  while (header < lines.size() && IsBlank(lines[header].text)) ++header;
  if (header == lines.size()) {
    throw InputError(FileLocation(name, 1, 1) +
                     "empty file; expected a header line such as 't,x,y,z,qw,qx,qy,qz' (CSV) or "
                     "'TIME POSITION ORIENTATION' (DeviceLog)");
  }
  const TextLine& head = lines[header];
  const std::string_view first = TrimField({head.text, 1}).text;
  Layout layout;
  if (head.text.find(',') != std::string_view::npos || first.substr(0, 1) == "t") {
    layout = ParseCsvHeader(head, name);
  } else if (first.substr(0, 4) == "TIME" || first.substr(0, 3) == "RAW" ||
             first.substr(0, 8) == "POSITION") {
    layout = ParseDeviceLogHeader(head, name);
  } else {
    throw InputError(FileLocation(name, head.number, 1) + "header '" + std::string(head.text) +
                     "' is neither CSV ('t,x,y,z,qw,qx,qy,qz', ...) nor DeviceLog "
                     "('TIME POSITION ...')");
  }
  Trajectory trajectory = ParseRows(lines, header + 1, layout, name, sink);
  if (trajectory.empty()) {
    throw InputError(FileLocation(name, head.number + 1, 1) +
                     "no samples after the header; expected at least one row");
  }
  // Unasked-for warnings go to the channel: the first of this file shown, the rest counted.
  if (!warnings)
    for (const std::string& w : local_warnings) Warn("devices.rotation_normalised:" + name, w);
  return trajectory;
}

Trajectory ReadTrajectory(const std::string& path, std::vector<std::string>* warnings) {
  return ParseTrajectory(ReadTextFile(path, "a trajectory file"), path, warnings);
}

std::string TrajectoryCsvHeader(bool with_buttons, bool with_force) {
  std::string header = "t,x,y,z,qw,qx,qy,qz";
  if (with_buttons) header += ",buttons";
  if (with_force) header += ",fx,fy,fz";
  return header + "\n";
}

std::size_t FormatTrajectoryCsvRow(const TrajectorySample& s, bool with_buttons, bool with_force,
                                   char* out) {
  char* p = out;
  char* const end = out + kMaxCsvRowChars;
  auto number = [&](double v, bool comma) {
    if (comma) *p++ = ',';
    p = std::to_chars(p, end, v, std::chars_format::general, 9).ptr;
  };
  number(s.t, false);
  number(s.p_WD.x(), true);
  number(s.p_WD.y(), true);
  number(s.p_WD.z(), true);
  number(s.R_WD.w(), true);
  number(s.R_WD.x(), true);
  number(s.R_WD.y(), true);
  number(s.R_WD.z(), true);
  if (with_buttons) {
    *p++ = ',';
    p = std::to_chars(p, end, s.buttons).ptr;
  }
  if (with_force) {
    number(s.f_W.x(), true);
    number(s.f_W.y(), true);
    number(s.f_W.z(), true);
  }
  *p++ = '\n';
  return std::size_t(p - out);
}

std::string FormatTrajectoryCsv(const Trajectory& trajectory) {
  std::string text = TrajectoryCsvHeader(trajectory.has_buttons(), trajectory.has_force());
  std::array<char, kMaxCsvRowChars> row;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const std::size_t n = FormatTrajectoryCsvRow(
        trajectory.StoredSample(i), trajectory.has_buttons(), trajectory.has_force(), row.data());
    text.append(row.data(), n);
  }
  return text;
}

void WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomically(path, FormatTrajectoryCsv(trajectory));
}

}  // namespace superz
