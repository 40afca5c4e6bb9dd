#pragma once
// Per-pixel super-z lists (DESIGN.md §4): for each pixel, the segments of every material along its
// ray, sorted by z_front, in CSR structure of arrays. 24 bytes a segment, 36 with shade moments.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <vector>

#include "superz/render/pixel_rect.h"
#include "superz/render/shade_moment.h"

namespace superz {

/** One segment, its fields side by side (the buffer holds each as an array). */
struct SuperZSegment {
  float z_front = 0, z_back = 0, tau = 0, shade_diffuse = 0, shade_specular = 0;
  std::uint16_t material = 0, count = 0;
  ShadeMoment moment;  // kept by a buffer with shade_moments only
};

/** Calls f(I<0>, x.z_front...), f(I<1>, x.z_back...), …, f(I<6>, x.count...) over the
 * per-segment fields of every argument (of a SuperZBuffer its arrays, of a SuperZSegment its
 * values), in that order, I<j> being std::integral_constant<int, j>: the one place that lists
 * them, for code that treats every field alike (append, reserve, splice, copy) or one field at a
 * time (`if constexpr` on the index). The optional shade moment is not among them
 * (SuperZBuffer::shade_moments). */
template <typename F, typename... Segments>
void ForEachIndexedSegmentField(F&& f, Segments&&... x) {
  f(std::integral_constant<int, 0>{}, x.z_front...);
  f(std::integral_constant<int, 1>{}, x.z_back...);
  f(std::integral_constant<int, 2>{}, x.tau...);
  f(std::integral_constant<int, 3>{}, x.shade_diffuse...);
  f(std::integral_constant<int, 4>{}, x.shade_specular...);
  f(std::integral_constant<int, 5>{}, x.material...);
  f(std::integral_constant<int, 6>{}, x.count...);
}
inline constexpr int kSegmentFields = 7;

/** The same without the index: f(x.z_front...), …, f(x.count...). */
template <typename F, typename... Segments>
void ForEachSegmentField(F&& f, Segments&&... x) {
  ForEachIndexedSegmentField([&f](auto, auto&&... field) { f(field...); }, x...);
}

struct SuperZBuffer {
  int width = 0;
  int height = 0;
  double step = 0.5;  // mm between samples along a ray when built
  // Identifies the contents for caches (the compositor's tidied lists): the builder, its update
  // and the deep EXR reader give each result a new NewBufferRevision(). 0 means unknown, so
  // nothing is cached; code that edits the arrays by hand must set a new one or 0.
  std::uint64_t revision = 0;

  // CSR: pixel p = y·width + x holds segments [offset[p], offset[p + 1]).
  std::vector<std::uint32_t> offset;  // (width·height + 1)
  // One entry per segment (num_segments):
  std::vector<float> z_front;        // depth of the first sample, mm
  std::vector<float> z_back;         // depth of the last sample + one step, mm
  std::vector<float> tau;            // optical depth −log(1 − A), additive, may be +inf
  std::vector<float> shade_diffuse;  // Σ w_i (ambient + diffuse·max(0, n·l)), w_i = (1 − A_i)α_i
  std::vector<float> shade_specular;    // Σ w_i specular·max(0, n·h)^shininess
  std::vector<std::uint16_t> material;  // index into the scene's materials
  std::vector<std::uint16_t> count;     // samples in the segment
  // With shade_moments (RenderSettings::color_moment), one per segment; else empty.
  bool shade_moments = false;
  std::vector<ShadeMoment> moment;

  // Per material: the screen rectangle its segments cover (empty when it has none).
  std::vector<PixelRect> material_rects;  // (num_materials)

  // The last sub-object updates (SuperZBuilder::Update), oldest first: each turned revision `from`
  // into `to` and changed no pixel outside `rect`. Caches of an earlier revision use them to redo
  // only those pixels. A chain that does not end at `revision` (an edit by hand) is ignored.
  struct Edit {
    std::uint64_t from = 0, to = 0;
    PixelRect rect;
  };
  static constexpr std::size_t kMaxEdits = 16;
  std::vector<Edit> edits;

  /** The pixels that may differ from revision `from`: the union of the edits from it to
   * `revision` (empty when `from` is `revision`), or nullopt when the edits do not lead there. */
  std::optional<PixelRect> ChangedSince(std::uint64_t from) const;

  /** Appends one segment to the per-segment arrays (the offsets are the caller's). */
  void AppendSegment(const SuperZSegment& s) {
    ForEachSegmentField([](auto& array, auto value) { array.push_back(value); }, *this, s);
    if (shade_moments) moment.push_back(s.moment);
  }
  /** Segment i's fields. */
  SuperZSegment segment(std::size_t i) const {
    SuperZSegment s;
    ForEachSegmentField([i](auto& value, const auto& array) { value = array[i]; }, s, *this);
    s.moment = MomentOf(i);
    return s;
  }
  /** Segment i's shade moment: none (its colour as at t = 1) without shade_moments. */
  ShadeMoment MomentOf(std::size_t i) const {
    return i < moment.size() ? moment[i] : ShadeMoment{};
  }
  /** Reserves room for n segments in each per-segment array. */
  void ReserveSegments(std::size_t n) {
    ForEachSegmentField([n](auto& array) { array.reserve(n); }, *this);
    if (shade_moments) moment.reserve(n);
  }

  std::size_t num_pixels() const { return std::size_t(width) * std::size_t(height); }
  std::size_t num_segments() const { return z_front.size(); }
  std::size_t bytes() const;
};

/** A revision no buffer of this process has had (thread-safe, never 0). */
std::uint64_t NewBufferRevision();

}  // namespace superz
