#include "superz/geometry/internal/volume_reader.h"

#include <bit>
#include <climits>
#include <cmath>
#include <sstream>
#include <utility>

#include <zlib.h>

#include <algorithm>

#include "superz/base/check.h"
#include "superz/base/input_file.h"
#include "superz/base/warnings.h"

namespace superz {

std::size_t VoxelSize(VoxelType type) {
  switch (type) {
    case VoxelType::kUint8:
    case VoxelType::kInt8:
      return 1;
    case VoxelType::kUint16:
    case VoxelType::kInt16:
      return 2;
    case VoxelType::kUint32:
    case VoxelType::kInt32:
    case VoxelType::kFloat32:
      return 4;
    case VoxelType::kFloat64:
      return 8;
  }
  return 1;
}

std::string ToString(VoxelType type) {
  switch (type) {
    case VoxelType::kUint8:
      return "uint8";
    case VoxelType::kInt8:
      return "int8";
    case VoxelType::kUint16:
      return "uint16";
    case VoxelType::kInt16:
      return "int16";
    case VoxelType::kUint32:
      return "uint32";
    case VoxelType::kInt32:
      return "int32";
    case VoxelType::kFloat32:
      return "float32";
    case VoxelType::kFloat64:
      return "float64";
  }
  return "unknown";
}

void ThrowVolumeError(const std::filesystem::path& path, std::string_view field,
                      std::string_view found, std::string_view expected) {
  std::string message = path.string();
  message += ": ";
  message += field;
  message += ": found ";
  message += found;
  message += ", expected ";
  message += expected;
  throw InputError(message);
}

void RequireFile(const std::filesystem::path& path) { RequireRegularFile(path, "a volume file"); }

std::size_t CheckedPayloadBytes(const std::filesystem::path& path, std::string_view field,
                                const std::int64_t dims[3], std::size_t voxel_size,
                                const VolumeLoadOptions& options) {
  std::ostringstream shown;
  shown << dims[0] << " x " << dims[1] << " x " << dims[2];
  for (int a = 0; a < 3; ++a)
    if (dims[a] < 1 || dims[a] > INT_MAX)
      ThrowVolumeError(path, field, shown.str(),
                       "three dimensions, each between 1 and " + std::to_string(INT_MAX));
  std::uint64_t voxels = 1;
  bool overflow = false;
  for (int a = 0; a < 3; ++a)
    overflow = overflow || __builtin_mul_overflow(voxels, std::uint64_t(dims[a]), &voxels);
  if (overflow || voxels > options.limits.max_voxels)
    ThrowVolumeError(
        path, field,
        shown.str() + (overflow ? " voxels (the count overflows 64 bits)"
                                : " = " + std::to_string(voxels) + " voxels"),
        "at most " + CapText("SUPERZ_MAX_VOXELS", options.limits.max_voxels) + " voxels");
  std::uint64_t bytes = 0;
  overflow = __builtin_mul_overflow(voxels, std::uint64_t(voxel_size), &bytes);
  if (overflow || bytes > options.limits.max_volume_bytes || bytes > std::uint64_t(SIZE_MAX))
    ThrowVolumeError(
        path, field,
        shown.str() + " voxels of " + std::to_string(voxel_size) +
            " bytes = " + (overflow ? "more than 2^64" : std::to_string(bytes)) + " bytes",
        "a payload of at most " +
            CapText("SUPERZ_MAX_VOLUME_BYTES", options.limits.max_volume_bytes) + " bytes");
  return std::size_t(bytes);
}

void CheckPayloadFits(const std::filesystem::path& path, std::uintmax_t offset, std::size_t bytes) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) ThrowVolumeError(path, "file", error.message(), "a readable file");
  const std::uintmax_t has = size > offset ? size - offset : 0;
  if (has < bytes)
    ThrowVolumeError(path, "data", std::to_string(has) + " bytes of voxels",
                     std::to_string(bytes) + " bytes as the header says (the file is truncated: " +
                         std::to_string(size) + " bytes, " + std::to_string(offset) +
                         " of them header)");
}

std::vector<unsigned char> ReadPayload(const std::filesystem::path& path, gzFile file,
                                       std::size_t bytes, std::uint64_t inflated_before,
                                       const VolumeLoadOptions& options) {
  const bool plain = gzdirect(file) != 0;
  // Plain: measured already, read at once. Gzip: a chunk at a time, as far as the stream goes.
  const std::size_t chunk = plain ? bytes : std::size_t(16) << 20;
  std::vector<unsigned char> out;
  std::uint64_t inflated = inflated_before;
  while (out.size() < bytes) {
    const std::size_t want = std::min(chunk, bytes - out.size());
    if (!plain && inflated + want > options.limits.max_decompressed_bytes)
      ThrowVolumeError(
          path, "data",
          "a gzip stream inflating to more than " +
              std::to_string(options.limits.max_decompressed_bytes) + " bytes",
          "at most " +
              CapText("SUPERZ_MAX_DECOMPRESSED_BYTES", options.limits.max_decompressed_bytes) +
              " bytes");
    const std::size_t at = out.size();
    out.resize(at + want);
    std::size_t got = 0;
    while (got < want) {
      const unsigned step = unsigned(std::min<std::size_t>(want - got, std::size_t(1) << 30));
      const int n = gzread(file, out.data() + at + got, step);
      if (n < 0)
        ThrowVolumeError(path, "data", "a read error (corrupt gzip?)", "readable voxel data");
      if (n == 0)
        ThrowVolumeError(path, "data", std::to_string(at + got) + " bytes of voxels",
                         std::to_string(bytes) + " bytes as the header says (the " +
                             (plain ? "file" : "gzip stream") + " is truncated)");
      got += std::size_t(n);
    }
    inflated += want;
  }
  return out;
}

void CheckSpacing(const std::filesystem::path& path, std::string_view field,
                  const double spacing[3]) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(spacing[a]) || !(spacing[a] > 0.0)) {
      std::ostringstream shown;
      shown << spacing[0] << " " << spacing[1] << " " << spacing[2];
      ThrowVolumeError(path, field, shown.str(), "three finite spacings > 0 (mm)");
    }
}

void SetDirection(const std::filesystem::path& path, std::string_view field,
                  const Eigen::Matrix3d& direction, GridGeometry& g) {
  const std::string problem = DirectionProblem(direction);
  if (!problem.empty())
    ThrowVolumeError(path, field, "the direction " + MatrixText(direction) + " (" + problem + ")",
                     "an orthonormal direction matrix (a rotation, perhaps with a flip)");
  g.direction = direction;
}

void SwapBytes(std::vector<unsigned char>& bytes, std::size_t voxel_size) {
  if (voxel_size <= 1) return;
  SUPERZ_CHECK(bytes.size() % voxel_size == 0, "byte count must be whole voxels");
  for (std::size_t i = 0; i < bytes.size(); i += voxel_size)
    for (std::size_t a = 0, b = voxel_size - 1; a < b; ++a, --b)
      std::swap(bytes[i + a], bytes[i + b]);
}

bool HostIsLittleEndian() { return std::endian::native == std::endian::little; }

void WarnOnce(const std::filesystem::path& path, const std::string& message) {
  const std::string line = path.string() + ": " + message;
  Warn("geometry.volume:" + line, line);
}

}  // namespace superz
