#include "fuzz/fuzz_input.h"

#include <unistd.h>
#include <zlib.h>

#include <cstdlib>
#include <system_error>

#include "superz/base/output_file.h"

namespace superz::fuzz {
namespace {

std::filesystem::path MakeScratchFolder() {
  const std::filesystem::path shm = "/dev/shm";
  const std::filesystem::path base =
      std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
  auto folder = base / ("superz-fuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  return folder;
}

}  // namespace

const std::filesystem::path& ScratchFolder() {
  // Never destroyed, so that the exit handler may still name it.
  static const auto* folder = new std::filesystem::path(MakeScratchFolder());
  static const bool removed_at_exit = std::atexit([] {
                                        std::error_code ignored;
                                        std::filesystem::remove_all(*folder, ignored);
                                      }) == 0;
  (void)removed_at_exit;
  return *folder;
}

std::filesystem::path WriteScratchFile(const std::string& name, std::string_view bytes) {
  auto path = ScratchFolder() / name;
  WriteFileAtomically(path, bytes);
  return path;
}

std::string Gzip(std::string_view bytes) {
  z_stream stream{};
  // windowBits 15 + 16: a gzip header and trailer around the deflate stream.
  if (deflateInit2(&stream, Z_BEST_SPEED, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    std::abort();
  std::string out(deflateBound(&stream, bytes.size()) + 32, '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  stream.avail_in = uInt(bytes.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = uInt(out.size());
  if (deflate(&stream, Z_FINISH) != Z_STREAM_END) std::abort();
  out.resize(stream.total_out);
  deflateEnd(&stream);
  return out;
}

std::pair<std::string_view, std::string_view> SplitAtNextFile(std::string_view bytes) {
  const std::size_t at = bytes.find(kNextFileMarker);
  if (at == std::string_view::npos) return {bytes, {}};
  return {bytes.substr(0, at), bytes.substr(at + kNextFileMarker.size())};
}

void LowerInputCaps() {
  // Each at most 64 MiB of memory as loaded (a float volume is 4 bytes a voxel).
  const std::pair<const char*, const char*> caps[] = {
      {"SUPERZ_MAX_VOXELS", "16777216"},
      {"SUPERZ_MAX_VOLUME_BYTES", "67108864"},
      {"SUPERZ_MAX_DECOMPRESSED_BYTES", "67108864"},
      {"SUPERZ_MAX_MESH_VERTICES", "1000000"},
      {"SUPERZ_MAX_MESH_FACES", "2000000"},
      {"SUPERZ_MAX_TRAJECTORY_SAMPLES", "1000000"},
      {"SUPERZ_MAX_TEXT_BYTES", "16777216"},
  };
  for (const auto& [name, value] : caps) ::setenv(name, value, 1);
}

}  // namespace superz::fuzz
