#include "superz/geometry/internal/volume_reader.h"

#include <bit>
#include <climits>
#include <cmath>
#include <sstream>
#include <utility>

#include "superz/base/check.h"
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

void RequireFile(const std::filesystem::path& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status))
    ThrowVolumeError(path, "file", "no such file", "an existing volume file");
  if (!std::filesystem::is_regular_file(status))
    ThrowVolumeError(path, "file", "not a regular file", "a volume file");
}

std::size_t CheckedPayloadBytes(const std::filesystem::path& path, std::string_view field,
                                const std::int64_t dims[3], std::size_t voxel_size,
                                const VolumeLoadOptions& options) {
  std::ostringstream shown;
  shown << dims[0] << " x " << dims[1] << " x " << dims[2];
  for (int a = 0; a < 3; ++a)
    if (dims[a] < 1 || dims[a] > INT_MAX)
      ThrowVolumeError(path, field, shown.str(),
                       "three dimensions, each between 1 and " + std::to_string(INT_MAX));
  std::uint64_t bytes = voxel_size;
  for (int a = 0; a < 3; ++a)
    if (__builtin_mul_overflow(bytes, std::uint64_t(dims[a]), &bytes))
      ThrowVolumeError(path, field,
                       shown.str() + " voxels of " + std::to_string(voxel_size) +
                           " bytes (the byte count overflows 64 bits)",
                       "a payload of at most " + std::to_string(options.max_bytes) + " bytes");
  if (bytes > options.max_bytes || bytes > std::uint64_t(SIZE_MAX))
    ThrowVolumeError(
        path, field,
        shown.str() + " voxels of " + std::to_string(voxel_size) +
            " bytes = " + std::to_string(bytes) + " bytes",
        "a payload of at most max_bytes = " + std::to_string(options.max_bytes) + " bytes");
  return std::size_t(bytes);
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
