#pragma once
// What every volume-file reader hands back before conversion to labels or scalars: the header's
// geometry, the voxel type and the voxels as native-endian bytes. Other libraries and consumers
// use superz/geometry/volume_io.h.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "superz/geometry/volume_io.h"

struct gzFile_s;

namespace superz {

enum class VoxelType { kUint8, kInt8, kUint16, kInt16, kUint32, kInt32, kFloat32, kFloat64 };

std::size_t VoxelSize(VoxelType type);
/** "uint8", "int16", "float32", ... (the names of VolumeFileInfo::data_type). */
std::string ToString(VoxelType type);

struct DecodedVolume {
  VolumeFileInfo info;
  VoxelType type = VoxelType::kUint8;
  std::vector<unsigned char> bytes;  // (num_voxels * VoxelSize), native byte order, x fastest;
                                     // empty when only the header was read
  double scale_slope = 1.0;          // scalar value = slope * stored + inter (NIfTI scl_*)
  double scale_inter = 0.0;
};

/** Each reader: header only when `with_data` is false. Throws InputError for bad input. */
DecodedVolume ReadInr(const std::filesystem::path& path, const VolumeLoadOptions& options,
                      bool with_data);
DecodedVolume ReadNifti(const std::filesystem::path& path, const VolumeLoadOptions& options,
                        bool with_data);
/** `.seg.nrrd` with a segment ("list") axis comes back as uint8/uint16 labels, one per segment. */
DecodedVolume ReadNrrd(const std::filesystem::path& path, const VolumeLoadOptions& options,
                       bool with_data);
DecodedVolume ReadRaw(const std::filesystem::path& path, const VolumeLoadOptions& options,
                      bool with_data);

/** Throws InputError "FILE: FIELD: found FOUND, expected EXPECTED". */
[[noreturn]] void ThrowVolumeError(const std::filesystem::path& path, std::string_view field,
                                   std::string_view found, std::string_view expected);
/** Throws unless `path` names an existing regular file (not a FIFO, directory or device). */
void RequireFile(const std::filesystem::path& path);
/** Byte size of dims x voxel_size, checked for overflow and against the caps on voxels and
 * payload bytes (options.limits); dims must be positive and fit in int. `field` names the header
 * field of the dimensions. */
std::size_t CheckedPayloadBytes(const std::filesystem::path& path, std::string_view field,
                                const std::int64_t dims[3], std::size_t voxel_size,
                                const VolumeLoadOptions& options);
/** Throws "PATH: data: found M bytes of voxels, expected N bytes as the header says (the file is
 * truncated: ...)" unless the regular file
 * holds `bytes` after `offset`: an uncompressed file is measured before its voxels are
 * allocated. */
void CheckPayloadFits(const std::filesystem::path& path, std::uintmax_t offset, std::size_t bytes);
/** Reads `bytes` of voxels from the current position of `file` (plain or gzip through zlib). A
 * plain file must have passed CheckPayloadFits; a gzip stream is inflated in chunks, so memory
 * grows with what the stream really holds, and refused once `inflated_before` plus what it
 * inflates passes options.limits.max_decompressed_bytes. */
std::vector<unsigned char> ReadPayload(const std::filesystem::path& path, gzFile_s* file,
                                       std::size_t bytes, std::uint64_t inflated_before,
                                       const VolumeLoadOptions& options);
/** Throws unless each spacing is finite and > 0. */
void CheckSpacing(const std::filesystem::path& path, std::string_view field,
                  const double spacing[3]);
/** Sets g.direction, or throws "PATH: FIELD: found the direction [[..]] (why), expected an
 * orthonormal direction matrix" when it is degenerate, sheared or not finite. */
void SetDirection(const std::filesystem::path& path, std::string_view field,
                  const Eigen::Matrix3d& direction, GridGeometry& g);
/** Reverses the bytes of each voxel in place. */
void SwapBytes(std::vector<unsigned char>& bytes, std::size_t voxel_size);
bool HostIsLittleEndian();
/** Reports "PATH: MESSAGE" through the warning channel (base/warnings.h), keyed by both: delivered
 * once per process and message, repeats counted. */
void WarnOnce(const std::filesystem::path& path, const std::string& message);

}  // namespace superz
