#pragma once
// Volume files: INRIMAGE-4 (.inr, .inr.gz), NIfTI-1/2 (.nii, .nii.gz), NRRD (.nrrd, .seg.nrrd),
// raw + sidecar (.raw with a .raw.json beside it). Every reader rejects bad input with an
// InputError naming the file, the field, the value found and what was expected.
//
// Orientation: superz grids are axis aligned. The origin is the file's translation (NIfTI sform,
// else qform; NRRD space origin; INR TX/TY/TZ; raw "origin"), the spacing its voxel size (NIfTI
// pixdim, NRRD direction lengths or spacings). A rotation or flip in the file is ignored with a
// warning through the warning channel (once per file): the voxel axes are taken as world x, y, z.
// Raw sidecar: FILE.raw.json = {"dims": [nx, ny, nz], "spacing": [..] (mm, default 1),
// "origin": [..] (mm, default 0), "type": "uint8|uint16|int16|float32", "endian":
// "little|big" (default little)}.
// .seg.nrrd with a segment ("list") axis: segment i becomes label i + 1 (see nrrd_reader.cpp).

#include <cstddef>
#include <filesystem>
#include <string>

#include "superz/base/input_limits.h"
#include "superz/geometry/volume.h"

namespace superz {

struct VolumeLoadOptions {
  /** Caps checked before allocating (base/input_limits.h): voxels, payload bytes, bytes inflated
   * from a gzip stream. A header asking for more is rejected naming the cap. */
  InputLimits limits = DefaultInputLimits();
  /** An NRRD header's detached `data file:` must lie in the header's folder (or below it): an
   * absolute path or one leaving it through `..` or a link is refused unless this is true
   * (SUPERZ_ALLOW_OUTSIDE_DATA_FILES=1 in the environment sets it by default). */
  bool allow_outside_data_files = limits.allow_outside_data_files;
};

/** What a volume file's header says, without reading its voxels. */
struct VolumeFileInfo {
  std::string format;     // "inr", "nifti1", "nifti2", "nrrd", "raw"
  std::string data_type;  // "uint8", "int16", "float32", ...
  GridGeometry geometry;
};

VolumeFileInfo ReadVolumeInfo(const std::filesystem::path& path,
                              const VolumeLoadOptions& options = {});
/** Integer voxel types only (8/16-bit, signed values must be >= 0; 32-bit integers are accepted
 * when every value lies in 0..65535); throws otherwise. NIfTI scaling is not applied to labels. */
LabelVolume LoadLabelVolume(const std::filesystem::path& path,
                            const VolumeLoadOptions& options = {});
/** Any voxel type, converted to float (NIfTI scl_slope/scl_inter applied). */
ScalarVolume LoadScalarVolume(const std::filesystem::path& path,
                              const VolumeLoadOptions& options = {});

/** Writes NIfTI-1 (.nii or .nii.gz by extension): uint8/uint16 labels or float32 values. */
void SaveNifti(const std::filesystem::path& path, const LabelVolume& volume);
void SaveNifti(const std::filesystem::path& path, const ScalarVolume& volume);

}  // namespace superz
