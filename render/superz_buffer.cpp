#include "render/superz_buffer.h"

#include <atomic>

namespace superz {

std::size_t SuperZBuffer::bytes() const {
  const std::size_t per_segment = sizeof(float) * 5 + sizeof(std::uint16_t) * 2;  // 24
  return offset.size() * sizeof(std::uint32_t) + num_segments() * per_segment +
         material_rects.size() * sizeof(PixelRect);
}

std::uint64_t NewBufferRevision() {
  static std::atomic<std::uint64_t> last{0};
  return ++last;
}

}  // namespace superz
