// Raw voxels with a JSON sidecar: FILE.raw beside FILE.raw.json holding
//   {"dims": [nx, ny, nz], "spacing": [sx, sy, sz], "origin": [ox, oy, oz],
//    "type": "uint8" | "uint16" | "int16" | "float32", "endian": "little" | "big"}
// spacing (mm, default 1), origin (mm, default 0) and endian (default little) may be left out.

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "superz/base/input_file.h"
#include "superz/base/nesting_depth.h"
#include "superz/geometry/internal/volume_reader.h"

namespace superz {
namespace {

using nlohmann::json;

std::string Shown(const json& value) {
  std::string s = value.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

void ReadTriple(const std::filesystem::path& sidecar, const json& array, int index, const char* key,
                double out[3], const char* expected) {
  const json& v = array[std::size_t(index)];
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    ThrowVolumeError(sidecar, key, Shown(array), expected);
  for (int a = 0; a < 3; ++a) out[a] = v[a].get<double>();
}

void ReadTriple(const std::filesystem::path& sidecar, const json& doc, const char* key,
                double fallback, double out[3]) {
  if (!doc.contains(key)) {
    out[0] = out[1] = out[2] = fallback;
    return;
  }
  const json& v = doc[key];
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    ThrowVolumeError(sidecar, key, Shown(v), "an array of 3 numbers");
  for (int a = 0; a < 3; ++a) out[a] = v[a].get<double>();
}

// "direction": [[i axis], [j axis], [k axis]], each the world (RAS) direction of one index axis.
void ReadDirection(const std::filesystem::path& sidecar, const json& doc, GridGeometry& g) {
  if (!doc.contains("direction")) return;
  const json& v = doc["direction"];
  const char* expected = "3 arrays of 3 numbers: the world directions of the i, j and k axes";
  if (!v.is_array() || v.size() != 3) ThrowVolumeError(sidecar, "direction", Shown(v), expected);
  Eigen::Matrix3d direction;
  for (int c = 0; c < 3; ++c) {
    double axis[3];
    ReadTriple(sidecar, v, c, "direction", axis, expected);
    direction.col(c) = Eigen::Vector3d(axis[0], axis[1], axis[2]);
  }
  SetDirection(sidecar, "direction", direction, g);
}

}  // namespace

DecodedVolume ReadRaw(const std::filesystem::path& path, const VolumeLoadOptions& options,
                      bool with_data) {
  RequireFile(path);
  std::filesystem::path sidecar = path;
  sidecar += ".json";
  const std::string text = ReadRegularFile(
      sidecar, "a JSON sidecar beside the .raw file (dims, spacing, origin, type, endian)",
      options.limits.max_text_bytes);
  const std::size_t max_depth = options.limits.max_nesting_depth;
  if (const NestingDepth n = JsonNesting(text, max_depth); n.depth > max_depth)
    ThrowVolumeError(sidecar, "json",
                     "nesting deeper than " + std::to_string(max_depth) + " levels at line " +
                         std::to_string(n.line) + ", column " + std::to_string(n.column),
                     "at most " + CapText("SUPERZ_MAX_NESTING_DEPTH", max_depth) + " levels");
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    ThrowVolumeError(sidecar, "json", std::string("a syntax error (") + e.what() + ")",
                     "a JSON object");
  }
  if (!doc.is_object()) ThrowVolumeError(sidecar, "json", Shown(doc), "a JSON object");

  if (!doc.contains("dims"))
    ThrowVolumeError(sidecar, "dims", "no such key", "an array of 3 positive integers");
  const json& d = doc["dims"];
  std::int64_t dims[3];
  if (!d.is_array() || d.size() != 3)
    ThrowVolumeError(sidecar, "dims", Shown(d), "an array of 3 positive integers");
  for (int a = 0; a < 3; ++a) {
    if (!d[a].is_number_integer())
      ThrowVolumeError(sidecar, "dims", Shown(d), "an array of 3 positive integers");
    dims[a] = d[a].get<std::int64_t>();
  }

  DecodedVolume volume;
  volume.info.format = "raw";
  const std::string type = doc.contains("type") && doc["type"].is_string()
                               ? doc["type"].get<std::string>()
                               : (doc.contains("type") ? Shown(doc["type"]) : "");
  if (type == "uint8")
    volume.type = VoxelType::kUint8;
  else if (type == "uint16")
    volume.type = VoxelType::kUint16;
  else if (type == "int16")
    volume.type = VoxelType::kInt16;
  else if (type == "float32")
    volume.type = VoxelType::kFloat32;
  else
    ThrowVolumeError(sidecar, "type", type.empty() ? "no such key" : "'" + type + "'",
                     "one of uint8, uint16, int16, float32");
  volume.info.data_type = ToString(volume.type);

  bool big_endian = false;
  if (doc.contains("endian")) {
    const json& e = doc["endian"];
    if (e == "big")
      big_endian = true;
    else if (e != "little")
      ThrowVolumeError(sidecar, "endian", Shown(e), "\"little\" or \"big\"");
  }
  const std::size_t bytes =
      CheckedPayloadBytes(sidecar, "dims", dims, VoxelSize(volume.type), options);
  double spacing[3], origin[3];
  ReadTriple(sidecar, doc, "spacing", 1.0, spacing);
  CheckSpacing(sidecar, "spacing", spacing);
  ReadTriple(sidecar, doc, "origin", 0.0, origin);
  GridGeometry& g = volume.info.geometry;
  g.dims = Eigen::Vector3i(int(dims[0]), int(dims[1]), int(dims[2]));
  g.spacing = Eigen::Vector3d(spacing[0], spacing[1], spacing[2]);
  g.origin = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  if (!g.origin.allFinite())
    ThrowVolumeError(sidecar, "origin", "a non-finite origin", "finite numbers (mm)");
  ReadDirection(sidecar, doc, g);

  const std::uintmax_t size = std::filesystem::file_size(path);
  if (size != bytes)
    ThrowVolumeError(path, "data", std::to_string(size) + " bytes",
                     std::to_string(bytes) + " bytes (dims " + std::to_string(dims[0]) + " x " +
                         std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + " x " +
                         std::to_string(VoxelSize(volume.type)) + "-byte " + type + ")");
  if (!with_data) return volume;
  volume.bytes.resize(bytes);
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(volume.bytes.data()), std::streamsize(bytes));
  if (std::size_t(in.gcount()) != bytes)
    ThrowVolumeError(path, "data", std::to_string(in.gcount()) + " bytes read",
                     std::to_string(bytes) + " bytes");
  if (big_endian == HostIsLittleEndian()) SwapBytes(volume.bytes, VoxelSize(volume.type));
  return volume;
}

}  // namespace superz
