// INRIMAGE-4 (.inr, .inr.gz): a header of 256-byte blocks "#INRIMAGE-4#{ ... ##}\n" with KEY=VALUE
// lines, then the voxels. Read through zlib's gz* API, which passes plain files through unchanged.

#include <zlib.h>

#include <charconv>
#include <climits>
#include <cstring>
#include <map>
#include <memory>
#include <string>

#include "superz/geometry/internal/volume_reader.h"

namespace superz {
namespace {

constexpr std::size_t kBlock = 256;
constexpr int kMaxHeaderBlocks = 64;
constexpr const char* kMagic = "#INRIMAGE-4#{";

struct GzCloser {
  void operator()(gzFile_s* file) const { gzclose(file); }
};
using GzFile = std::unique_ptr<gzFile_s, GzCloser>;

/** Reads up to `size` bytes; returns how many came (less at the end of the data). */
std::size_t GzReadAll(gzFile file, unsigned char* out, std::size_t size, bool* error) {
  std::size_t done = 0;
  *error = false;
  while (done < size) {
    const unsigned chunk = unsigned(std::min<std::size_t>(size - done, std::size_t(1) << 30));
    const int got = gzread(file, out + done, chunk);
    if (got < 0) {
      *error = true;
      break;
    }
    if (got == 0) break;
    done += std::size_t(got);
  }
  return done;
}

std::string Trim(std::string s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

struct InrHeader {
  std::map<std::string, std::string> fields;
  std::size_t size = 0;  // bytes, whole 256-byte blocks
  const std::filesystem::path* path = nullptr;

  bool Has(const std::string& key) const { return fields.count(key) > 0; }
  std::int64_t Integer(const std::string& key, std::int64_t fallback, bool required) const {
    const auto it = fields.find(key);
    if (it == fields.end()) {
      if (required) ThrowVolumeError(*path, key, "no such field", "an integer " + key + "=N");
      return fallback;
    }
    std::int64_t value = 0;
    const char* begin = it->second.data();
    const char* end = begin + it->second.size();
    const auto result = std::from_chars(begin, end, value);
    if (result.ec != std::errc() || result.ptr != end)
      ThrowVolumeError(*path, key, "'" + it->second + "'", "an integer");
    return value;
  }
  double Real(const std::string& key, double fallback) const {
    const auto it = fields.find(key);
    if (it == fields.end()) return fallback;
    try {
      std::size_t used = 0;
      const double value = std::stod(it->second, &used);
      if (used != it->second.size()) throw std::invalid_argument(key);
      return value;
    } catch (const std::exception&) {
      ThrowVolumeError(*path, key, "'" + it->second + "'", "a number");
    }
  }
  std::string Text(const std::string& key, const std::string& fallback, bool required) const {
    const auto it = fields.find(key);
    if (it == fields.end()) {
      if (required) ThrowVolumeError(*path, key, "no such field", "a " + key + "= line");
      return fallback;
    }
    return it->second;
  }
};

InrHeader ReadHeader(const std::filesystem::path& path, gzFile file) {
  std::string text;
  bool error = false;
  for (int block = 0;; ++block) {
    if (block == kMaxHeaderBlocks)
      ThrowVolumeError(path, "header",
                       "no '##}' within " + std::to_string(kMaxHeaderBlocks) + " blocks",
                       "a header ending in '##}'");
    unsigned char buffer[kBlock];
    const std::size_t got = GzReadAll(file, buffer, kBlock, &error);
    if (error) ThrowVolumeError(path, "header", "a read error (corrupt gzip?)", "readable data");
    if (got < kBlock)
      ThrowVolumeError(path, "header", std::to_string(text.size() + got) + " bytes",
                       "an INRIMAGE-4 header of 256-byte blocks");
    text.append(reinterpret_cast<const char*>(buffer), kBlock);
    if (block == 0 && text.compare(0, std::strlen(kMagic), kMagic) != 0) {
      std::string found = text.substr(0, std::strlen(kMagic));
      for (char& c : found)
        if (c < 32 || c > 126) c = '?';
      ThrowVolumeError(path, "magic", "'" + found + "'", std::string("'") + kMagic + "'");
    }
    if (text.compare(text.size() - 4, 4, "##}\n") == 0) break;
  }
  InrHeader header;
  header.path = &path;
  header.size = text.size();
  std::size_t start = std::strlen(kMagic);
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = Trim(text.substr(start, end - start));
    start = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    header.fields[Trim(line.substr(0, eq))] = Trim(line.substr(eq + 1));
  }
  return header;
}

VoxelType ParseType(const std::filesystem::path& path, const InrHeader& header) {
  const std::string type = header.Text("TYPE", "", true);
  const std::string pixsize = header.Text("PIXSIZE", "", true);
  int bits = 0;
  {
    const auto space = pixsize.find(' ');
    const std::string number = pixsize.substr(0, space);
    const auto result = std::from_chars(number.data(), number.data() + number.size(), bits);
    if (result.ec != std::errc() || result.ptr != number.data() + number.size() ||
        (space != std::string::npos && Trim(pixsize.substr(space)) != "bits"))
      ThrowVolumeError(path, "PIXSIZE", "'" + pixsize + "'",
                       "'8 bits', '16 bits', '32 bits' or '64 bits'");
  }
  const std::string found = "TYPE='" + type + "' PIXSIZE='" + pixsize + "'";
  if (type == "unsigned fixed") {
    if (bits == 8) return VoxelType::kUint8;
    if (bits == 16) return VoxelType::kUint16;
    if (bits == 32) return VoxelType::kUint32;
  } else if (type == "signed fixed") {
    if (bits == 8) return VoxelType::kInt8;
    if (bits == 16) return VoxelType::kInt16;
    if (bits == 32) return VoxelType::kInt32;
  } else if (type == "float") {
    if (bits == 32) return VoxelType::kFloat32;
    if (bits == 64) return VoxelType::kFloat64;
  }
  ThrowVolumeError(path, "TYPE", found,
                   "a supported voxel type: unsigned/signed fixed of 8, 16 or 32 bits, or float of "
                   "32 or 64 bits");
}

}  // namespace

DecodedVolume ReadInr(const std::filesystem::path& path, const VolumeLoadOptions& options,
                      bool with_data) {
  RequireFile(path);
  GzFile file(gzopen(path.c_str(), "rb"));
  if (!file) ThrowVolumeError(path, "file", "a file that cannot be opened", "a readable file");
  const InrHeader header = ReadHeader(path, file.get());

  const std::int64_t vdim = header.Integer("VDIM", 1, false);
  if (vdim != 1)
    ThrowVolumeError(path, "VDIM", std::to_string(vdim),
                     "1 (scalar voxels; vector images are "
                     "not supported)");
  DecodedVolume volume;
  volume.type = ParseType(path, header);
  volume.info.format = "inr";
  volume.info.data_type = ToString(volume.type);

  const std::int64_t dims[3] = {header.Integer("XDIM", 0, true), header.Integer("YDIM", 0, true),
                                header.Integer("ZDIM", 0, true)};
  const std::size_t bytes =
      CheckedPayloadBytes(path, "XDIM/YDIM/ZDIM", dims, VoxelSize(volume.type), options);
  const double spacing[3] = {header.Real("VX", 1.0), header.Real("VY", 1.0),
                             header.Real("VZ", 1.0)};
  CheckSpacing(path, "VX/VY/VZ", spacing);
  GridGeometry& g = volume.info.geometry;
  g.dims = Eigen::Vector3i(int(dims[0]), int(dims[1]), int(dims[2]));
  g.spacing = Eigen::Vector3d(spacing[0], spacing[1], spacing[2]);
  // TX/TY/TZ: the translation CGAL's ImageIO writes; absent in most files.
  g.origin =
      Eigen::Vector3d(header.Real("TX", 0.0), header.Real("TY", 0.0), header.Real("TZ", 0.0));
  if (!g.origin.allFinite())
    ThrowVolumeError(path, "TX/TY/TZ", "a non-finite origin", "finite numbers (mm)");

  const std::string cpu = header.Text("CPU", "decm", false);
  bool big_endian = false;
  if (cpu == "decm" || cpu == "alpha" || cpu == "pc")
    big_endian = false;
  else if (cpu == "sun" || cpu == "sgi")
    big_endian = true;
  else
    ThrowVolumeError(path, "CPU", "'" + cpu + "'",
                     "decm, alpha, pc (little endian) or sun, sgi (big)");

  if (!with_data) return volume;
  if (gzdirect(file.get())) CheckPayloadFits(path, header.size, bytes);
  volume.bytes = ReadPayload(path, file.get(), bytes, header.size, options);
  if (big_endian == HostIsLittleEndian()) SwapBytes(volume.bytes, VoxelSize(volume.type));
  return volume;
}

}  // namespace superz
