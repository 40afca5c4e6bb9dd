// NIfTI-1 and NIfTI-2 (.nii, .nii.gz) through niftilib's nifti2_io, which reads both versions, and
// a NIfTI-1 writer.
//
// Geometry: the sform when sform_code > 0 (spacing its column lengths, direction its columns
// normalised, origin its translation), else the qform when qform_code > 0 (spacing pixdim[1..3],
// its rotation and qfac flip as direction), else pixdim[1..3] on the identity at 0. NIfTI's world
// is RAS like superz's. A direction that is not orthonormal (a sheared sform) is refused.
// The writer stores the grid's direction in both sform and qform.

#include <nifti2_io.h>

#include <zlib.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include "superz/base/check.h"
#include "superz/base/output_file.h"
#include "superz/geometry/internal/volume_reader.h"

namespace superz {
namespace {

struct NiftiDeleter {
  void operator()(nifti_image* image) const { nifti_image_free(image); }
};
using NiftiPtr = std::unique_ptr<nifti_image, NiftiDeleter>;
struct GzCloser {
  void operator()(gzFile_s* file) const { gzclose(file); }
};
using GzFile = std::unique_ptr<gzFile_s, GzCloser>;

void QuietNiftilib() {
  // niftilib reports on stderr; our InputErrors say what went wrong instead.
  static std::once_flag once;
  std::call_once(once, [] { nifti_set_debug_level(0); });
}

std::int32_t Swap32(std::int32_t v) {
  const std::uint32_t u = std::uint32_t(v);
  return std::int32_t((u >> 24) | ((u >> 8) & 0xff00u) | ((u << 8) & 0xff0000u) | (u << 24));
}

std::string Printable(const unsigned char* bytes, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n && bytes[i] != 0; ++i)
    s += (bytes[i] >= 32 && bytes[i] < 127) ? char(bytes[i]) : '?';
  return s;
}

struct HeaderStart {
  int version = 1;
  double pixdim[3] = {1.0, 1.0, 1.0};  // as stored: niftilib replaces bad ones by 1
};

template <typename T>
T Load(const unsigned char* bytes, bool swapped) {
  unsigned char copy[sizeof(T)];
  std::memcpy(copy, bytes, sizeof(T));
  if (swapped) std::reverse(copy, copy + sizeof(T));
  T value;
  std::memcpy(&value, copy, sizeof(T));
  return value;
}

/** The extensions between the header (`header_bytes` long) and vox_offset, walked as niftilib
 * will: each esize a multiple of 16, at least 16, inside vox_offset and inside the file. niftilib
 * allocates each esize before reading it, and trusts vox_offset for the room: an offset of
 * 3.5e15 let a 700-byte file claim an 822 MB extension. `file` is just past the header. */
void CheckExtensions(const std::filesystem::path& path, gzFile file, std::int64_t header_bytes,
                     std::int64_t vox_offset, bool swapped) {
  if (vox_offset < 0)
    ThrowVolumeError(path, "vox_offset", "a negative or non-finite offset", "an offset >= 0");
  unsigned char extender[4] = {};
  if (gzread(file, extender, 4) != 4 || extender[0] == 0) return;  // no extensions
  for (std::int64_t at = header_bytes + 4; at + 16 <= vox_offset;) {
    unsigned char head[8];
    if (gzread(file, head, 8) != 8)
      ThrowVolumeError(
          path, "extension at byte " + std::to_string(at), "the end of the file",
          "an extension's esize and ecode before vox_offset " + std::to_string(vox_offset));
    const std::int32_t esize = Load<std::int32_t>(head, swapped);
    if (esize < 16 || esize % 16 != 0 || esize > vox_offset - at)
      ThrowVolumeError(
          path, "extension at byte " + std::to_string(at), "esize " + std::to_string(esize),
          "a multiple of 16, at least 16, ending by vox_offset " + std::to_string(vox_offset));
    // Its bytes must be in the file before niftilib allocates room for them.
    std::vector<unsigned char> skip(std::size_t(esize - 8) < (1u << 16) ? std::size_t(esize - 8)
                                                                        : std::size_t(1) << 16);
    for (std::int64_t left = esize - 8; left > 0;) {
      const int n = gzread(file, skip.data(), unsigned(std::min<std::int64_t>(left, skip.size())));
      if (n <= 0)
        ThrowVolumeError(path, "extension at byte " + std::to_string(at),
                         "esize " + std::to_string(esize) + ", past the end of the file",
                         "an extension the file holds");
      left -= n;
    }
    at += esize;
  }
}

/** dim[0] in 1..7 and dim[1..dim[0]] >= 1, read from the stored header: niftilib indexes dim[]
 * by dim[0] (past the array for 100) and converts before checking. */
void CheckDims(const std::filesystem::path& path, const std::int64_t dim[8],
               const VolumeLoadOptions& options) {
  if (dim[0] < 1 || dim[0] > 7)
    ThrowVolumeError(path, "dim[0]", std::to_string(dim[0]), "a number of dimensions in 1..7");
  std::ostringstream shown;
  for (int d = 1; d <= dim[0]; ++d) shown << (d > 1 ? " " : "") << dim[d];
  for (int d = 1; d <= dim[0]; ++d)
    if (dim[d] < 1 || dim[d] > INT_MAX)
      ThrowVolumeError(path, "dim[1.." + std::to_string(dim[0]) + "]", shown.str(),
                       "sizes between 1 and " + std::to_string(INT_MAX));
  for (int d = 4; d <= dim[0]; ++d)
    if (dim[d] > 1)
      ThrowVolumeError(path, "dim",
                       "dim[0] = " + std::to_string(dim[0]) + " with sizes " + shown.str(),
                       "a 3-D volume (dim[4..7] = 1)");
  const std::int64_t dims[3] = {dim[1], dim[0] >= 2 ? dim[2] : 1, dim[0] >= 3 ? dim[3] : 1};
  CheckedPayloadBytes(path, "dim[1..3]", dims, 1, options);  // the voxel cap, before any type
}

/** Checks sizeof_hdr, the magic and the dimensions ourselves (niftilib would take a bad file for
 * ANALYZE, fail without saying why, or read past its arrays) and keeps the stored pixdim. */
HeaderStart CheckNiftiHeaderStart(const std::filesystem::path& path,
                                  const VolumeLoadOptions& options) {
  unsigned char header[540] = {};
  GzFile file(gzopen(path.c_str(), "rb"));
  if (!file) ThrowVolumeError(path, "file", "a file that cannot be opened", "a readable file");
  const int got = gzread(file.get(), header, sizeof(header));
  if (got < 348)
    ThrowVolumeError(path, "header", std::to_string(got < 0 ? 0 : got) + " bytes",
                     "a NIfTI header of 348 (NIfTI-1) or 540 (NIfTI-2) bytes");
  std::int32_t size = 0;
  std::memcpy(&size, header, 4);
  if (size != 348 && size != 540 && Swap32(size) != 348 && Swap32(size) != 540)
    ThrowVolumeError(path, "sizeof_hdr", std::to_string(size), "348 (NIfTI-1) or 540 (NIfTI-2)");
  const bool v2 = size == 540 || Swap32(size) == 540;
  const bool swapped = size != 348 && size != 540;
  HeaderStart start;
  start.version = v2 ? 2 : 1;
  std::int64_t dim[8];
  for (int d = 0; d < 8; ++d)
    dim[d] = v2 ? Load<std::int64_t>(header + 16 + 8 * d, swapped)
                : Load<std::int16_t>(header + 40 + 2 * d, swapped);
  for (int a = 0; a < 3; ++a)
    start.pixdim[a] = v2 ? Load<double>(header + 104 + 8 * (a + 1), swapped)
                         : double(Load<float>(header + 76 + 4 * (a + 1), swapped));
  if (v2) {
    if (got < 540)
      ThrowVolumeError(path, "header", std::to_string(got) + " bytes", "540 bytes (NIfTI-2)");
    if (std::memcmp(header + 4, "n+2\0", 4) != 0)  // niftilib does not check the last 4
      ThrowVolumeError(path, "magic", "'" + Printable(header + 4, 4) + "'",
                       "'n+2' (single-file NIfTI-2)");
    CheckDims(path, dim, options);
    CheckExtensions(path, file.get(), 540, Load<std::int64_t>(header + 168, swapped), swapped);
    return start;
  }
  if (std::memcmp(header + 344, "n+1\0", 4) != 0)
    ThrowVolumeError(path, "magic", "'" + Printable(header + 344, 4) + "'",
                     "'n+1' (single-file NIfTI-1)");
  CheckDims(path, dim, options);
  const float vox_offset = Load<float>(header + 108, swapped);
  CheckExtensions(path, file.get(), 348,
                  std::isfinite(vox_offset) && vox_offset >= 0 && vox_offset < 9.2e18f
                      ? std::int64_t(vox_offset)
                      : std::int64_t(-1),
                  swapped);
  return start;
}

bool ToVoxelType(int datatype, VoxelType* type) {
  switch (datatype) {
    case DT_UINT8:
      *type = VoxelType::kUint8;
      return true;
    case DT_INT8:
      *type = VoxelType::kInt8;
      return true;
    case DT_UINT16:
      *type = VoxelType::kUint16;
      return true;
    case DT_INT16:
      *type = VoxelType::kInt16;
      return true;
    case DT_UINT32:
      *type = VoxelType::kUint32;
      return true;
    case DT_INT32:
      *type = VoxelType::kInt32;
      return true;
    case DT_FLOAT32:
      *type = VoxelType::kFloat32;
      return true;
    case DT_FLOAT64:
      *type = VoxelType::kFloat64;
      return true;
    default:
      return false;
  }
}

// The 3 x 3 part of a transform, column c divided by scale[c].
Eigen::Matrix3d Columns(const nifti_dmat44& m, const double scale[3]) {
  Eigen::Matrix3d d;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) d(r, c) = m.m[r][c] / scale[c];
  return d;
}

}  // namespace

DecodedVolume ReadNifti(const std::filesystem::path& path, const VolumeLoadOptions& options,
                        bool with_data) {
  RequireFile(path);
  QuietNiftilib();
  const HeaderStart start = CheckNiftiHeaderStart(path, options);
  const int version = start.version;
  NiftiPtr image(nifti_image_read(path.c_str(), 0));
  if (!image)
    ThrowVolumeError(path, "header", "a header niftilib rejects",
                     "a valid NIfTI-" + std::to_string(version) + " header");

  DecodedVolume volume;
  volume.info.format = version == 2 ? "nifti2" : "nifti1";
  if (!ToVoxelType(image->datatype, &volume.type))
    ThrowVolumeError(
        path, "datatype",
        std::to_string(image->datatype) + " (" + nifti_datatype_string(image->datatype) + ")",
        "a supported voxel type: uint8, int8, uint16, int16, uint32, int32, float32 "
        "or float64");
  volume.info.data_type = ToString(volume.type);

  const std::int64_t dims[3] = {image->dim[1], image->dim[0] >= 2 ? image->dim[2] : 1,
                                image->dim[0] >= 3 ? image->dim[3] : 1};
  const std::size_t bytes =
      CheckedPayloadBytes(path, "dim[1..3]", dims, VoxelSize(volume.type), options);
  double spacing[3] = {start.pixdim[0], image->dim[0] >= 2 ? start.pixdim[1] : 1.0,
                       image->dim[0] >= 3 ? start.pixdim[2] : 1.0};
  CheckSpacing(path, "pixdim[1..3]", spacing);  // even under an sform: a bad pixdim is a bad file
  GridGeometry& g = volume.info.geometry;
  g.dims = Eigen::Vector3i(int(dims[0]), int(dims[1]), int(dims[2]));
  // NIfTI's world is RAS, superz's: world = transform · index, as 3D Slicer and nibabel place it.
  // The sform's columns carry the spacing (their lengths); the qform is a rotation (a flip when
  // qfac < 0) times pixdim.
  const nifti_dmat44* transform = nullptr;
  const char* which = "";
  if (image->sform_code > 0) {
    transform = &image->sto_xyz;
    which = "sform";
    for (int c = 0; c < 3; ++c)
      spacing[c] = std::hypot(transform->m[0][c], transform->m[1][c], transform->m[2][c]);
    CheckSpacing(path, "sform (column lengths)", spacing);
  } else if (image->qform_code > 0) {
    transform = &image->qto_xyz;
    which = "qform";
  }
  g.spacing = Eigen::Vector3d(spacing[0], spacing[1], spacing[2]);
  if (transform) {
    g.origin = Eigen::Vector3d(transform->m[0][3], transform->m[1][3], transform->m[2][3]);
    if (!g.origin.allFinite())
      ThrowVolumeError(path, std::string(which) + " translation", "a non-finite origin",
                       "finite numbers (mm)");
    SetDirection(path, which, Columns(*transform, spacing), g);
  }
  if (std::isfinite(image->scl_slope) && image->scl_slope != 0.0 &&
      std::isfinite(image->scl_inter)) {
    volume.scale_slope = image->scl_slope;
    volume.scale_inter = image->scl_inter;
  }
  if (!with_data) return volume;

  // The voxels are read here, not by nifti_image_load, which allocates what the header says
  // before reading: a plain file is measured first, a gzip stream inflated chunk by chunk.
  if (image->iname_offset < 0)
    ThrowVolumeError(path, "vox_offset", std::to_string(image->iname_offset), "an offset >= 0");
  const std::uintmax_t offset = std::uintmax_t(image->iname_offset);
  GzFile file(gzopen(path.c_str(), "rb"));
  if (!file) ThrowVolumeError(path, "file", "a file that cannot be opened", "a readable file");
  if (gzdirect(file.get())) CheckPayloadFits(path, offset, bytes);
  if (gzseek(file.get(), z_off_t(offset), SEEK_SET) != z_off_t(offset))
    ThrowVolumeError(path, "data",
                     "truncated: header says voxels start at vox_offset " + std::to_string(offset),
                     std::to_string(bytes) + " bytes of voxels there");
  volume.bytes = ReadPayload(path, file.get(), bytes, offset, options);
  if (image->byteorder != nifti_short_order()) SwapBytes(volume.bytes, VoxelSize(volume.type));
  return volume;
}

namespace {

bool HasNiftiExtension(const std::filesystem::path& path, bool* compressed) {
  const std::string name = path.filename().string();
  auto ends_with = [&](const std::string& suffix) {
    return name.size() > suffix.size() &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  *compressed = ends_with(".nii.gz");
  return *compressed || ends_with(".nii");
}

// The bytes a written file holds, decompressed when it is gzip; a damaged or cut gzip stream
// counts only what decompresses before the damage, minus one, so that it never matches.
std::uint64_t WrittenBytes(const std::filesystem::path& path, bool compressed) {
  std::error_code error;
  if (!compressed) {
    const auto size = std::filesystem::file_size(path, error);
    return error ? 0 : size;
  }
  gzFile in = gzopen(path.c_str(), "rb");
  if (!in) return 0;
  std::uint64_t total = 0;
  std::vector<char> chunk(1 << 16);
  int n = 0;
  while ((n = gzread(in, chunk.data(), unsigned(chunk.size()))) > 0) total += std::uint64_t(n);
  const bool closed = gzclose(in) == Z_OK;
  const bool damaged = n < 0 || !closed;
  return damaged && total > 0 ? total - 1 : total;
}

void WriteNifti(const std::filesystem::path& path, const GridGeometry& g, int datatype,
                const void* data, std::size_t bytes) {
  QuietNiftilib();
  bool compressed = false;
  if (!HasNiftiExtension(path, &compressed))
    ThrowVolumeError(path, "extension", "'" + path.filename().string() + "'",
                     "a name ending in .nii or .nii.gz");
  SUPERZ_CHECK((g.dims.array() > 0).all(), "cannot write an empty grid");
  const std::int64_t dims[8] = {3, g.dims.x(), g.dims.y(), g.dims.z(), 1, 1, 1, 1};
  NiftiPtr image(nifti_make_new_nim(dims, datatype, 0));
  SUPERZ_CHECK(image != nullptr, "niftilib could not make an image");
  image->data = std::malloc(bytes);
  SUPERZ_CHECK(image->data != nullptr, "out of memory");
  std::memcpy(image->data, data, bytes);

  image->nifti_type = NIFTI_FTYPE_NIFTI1_1;
  image->dx = image->pixdim[1] = g.spacing.x();
  image->dy = image->pixdim[2] = g.spacing.y();
  image->dz = image->pixdim[3] = g.spacing.z();
  image->xyz_units = NIFTI_UNITS_MM;
  image->scl_slope = 1.0;
  image->scl_inter = 0.0;
  // The grid in both qform and sform: direction · diag(spacing), the origin as translation.
  if (g.axis_aligned()) {
    image->qform_code = NIFTI_XFORM_SCANNER_ANAT;
    image->quatern_b = image->quatern_c = image->quatern_d = 0.0;
    image->qoffset_x = g.origin.x();
    image->qoffset_y = g.origin.y();
    image->qoffset_z = g.origin.z();
    image->qfac = 1.0;
    image->pixdim[0] = 1.0;
    image->qto_xyz = nifti_quatern_to_dmat44(0, 0, 0, g.origin.x(), g.origin.y(), g.origin.z(),
                                             g.spacing.x(), g.spacing.y(), g.spacing.z(), 1.0);
  } else {
    nifti_dmat44 m{};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m.m[r][c] = g.direction(r, c) * g.spacing[c];
      m.m[r][3] = g.origin[r];
    }
    m.m[3][3] = 1.0;
    image->qform_code = NIFTI_XFORM_SCANNER_ANAT;
    double dx = 0, dy = 0, dz = 0;
    nifti_dmat44_to_quatern(m, &image->quatern_b, &image->quatern_c, &image->quatern_d,
                            &image->qoffset_x, &image->qoffset_y, &image->qoffset_z, &dx, &dy, &dz,
                            &image->qfac);
    image->pixdim[0] = image->qfac;
    image->qto_xyz = m;
  }
  image->qto_ijk = nifti_dmat44_inverse(image->qto_xyz);
  image->sform_code = NIFTI_XFORM_SCANNER_ANAT;
  image->sto_xyz = image->qto_xyz;
  image->sto_ijk = image->qto_ijk;

  // niftilib writes by file name (and returns nothing): it writes the temporary, whose length is
  // then checked, decompressed for .nii.gz, before the rename.
  OutputFile file(path);
  if (nifti_set_filenames(image.get(), file.temp_path().c_str(), 0, 1) != 0)
    ThrowVolumeError(path, "file name", "'" + path.string() + "'", "a name niftilib accepts");
  image->nifti_type = NIFTI_FTYPE_NIFTI1_1;
  nifti_image_write(image.get());
  const std::uint64_t expected = 352 + bytes;  // header, extension flag, voxels
  const std::uint64_t found = WrittenBytes(file.temp_path(), compressed);
  if (found != expected)
    ThrowVolumeError(path, "file",
                     "niftilib wrote " + std::to_string(found) +
                         (compressed ? " decompressed" : "") + " bytes (is the disk full?)",
                     "a NIfTI-1 file of " + std::to_string(expected) + " bytes");
  file.Commit();
}

}  // namespace

void SaveNifti(const std::filesystem::path& path, const LabelVolume& volume) {
  const GridGeometry& g = volume.geometry();
  if (volume.bits_per_label() == 8) {
    std::vector<std::uint8_t> narrow(volume.labels().size());
    for (std::size_t i = 0; i < narrow.size(); ++i) {
      SUPERZ_CHECK(volume.labels()[i] <= 255, "an 8-bit label volume holds labels <= 255");
      narrow[i] = std::uint8_t(volume.labels()[i]);
    }
    WriteNifti(path, g, DT_UINT8, narrow.data(), narrow.size());
  } else {
    WriteNifti(path, g, DT_UINT16, volume.labels().data(), volume.labels().size() * 2);
  }
}

void SaveNifti(const std::filesystem::path& path, const ScalarVolume& volume) {
  WriteNifti(path, volume.geometry(), DT_FLOAT32, volume.values().data(),
             volume.values().size() * sizeof(float));
}

}  // namespace superz
