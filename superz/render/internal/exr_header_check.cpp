#include "superz/render/internal/exr_header_check.h"

#include <openexr.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <system_error>

#include "superz/base/check.h"
#include "superz/base/input_limits.h"

namespace superz {
namespace {

// OpenEXRCore's callbacks carry no user data: the parse's state is the calling thread's.
thread_local std::string parse_error;
thread_local std::size_t allocation_cap = 0;
thread_local bool allocation_refused = false;

void KeepError(exr_const_context_t, exr_result_t, const char* message) {
  if (parse_error.empty() && message) parse_error = message;
}

void* CappedAllocation(std::size_t bytes) {
  if (bytes > allocation_cap) {
    allocation_refused = true;
    return nullptr;
  }
  return std::malloc(bytes);
}

// Each scan-line chunk's stored sizes against the file and `max_bytes`: Imf allocates a chunk's
// unpacked size as its table says before it inflates it.
void CheckChunks(const std::filesystem::path& path, exr_context_t context, std::uintmax_t size,
                 std::uint64_t max_bytes) {
  exr_attr_box2i_t window{};
  int32_t lines = 1;
  if (exr_get_data_window(context, 0, &window) != EXR_ERR_SUCCESS ||
      exr_get_scanlines_per_chunk(context, 0, &lines) != EXR_ERR_SUCCESS || lines < 1)
    return;  // not a scan-line part: Imf's deep scan-line reader refuses it by itself
  std::uint64_t unpacked = 0;
  for (std::int64_t y = window.min.y; y <= window.max.y; y += lines) {
    exr_chunk_info_t chunk{};
    const exr_result_t r = exr_read_scanline_chunk_info(context, 0, int(y), &chunk);
    if (r != EXR_ERR_SUCCESS)
      throw InputError(path.string() + ": OpenEXR chunk at line " + std::to_string(y) + ": found " +
                       exr_get_default_error_message(r) + ", expected a readable chunk table");
    unpacked += chunk.unpacked_size;
    if (chunk.packed_size > size || chunk.sample_count_table_size > size || unpacked > max_bytes)
      throw InputError(path.string() + ": OpenEXR chunk at line " + std::to_string(y) + ": found " +
                       std::to_string(chunk.packed_size) + " bytes packed, " +
                       std::to_string(chunk.sample_count_table_size) + " of sample counts and " +
                       std::to_string(unpacked) + " unpacked so far, expected at most the file's " +
                       std::to_string(size) + " bytes and " +
                       CapText("SUPERZ_MAX_DECOMPRESSED_BYTES", max_bytes) + " unpacked");
  }
}

}  // namespace

void CheckExrHeaders(const std::filesystem::path& path, int max_side) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) throw InputError(path.string() + ": OpenEXR header: " + error.message());
  parse_error.clear();
  allocation_refused = false;
  allocation_cap = std::size_t(size) + (std::size_t(1) << 20);
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = KeepError;
  init.alloc_fn = CappedAllocation;
  init.free_fn = std::free;
  init.max_image_width = init.max_image_height = max_side;
  init.max_tile_width = init.max_tile_height = max_side;
  init.flags = EXR_CONTEXT_FLAG_STRICT_HEADER;
  exr_context_t context = nullptr;
  const exr_result_t result = exr_start_read(&context, path.c_str(), &init);
  if (result == EXR_ERR_SUCCESS) {
    try {
      CheckChunks(path, context, size, DefaultInputLimits().max_decompressed_bytes);
    } catch (...) {
      exr_finish(&context);
      throw;
    }
    exr_finish(&context);
    return;
  }
  exr_finish(&context);
  std::string why = allocation_refused ? "its headers ask for more memory than the file's " +
                                             std::to_string(size) + " bytes can hold"
                                       : parse_error;
  if (why.empty()) why = exr_get_default_error_message(result);
  throw InputError(path.string() + ": OpenEXR header: found " + why +
                   ", expected a valid OpenEXR file (images up to " + std::to_string(max_side) +
                   " a side)");
}

}  // namespace superz
