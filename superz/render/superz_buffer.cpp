#include "superz/render/superz_buffer.h"

#include <atomic>

namespace superz {

std::size_t SuperZBuffer::bytes() const {
  const std::size_t per_segment = sizeof(float) * 5 + sizeof(std::uint16_t) * 2;  // 24
  static_assert(sizeof(ShadeMoment) == 12);
  return offset.size() * sizeof(std::uint32_t) + num_segments() * per_segment +
         moment.size() * sizeof(ShadeMoment) + material_rects.size() * sizeof(PixelRect);
}

std::optional<PixelRect> SuperZBuffer::ChangedSince(std::uint64_t from) const {
  if (from == 0 || revision == 0) return std::nullopt;
  if (from == revision) return PixelRect{};
  // Walk back from the current revision; revisions are unique, so the chain is unambiguous.
  PixelRect changed;
  std::uint64_t at = revision;
  for (auto e = edits.rbegin(); e != edits.rend() && e->to == at; ++e) {
    changed = changed.Union(e->rect);
    at = e->from;
    if (at == from) return changed;
  }
  return std::nullopt;
}

std::uint64_t NewBufferRevision() {
  static std::atomic<std::uint64_t> last{0};
  return ++last;
}

}  // namespace superz
