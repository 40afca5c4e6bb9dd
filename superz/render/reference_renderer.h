#pragma once
// Ground truth (DESIGN.md §4-5): the full per-sample ray cast of all shown materials on the same
// sample grid as the builder (render/internal/ray_samples.h), composited front to back sample by
// sample with the transparency semantics of either mode:
//  - kPaper: α → t·α, colour → t·α·c; materials at one sample in index order.
//  - kExact: α → 1 − (1 − α)^t; materials present at one sample merged as coincident deep samples
//    (optical depths add, colour is the optical-depth-weighted mean).
// Samples below alpha_min are dropped as the builder drops them (ReferenceOptions), so δ = 0
// reproduces it. Output as the Compositor's (rgb over settings.background, alpha = A).

#include <cstddef>
#include <span>
#include <vector>

#include "superz/render/camera.h"
#include "superz/render/image.h"
#include "superz/render/material.h"
#include "superz/render/material_look.h"
#include "superz/render/render_settings.h"
#include "superz/render/superz_builder.h"

namespace superz {

struct ReferenceOptions {
  bool apply_alpha_min = true;  // false: keep every sample with α > 0
  int threads = 0;              // 0: all hardware threads
};

struct ReferenceStats {
  double seconds = 0;
  std::size_t samples = 0;  // samples classified
};

class ReferenceRenderer {
 public:
  /** Throws InputError for bad settings (ValidateRenderSettings) or an image side above
   * kMaxImageSide. */
  ReferenceRenderer(const Camera& camera, const RenderSettings& settings,
                    ReferenceOptions options = {});

  /** Renders with the given looks (colour and transparency per material; materials with t = 0 or
   * not shown are skipped) in `mode`. Throws InputError for bad looks or materials. */
  Image Render(const std::vector<RenderMaterial>& materials, std::span<const MaterialLook> looks,
               CompositeMode mode);
  /** With the materials' own looks and settings.mode. */
  Image Render(const std::vector<RenderMaterial>& materials);

  const ReferenceStats& last_stats() const { return stats_; }

 private:
  Camera camera_;
  RenderSettings settings_;
  ReferenceOptions options_;
  ReferenceStats stats_;
};

}  // namespace superz
