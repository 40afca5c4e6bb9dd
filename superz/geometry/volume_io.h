#pragma once
// Volume files: INRIMAGE-4 (.inr, .inr.gz), NIfTI-1/2 (.nii, .nii.gz), NRRD (.nrrd, .seg.nrrd),
// raw + sidecar (.raw with a .raw.json beside it). Every reader rejects bad input with an
// InputError naming the file, the field, the value found and what was expected.
//
// Orientation: superz's world is RAS (mm), as 3D Slicer shows it, and a grid carries a direction
// (GridGeometry: world = origin + direction · (spacing ⊙ index)). NIfTI: the sform when
// sform_code > 0, else the qform when qform_code > 0, else pixdim on the identity (NIfTI's world
// is RAS). NRRD: space directions and space origin, from the `space` the file states
// (right-anterior-superior, left-anterior-superior, left-posterior-superior: LPS flips x and y);
// other spaces are refused; without a space, per-axis spacings on the identity. INR: TX/TY/TZ on
// the identity. A direction that is not orthonormal is refused naming the file and the matrix.
// Raw sidecar: FILE.raw.json = {"dims": [nx, ny, nz], "spacing": [..] (mm, default 1),
// "origin": [..] (mm, default 0), "direction": [[..], [..], [..]] (optional: the world directions
// of the i, j and k axes, unit and orthogonal; default the identity), "type":
// "uint8|uint16|int16|float32", "endian": "little|big" (default little)}.
// .seg.nrrd with a segment ("list") axis: segment i becomes label i + 1; a 3-D one keeps each
// segment's label value (see nrrd_reader.cpp). Segment names and colours: VolumeFileInfo.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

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

/** A segment of a 3D Slicer segmentation (.seg.nrrd's Segment<i>_Name, _Color, _LabelValue,
 * _Layer keys): the label its voxels hold once loaded, its name and colour. */
struct VolumeSegment {
  std::uint16_t label = 0;
  std::string name;                      // empty when the file names none
  std::optional<Eigen::Vector3f> color;  // linear RGB in [0, 1], when the file gives one
};

/** What a volume file's header says, without reading its voxels. */
struct VolumeFileInfo {
  std::string format;     // "inr", "nifti1", "nifti2", "nrrd", "raw"
  std::string data_type;  // "uint8", "int16", "float32", ...
  GridGeometry geometry;
  std::vector<VolumeSegment> segments;  // a .seg.nrrd's, in the file's order; else empty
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
