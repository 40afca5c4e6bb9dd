// Picks the reader by file name and converts its voxels to labels or scalars.

#include "superz/geometry/volume_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>

#include "superz/base/check.h"
#include "superz/geometry/internal/volume_reader.h"

namespace superz {
namespace {

enum class Format { kInr, kNifti, kNrrd, kRaw };

Format FormatOf(const std::filesystem::path& path) {
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  auto ends_with = [&](const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    return name.size() > n && name.compare(name.size() - n, n, suffix) == 0;
  };
  if (ends_with(".inr") || ends_with(".inr.gz")) return Format::kInr;
  if (ends_with(".nii") || ends_with(".nii.gz")) return Format::kNifti;
  if (ends_with(".nrrd") || ends_with(".nhdr")) return Format::kNrrd;
  if (ends_with(".raw")) return Format::kRaw;
  ThrowVolumeError(path, "extension", "'" + path.filename().string() + "'",
                   "one of .inr, .inr.gz, .nii, .nii.gz, .nrrd, .seg.nrrd, .nhdr, .raw");
}

DecodedVolume Read(const std::filesystem::path& path, const VolumeLoadOptions& options,
                   bool with_data) {
  switch (FormatOf(path)) {
    case Format::kInr:
      return ReadInr(path, options, with_data);
    case Format::kNifti:
      return ReadNifti(path, options, with_data);
    case Format::kNrrd:
      return ReadNrrd(path, options, with_data);
    case Format::kRaw:
      return ReadRaw(path, options, with_data);
  }
  ThrowVolumeError(path, "extension", "an unknown format", "a volume file");
}

template <typename T>
const T* As(const DecodedVolume& v) {
  return reinterpret_cast<const T*>(v.bytes.data());
}

template <typename T>
void ToLabels(const std::filesystem::path& path, const DecodedVolume& v,
              std::vector<std::uint16_t>& out) {
  const T* data = As<T>(v);
  const GridGeometry& g = v.info.geometry;
  for (std::size_t n = 0; n < out.size(); ++n) {
    const T value = data[n];
    if (value < T(0) || (sizeof(T) > 2 && value > T(65535))) {
      const int i = int(n % std::size_t(g.dims.x()));
      const int j = int((n / std::size_t(g.dims.x())) % std::size_t(g.dims.y()));
      const int k = int(n / (std::size_t(g.dims.x()) * std::size_t(g.dims.y())));
      std::ostringstream where;
      where << "label " << static_cast<long long>(value) << " at voxel (" << i << ", " << j << ", "
            << k << ")";
      ThrowVolumeError(path, "value", where.str(), "labels between 0 and 65535");
    }
    out[n] = std::uint16_t(value);
  }
}

template <typename T>
void ToScalars(const DecodedVolume& v, std::vector<float>& out) {
  const T* data = As<T>(v);
  const double slope = v.scale_slope, inter = v.scale_inter;
  const bool scaled = slope != 1.0 || inter != 0.0;
  for (std::size_t n = 0; n < out.size(); ++n)
    out[n] = scaled ? float(slope * double(data[n]) + inter) : float(data[n]);
}

/** Out of memory while loading names the file (a bare "std::bad_alloc" says nothing). */
template <typename Load>
auto NamingFileOnBadAlloc(const std::filesystem::path& path, Load load) {
  try {
    return load();
  } catch (const std::bad_alloc&) {
    throw InputError(path.string() +
                     ": out of memory while loading this volume (the caps in README.md's \"Input "
                     "limits\" bound what a file may ask for)");
  }
}

LabelVolume LoadLabels(const std::filesystem::path& path, const VolumeLoadOptions& options) {
  const DecodedVolume v = Read(path, options, /*with_data=*/true);
  std::vector<std::uint16_t> labels(v.info.geometry.num_voxels());
  int bits = 16;
  // 32-bit integers are accepted when every value fits in 16 bits (Slicer and ITK often write
  // int32).
  switch (v.type) {
    case VoxelType::kUint8:
      ToLabels<std::uint8_t>(path, v, labels);
      bits = 8;
      break;
    case VoxelType::kInt8:
      ToLabels<std::int8_t>(path, v, labels);
      bits = 8;
      break;
    case VoxelType::kUint16:
      ToLabels<std::uint16_t>(path, v, labels);
      break;
    case VoxelType::kInt16:
      ToLabels<std::int16_t>(path, v, labels);
      break;
    case VoxelType::kUint32:
      ToLabels<std::uint32_t>(path, v, labels);
      break;
    case VoxelType::kInt32:
      ToLabels<std::int32_t>(path, v, labels);
      break;
    case VoxelType::kFloat32:
    case VoxelType::kFloat64:
      ThrowVolumeError(path, "type", v.info.data_type,
                       "an integer voxel type for labels (uint8, int8, uint16, int16; 32-bit "
                       "integers when the values fit in 16 bits)");
  }
  return LabelVolume(v.info.geometry, std::move(labels), bits);
}

ScalarVolume LoadScalars(const std::filesystem::path& path, const VolumeLoadOptions& options) {
  const DecodedVolume v = Read(path, options, /*with_data=*/true);
  std::vector<float> values(v.info.geometry.num_voxels());
  switch (v.type) {
    case VoxelType::kUint8:
      ToScalars<std::uint8_t>(v, values);
      break;
    case VoxelType::kInt8:
      ToScalars<std::int8_t>(v, values);
      break;
    case VoxelType::kUint16:
      ToScalars<std::uint16_t>(v, values);
      break;
    case VoxelType::kInt16:
      ToScalars<std::int16_t>(v, values);
      break;
    case VoxelType::kUint32:
      ToScalars<std::uint32_t>(v, values);
      break;
    case VoxelType::kInt32:
      ToScalars<std::int32_t>(v, values);
      break;
    case VoxelType::kFloat32:
      ToScalars<float>(v, values);
      break;
    case VoxelType::kFloat64:
      ToScalars<double>(v, values);
      break;
  }
  return ScalarVolume(v.info.geometry, std::move(values));
}

}  // namespace

VolumeFileInfo ReadVolumeInfo(const std::filesystem::path& path, const VolumeLoadOptions& options) {
  return NamingFileOnBadAlloc(path, [&] { return Read(path, options, /*with_data=*/false).info; });
}

LabelVolume LoadLabelVolume(const std::filesystem::path& path, const VolumeLoadOptions& options) {
  return NamingFileOnBadAlloc(path, [&] { return LoadLabels(path, options); });
}

ScalarVolume LoadScalarVolume(const std::filesystem::path& path, const VolumeLoadOptions& options) {
  return NamingFileOnBadAlloc(path, [&] { return LoadScalars(path, options); });
}

}  // namespace superz
