// NRRD (.nrrd, .nhdr) through teem, and 3D Slicer's .seg.nrrd: a 3-D labelmap, or 4-D with a
// segment ("list") axis whose layers are turned into labels here.
//
// Geometry: with a space (space directions), the spacing of each axis is the length of its
// direction, the grid's direction the directions normalised and the origin the space origin, all
// turned from the file's space (RAS, LAS or LPS; others are refused) to superz's RAS world. Without
// a space, "spacings" give the spacing (1 mm when absent), on the identity direction at 0.
//
// Segment layers: segment i (keys Segment<i>_Layer, Segment<i>_LabelValue) becomes label i + 1;
// without those keys, a voxel that is non-zero in layer l gets label l + 1. Where layers overlap
// the last segment wins.

#include <teem/nrrd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "superz/base/check.h"
#include "superz/base/input_file.h"
#include "superz/geometry/internal/volume_reader.h"

namespace superz {
namespace {

// teem keeps its error messages (biff) and some state in globals: one caller at a time.
std::mutex& TeemMutex() {
  static std::mutex mutex;
  return mutex;
}

struct NrrdDeleter {
  void operator()(Nrrd* nrrd) const { nrrdNuke(nrrd); }
};
using NrrdPtr = std::unique_ptr<Nrrd, NrrdDeleter>;
struct IoDeleter {
  void operator()(NrrdIoState* nio) const { nrrdIoStateNix(nio); }
};

std::string TakeBiff() {
  char* text = biffGetDone(NRRD);
  std::string message = text ? text : "";
  std::free(text);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  for (char& c : message)
    if (c == '\n') c = ' ';
  return message;
}

std::string KeyValue(const Nrrd* nrrd, const std::string& key) {
  char* value = nrrdKeyValueGet(nrrd, key.c_str());
  if (!value) return {};
  std::string result = value;
  if (!nrrdStateKeyValueReturnInternalPointers) std::free(value);
  return result;
}

bool ToVoxelType(int type, VoxelType* out) {
  switch (type) {
    case nrrdTypeUChar:
      *out = VoxelType::kUint8;
      return true;
    case nrrdTypeChar:
      *out = VoxelType::kInt8;
      return true;
    case nrrdTypeUShort:
      *out = VoxelType::kUint16;
      return true;
    case nrrdTypeShort:
      *out = VoxelType::kInt16;
      return true;
    case nrrdTypeUInt:
      *out = VoxelType::kUint32;
      return true;
    case nrrdTypeInt:
      *out = VoxelType::kInt32;
      return true;
    case nrrdTypeFloat:
      *out = VoxelType::kFloat32;
      return true;
    case nrrdTypeDouble:
      *out = VoxelType::kFloat64;
      return true;
    default:
      return false;
  }
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void CheckMagic(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  if (in.gcount() < 8 || std::strncmp(magic, "NRRD000", 7) != 0) {
    std::string found(magic, std::size_t(in.gcount()));
    for (char& c : found)
      if (c < 32 || c > 126) c = '?';
    ThrowVolumeError(path, "magic", "'" + found + "'", "'NRRD000X' (X = 1..5)");
  }
}

/** The flips that take the file's space to superz's world, RAS (3D Slicer's): LPS flips x and y
 * (ITK, DICOM), LAS x. Other spaces have no anatomical meaning superz can honour. */
Eigen::Matrix3d ToRas(const std::filesystem::path& path, int space) {
  switch (space) {
    case nrrdSpaceRightAnteriorSuperior:
      return Eigen::Matrix3d::Identity();
    case nrrdSpaceLeftAnteriorSuperior:
      return Eigen::Vector3d(-1, 1, 1).asDiagonal();
    case nrrdSpaceLeftPosteriorSuperior:
      return Eigen::Vector3d(-1, -1, 1).asDiagonal();
    default: {
      const std::string found = space == nrrdSpaceUnknown
                                    ? std::string("none named (a bare 'space dimension: 3')")
                                    : std::string("'") + airEnumStr(nrrdSpace, space) + "'";
      ThrowVolumeError(path, "space", found,
                       "right-anterior-superior (RAS), left-anterior-superior (LAS) or "
                       "left-posterior-superior (LPS), or no space with per-axis 'spacings'");
    }
  }
}

/** Segment<i>_Name / _Color / _LabelValue / _Layer, for i = 0, 1, ... while any is present: the
 * label each segment's voxels get (i + 1 with a layer axis, else its label value). */
std::vector<VolumeSegment> ReadSegments(const std::filesystem::path& path, const Nrrd* nrrd,
                                        bool layered) {
  std::vector<VolumeSegment> segments;
  for (int i = 0; i < 65535; ++i) {
    const std::string key = "Segment" + std::to_string(i);
    const std::string name = KeyValue(nrrd, key + "_Name"), color = KeyValue(nrrd, key + "_Color"),
                      value = KeyValue(nrrd, key + "_LabelValue"),
                      layer = KeyValue(nrrd, key + "_Layer");
    if (name.empty() && color.empty() && value.empty() && layer.empty()) break;
    VolumeSegment segment;
    segment.name = name;
    if (layered) {
      segment.label = std::uint16_t(i + 1);
    } else {
      char* end = nullptr;
      const long v = value.empty() ? 1 : std::strtol(value.c_str(), &end, 10);
      if (!value.empty() && (*end != '\0' || v < 1 || v > 65535))
        ThrowVolumeError(path, key + "_LabelValue", "'" + value + "'", "a label in 1..65535");
      segment.label = std::uint16_t(v);
    }
    if (!color.empty()) {
      std::istringstream in(color);
      Eigen::Vector3f rgb;
      if (!(in >> rgb.x() >> rgb.y() >> rgb.z()) || !(in >> std::ws).eof() || !rgb.allFinite() ||
          (rgb.array() < 0.0f).any() || (rgb.array() > 1.0f).any())
        ThrowVolumeError(path, key + "_Color", "'" + color + "'",
                         "three numbers in [0, 1] (red green blue)");
      segment.color = rgb;
    }
    segments.push_back(std::move(segment));
  }
  return segments;
}

/** The axis holding segment layers of a 4-D .seg.nrrd, or -1. */
int ListAxis(const Nrrd* nrrd) {
  for (unsigned a = 0; a < nrrd->dim; ++a)
    if (nrrd->axis[a].kind == nrrdKindList || nrrd->axis[a].kind == nrrdKindVector ||
        nrrd->axis[a].kind == nrrdKindPoint)
      return int(a);
  return -1;
}

double StoredValue(const unsigned char* data, VoxelType type, std::size_t index) {
  switch (type) {
    case VoxelType::kUint8:
      return data[index];
    case VoxelType::kInt8:
      return reinterpret_cast<const std::int8_t*>(data)[index];
    case VoxelType::kUint16:
      return reinterpret_cast<const std::uint16_t*>(data)[index];
    case VoxelType::kInt16:
      return reinterpret_cast<const std::int16_t*>(data)[index];
    case VoxelType::kUint32:
      return reinterpret_cast<const std::uint32_t*>(data)[index];
    case VoxelType::kInt32:
      return reinterpret_cast<const std::int32_t*>(data)[index];
    case VoxelType::kFloat32:
      return reinterpret_cast<const float*>(data)[index];
    case VoxelType::kFloat64:
      return reinterpret_cast<const double*>(data)[index];
  }
  return 0.0;
}

/** Whether `file` lies inside `folder` once both are resolved (links and `..` included). */
bool IsInside(const std::filesystem::path& file, const std::filesystem::path& folder) {
  std::error_code error;
  const std::filesystem::path f = std::filesystem::weakly_canonical(file, error);
  const std::filesystem::path d = std::filesystem::weakly_canonical(folder, error);
  if (error) return false;
  const auto [end, at] = std::mismatch(d.begin(), d.end(), f.begin(), f.end());
  return end == d.end();
}

/** A detached data file `name` of the header `path`: a regular file inside the header's folder
 * (unless allowed). Returns its path. */
std::filesystem::path CheckDataFile(const std::filesystem::path& path, const std::string& name,
                                    const VolumeLoadOptions& options) {
  const std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
  const std::filesystem::path given(name);
  const std::filesystem::path file = given.is_absolute() ? given : folder / given;
  if (!options.allow_outside_data_files && (given.is_absolute() || !IsInside(file, folder)))
    ThrowVolumeError(
        path, "data file", "'" + name + "', outside the header's folder",
        "a data file in " + folder.string() + " (SUPERZ_ALLOW_OUTSIDE_DATA_FILES=1 allows others)");
  try {
    RequireRegularFile(file, "a data file");
  } catch (const InputError& e) {
    ThrowVolumeError(path, "data file", "'" + name + "' (" + e.what() + ")", "a regular data file");
  }
  return file;
}

/** The data files the header text names, checked (CheckDataFile) before teem sees the header:
 * teem opens them even to read the header alone, and a FIFO would block it. The header ends at
 * the first empty line; "data file: LIST" names one file a line after it. */
void CheckDataFilesBeforeTeem(const std::filesystem::path& path, const VolumeLoadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  bool list = false;
  for (std::size_t read = 0; std::getline(in, line) && read <= options.limits.max_text_bytes;
       read += line.size() + 1) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (list) {
      if (!line.empty()) CheckDataFile(path, line, options);
      continue;
    }
    if (line.empty()) return;  // the end of an attached header
    for (const char* key : {"data file:", "datafile:"}) {
      if (line.rfind(key, 0) != 0) continue;
      std::string value = line.substr(std::strlen(key));
      value.erase(0, value.find_first_not_of(" \t"));
      if (value.rfind("LIST", 0) == 0)
        list = true;
      else if (value.find(' ') == std::string::npos)  // a pattern "fmt min max step" is teem's
        CheckDataFile(path, value, options);
    }
  }
}

/** The detached data files a header names (CheckDataFile), and, for raw encoding, large enough
 * for the payload before teem allocates it. */
void CheckDataFiles(const std::filesystem::path& path, const NrrdIoState& nio,
                    std::size_t payload_bytes, const VolumeLoadOptions& options) {
  if (nio.dataFNFormat)
    ThrowVolumeError(path, "data file", std::string("'") + nio.dataFNFormat + "' (a pattern)",
                     "one data file or a LIST of them");
  const unsigned count = nio.dataFNArr ? nio.dataFNArr->len : 0;
  std::uintmax_t raw_bytes = 0;
  for (unsigned i = 0; i < count; ++i) {
    const std::filesystem::path file = CheckDataFile(path, nio.dataFN[i], options);
    std::error_code error;
    raw_bytes += std::filesystem::file_size(file, error);
  }
  if (count == 0) {
    std::error_code error;
    raw_bytes = std::filesystem::file_size(path, error);  // attached: header and data together
  } else if (nio.byteSkip > 0) {
    raw_bytes -= std::min<std::uintmax_t>(raw_bytes, std::uintmax_t(nio.byteSkip) * count);
  }
  if (nio.encoding == nrrdEncodingRaw && raw_bytes < payload_bytes)
    ThrowVolumeError(path, "data", std::to_string(raw_bytes) + " bytes of raw data",
                     std::to_string(payload_bytes) +
                         " bytes as the header's sizes and type say (the data is truncated)");
}

/** The header alone (its data files are not opened). */
NrrdPtr LoadHeaderLocked(const std::filesystem::path& path) {
  NrrdPtr nrrd(nrrdNew());
  std::unique_ptr<NrrdIoState, IoDeleter> nio(nrrdIoStateNew());
  nio->skipData = AIR_TRUE;
  if (nrrdLoad(nrrd.get(), path.c_str(), nio.get()) != 0)
    ThrowVolumeError(path, "header", "a header teem rejects (" + TakeBiff() + ")",
                     "a valid NRRD header");
  return nrrd;
}

/** The header again, its data files checked, then the data. */
NrrdPtr LoadDataLocked(const std::filesystem::path& path, std::size_t payload_bytes,
                       const VolumeLoadOptions& options) {
  NrrdPtr header(nrrdNew());
  std::unique_ptr<NrrdIoState, IoDeleter> header_io(nrrdIoStateNew());
  header_io->skipData = AIR_TRUE;
  if (nrrdLoad(header.get(), path.c_str(), header_io.get()) != 0)
    ThrowVolumeError(path, "header", "a header teem rejects (" + TakeBiff() + ")",
                     "a valid NRRD header");
  CheckDataFiles(path, *header_io, payload_bytes, options);
  NrrdPtr nrrd(nrrdNew());
  std::unique_ptr<NrrdIoState, IoDeleter> nio(nrrdIoStateNew());
  if (nrrdLoad(nrrd.get(), path.c_str(), nio.get()) != 0)
    ThrowVolumeError(path, "data", "voxel data teem cannot read (" + TakeBiff() + ")",
                     "as many voxels as the header's sizes and type ask for");
  return nrrd;
}

}  // namespace

DecodedVolume ReadNrrd(const std::filesystem::path& path, const VolumeLoadOptions& options,
                       bool with_data) {
  RequireFile(path);
  CheckMagic(path);
  CheckDataFilesBeforeTeem(path, options);
  std::lock_guard<std::mutex> lock(TeemMutex());
  NrrdPtr nrrd = LoadHeaderLocked(path);

  const std::string name = path.filename().string();
  const bool seg = EndsWith(name, ".seg.nrrd");
  DecodedVolume volume;
  volume.info.format = "nrrd";
  VoxelType stored;
  if (!ToVoxelType(nrrd->type, &stored))
    ThrowVolumeError(
        path, "type", std::string("'") + airEnumStr(nrrdType, nrrd->type) + "'",
        "a supported voxel type: uchar, char, ushort, short, uint, int, float or double");
  const int list_axis = nrrd->dim == 4 ? ListAxis(nrrd.get()) : -1;
  if (nrrd->dim != 3 && !(seg && nrrd->dim == 4 && list_axis >= 0))
    ThrowVolumeError(path, "dimension", std::to_string(nrrd->dim),
                     seg ? "3, or 4 with a 'list' segment axis (.seg.nrrd)" : "3");

  // The three spatial axes, in order.
  int spatial[3], n = 0;
  for (unsigned a = 0; a < nrrd->dim; ++a)
    if (int(a) != list_axis) spatial[n++] = int(a);
  std::int64_t dims[3];
  for (int d = 0; d < 3; ++d) dims[d] = std::int64_t(nrrd->axis[spatial[d]].size);
  const std::size_t layers = list_axis >= 0 ? nrrd->axis[list_axis].size : 1;
  // Segment l becomes label l + 1, a 16-bit label.
  if (layers > 65535)
    ThrowVolumeError(path, "sizes", std::to_string(layers) + " segment layers",
                     "at most 65535 (one 16-bit label per layer)");
  std::size_t payload = 0;  // from disk: every layer
  {
    const std::int64_t all[3] = {dims[0] * std::int64_t(layers), dims[1], dims[2]};
    payload = CheckedPayloadBytes(path, "sizes", all, VoxelSize(stored), options);
  }
  volume.type = list_axis >= 0 ? VoxelType::kUint16 : stored;
  const std::size_t bytes = CheckedPayloadBytes(path, "sizes", dims, VoxelSize(stored), options);

  double spacing[3];
  GridGeometry& g = volume.info.geometry;
  g.origin.setZero();
  if (nrrd->spaceDim > 0) {
    if (nrrd->spaceDim != 3)
      ThrowVolumeError(path, "space dimension", std::to_string(nrrd->spaceDim), "3");
    const Eigen::Matrix3d to_ras = ToRas(path, nrrd->space);
    Eigen::Matrix3d columns;
    for (int d = 0; d < 3; ++d) {
      const double* v = nrrd->axis[spatial[d]].spaceDirection;
      columns.col(d) = Eigen::Vector3d(v[0], v[1], v[2]);
      spacing[d] = columns.col(d).norm();
    }
    CheckSpacing(path, "space directions (lengths)", spacing);
    if (!std::isnan(nrrd->spaceOrigin[0]))
      g.origin = Eigen::Vector3d(nrrd->spaceOrigin[0], nrrd->spaceOrigin[1], nrrd->spaceOrigin[2]);
    if (!g.origin.allFinite())
      ThrowVolumeError(path, "space origin", "a non-finite origin", "finite numbers (mm)");
    for (int d = 0; d < 3; ++d) columns.col(d) /= spacing[d];
    SetDirection(path, "space directions", to_ras * columns, g);
    g.origin = to_ras * g.origin;
  } else {
    for (int d = 0; d < 3; ++d) {
      const double s = nrrd->axis[spatial[d]].spacing;
      spacing[d] = std::isnan(s) ? 1.0 : s;  // NaN: not given
    }
    CheckSpacing(path, "spacings", spacing);
  }
  g.dims = Eigen::Vector3i(int(dims[0]), int(dims[1]), int(dims[2]));
  g.spacing = Eigen::Vector3d(spacing[0], spacing[1], spacing[2]);
  volume.info.data_type = ToString(volume.type);
  volume.info.segments = ReadSegments(path, nrrd.get(), list_axis >= 0);
  if (!with_data) return volume;

  nrrd = LoadDataLocked(path, payload, options);
  if (!nrrd->data) ThrowVolumeError(path, "data", "no voxels", std::to_string(bytes) + " bytes");
  if (list_axis < 0) {
    volume.bytes.resize(bytes);
    std::memcpy(volume.bytes.data(), nrrd->data, bytes);
    return volume;
  }

  // Segment layers -> labels. (layer, stored value) -> label, from the Segment<i>_* keys.
  std::map<std::pair<long, long>, std::uint16_t> label_of;
  for (int i = 0; i < 65535; ++i) {
    const std::string layer = KeyValue(nrrd.get(), "Segment" + std::to_string(i) + "_Layer");
    const std::string value = KeyValue(nrrd.get(), "Segment" + std::to_string(i) + "_LabelValue");
    if (layer.empty() && value.empty()) break;
    char* end = nullptr;
    const long l = std::strtol(layer.c_str(), &end, 10);
    const long v = value.empty() ? 1 : std::strtol(value.c_str(), nullptr, 10);
    if (layer.empty() || *end != '\0' || l < 0 || std::size_t(l) >= layers)
      ThrowVolumeError(path, "Segment" + std::to_string(i) + "_Layer", "'" + layer + "'",
                       "a layer index below " + std::to_string(layers));
    label_of[{l, v}] = std::uint16_t(i + 1);
  }
  std::size_t strides[4];
  {
    std::size_t s = 1;
    for (unsigned a = 0; a < nrrd->dim; ++a) {
      strides[a] = s;
      s *= nrrd->axis[a].size;
    }
  }
  const auto* data = static_cast<const unsigned char*>(nrrd->data);
  std::vector<std::uint16_t> labels(g.num_voxels(), 0);
  std::uint16_t max_label = 0;
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i) {
        const std::size_t base =
            i * strides[spatial[0]] + j * strides[spatial[1]] + k * strides[spatial[2]];
        std::uint16_t label = 0;
        for (std::size_t l = 0; l < layers; ++l) {
          const double v = StoredValue(data, stored, base + l * strides[list_axis]);
          if (v == 0.0) continue;
          if (label_of.empty()) {
            label = std::uint16_t(l + 1);
          } else {
            const auto it = label_of.find({long(l), long(v)});
            if (it != label_of.end()) label = std::max(label, it->second);
          }
        }
        labels[g.Index(i, j, k)] = label;
        max_label = std::max(max_label, label);
      }
  if (max_label <= 255) {
    volume.type = VoxelType::kUint8;
    volume.bytes.resize(labels.size());
    for (std::size_t v = 0; v < labels.size(); ++v) volume.bytes[v] = std::uint8_t(labels[v]);
  } else {
    volume.bytes.resize(labels.size() * 2);
    std::memcpy(volume.bytes.data(), labels.data(), volume.bytes.size());
  }
  volume.info.data_type = ToString(volume.type);
  return volume;
}

}  // namespace superz
