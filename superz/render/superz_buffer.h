#pragma once
// Per-pixel super-z lists (DESIGN.md §4): for each pixel, the segments of every material along its
// ray, sorted by z_front, in CSR structure of arrays. 24 bytes a segment.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "superz/render/pixel_rect.h"

namespace superz {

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

  std::size_t num_pixels() const { return std::size_t(width) * std::size_t(height); }
  std::size_t num_segments() const { return z_front.size(); }
  std::size_t bytes() const;
};

/** A revision no buffer of this process has had (thread-safe, never 0). */
std::uint64_t NewBufferRevision();

}  // namespace superz
