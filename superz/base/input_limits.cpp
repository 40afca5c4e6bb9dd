#include "superz/base/input_limits.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>

#include "superz/base/check.h"

namespace superz {
namespace {

/** A positive whole number, digits or 1e9 notation ("4294967296", "2e9"). */
std::optional<std::uint64_t> ParseCount(const char* text) {
  const char* end = text + std::strlen(text);
  std::uint64_t exact = 0;
  const auto digits = std::from_chars(text, end, exact);
  if (digits.ec == std::errc() && digits.ptr == end)  // digits alone: exact beyond 2^53
    return exact >= 1 ? std::optional(exact) : std::nullopt;
  double value = 0;
  const auto result = std::from_chars(text, end, value);
  if (result.ec != std::errc() || result.ptr != end || !(value >= 1) ||
      !(value < 18446744073709551616.0) || value != std::floor(value))
    return std::nullopt;
  return std::uint64_t(value);
}

void Read(const char* variable, std::uint64_t* cap) {
  const char* text = std::getenv(variable);
  if (!text) return;
  const auto value = ParseCount(text);
  if (!value)
    throw InputError(std::string(variable) + ": found '" + text +
                     "', expected a whole number >= 1 (such as 1000000 or 1e6)");
  *cap = *value;
}

void Read(const char* variable, double* cap) {
  const char* text = std::getenv(variable);
  if (!text) return;
  const char* end = text + std::strlen(text);
  double value = 0;
  const auto result = std::from_chars(text, end, value);
  if (result.ec != std::errc() || result.ptr != end || !std::isfinite(value) || !(value > 0))
    throw InputError(std::string(variable) + ": found '" + text +
                     "', expected a finite number of seconds > 0");
  *cap = value;
}

}  // namespace

InputLimits InputLimits::FromEnvironment() {
  InputLimits limits;
  Read("SUPERZ_MAX_VOXELS", &limits.max_voxels);
  Read("SUPERZ_MAX_VOLUME_BYTES", &limits.max_volume_bytes);
  Read("SUPERZ_MAX_DECOMPRESSED_BYTES", &limits.max_decompressed_bytes);
  Read("SUPERZ_MAX_MESH_VERTICES", &limits.max_mesh_vertices);
  Read("SUPERZ_MAX_MESH_FACES", &limits.max_mesh_faces);
  Read("SUPERZ_MAX_FACE_VERTICES", &limits.max_face_vertices);
  Read("SUPERZ_MAX_MATERIALS", &limits.max_materials);
  Read("SUPERZ_MAX_TRAJECTORY_SAMPLES", &limits.max_trajectory_samples);
  Read("SUPERZ_MAX_DURATION_S", &limits.max_duration_s);
  Read("SUPERZ_MAX_NESTING_DEPTH", &limits.max_nesting_depth);
  Read("SUPERZ_MAX_TEXT_BYTES", &limits.max_text_bytes);
  if (const char* allow = std::getenv("SUPERZ_ALLOW_OUTSIDE_DATA_FILES")) {
    const std::string text = allow;
    if (text != "0" && text != "1")
      throw InputError("SUPERZ_ALLOW_OUTSIDE_DATA_FILES: found '" + text + "', expected 0 or 1");
    limits.allow_outside_data_files = text == "1";
  }
  return limits;
}

const InputLimits& DefaultInputLimits() {
  // A bad variable is reported on every call, not only the first.
  static std::string error;
  static const InputLimits limits = [] {
    try {
      return InputLimits::FromEnvironment();
    } catch (const InputError& e) {
      error = e.what();
      return InputLimits{};
    }
  }();
  if (!error.empty()) throw InputError(error);
  return limits;
}

std::string CapText(const char* variable, std::uint64_t value) {
  return std::string(variable) + " = " + std::to_string(value);
}

std::string CapText(const char* variable, double value) {
  std::ostringstream s;
  s << variable << " = " << value;
  return s.str();
}

}  // namespace superz
