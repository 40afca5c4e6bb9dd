#pragma once
// Builds super-z lists (DESIGN.md §4): ray-casts each shown material once per pixel on the global
// sample grid (render/internal/ray_samples.h), cuts its samples into segments by the δ criterion,
// and stores every pixel's segments sorted by z_front in a SuperZBuffer. Also re-casts one material
// into an existing buffer (sub-object update) without touching the others.

#include <Eigen/Geometry>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "superz/base/progress_line.h"
#include "superz/render/camera.h"
#include "superz/render/material.h"
#include "superz/render/pixel_rect.h"
#include "superz/render/render_settings.h"
#include "superz/render/superz_buffer.h"

namespace superz {

/** Largest image side the builder accepts, pixels. */
inline constexpr int kMaxImageSide = 8192;

struct BuildOptions {
  int threads = 0;  // worker threads; 0: std::thread::hardware_concurrency()
  /** Called on the calling thread as rows complete (rows_done, rows_total), with rows_done −1
   * when the build fails, just before it throws; may be empty. */
  std::function<void(int rows_done, int rows_total)> progress;
};

/** A progress callback that shows a build as a ProgressLine named `what` (base/progress_line.h:
 * a redrawn line on a terminal, a line per tenth elsewhere, nothing for a build under a second).
 * A build that fails leaves its line saying so, not 100%. One callback serves one builder at a
 * time: its copies share the line. */
std::function<void(int, int)> CastProgress(std::string what = "casting");
/** The same to `output`, timed by `clock` (ProgressLine's), rather than the process's output. */
std::function<void(int, int)> CastProgress(std::string what, ProgressOutput output,
                                           ProgressLine::Clock clock = {});

struct BuildStats {
  double seconds = 0;               // wall time of the last Build or Update
  std::size_t rays = 0;             // pixel rays × materials cast
  std::size_t samples = 0;          // samples classified one by one
  std::size_t uniform_samples = 0;  // samples in uniform macro cells, classified once per run
  std::size_t skipped_samples = 0;  // samples jumped over in empty macro cells
  std::size_t segments = 0;         // segments produced by the cast
  PixelRect recast_rect;            // pixels re-cast (Update) or the full image (Build)
};

class SuperZBuilder {
 public:
  /** Throws InputError for settings out of range (see ValidateRenderSettings) or an image side
   * above kMaxImageSide. */
  SuperZBuilder(const Camera& camera, const RenderSettings& settings, BuildOptions options = {});

  /** Casts every shown material (transparency > 0). Material m's segments carry material = m.
   * Throws InputError for a bad material (ValidateMaterial) or more than 65535 materials. Not to
   * be called from a job of WorkerPool::Shared(), whose threads its copy uses. */
  SuperZBuffer Build(const std::vector<RenderMaterial>& materials);

  /** Sub-object update: re-casts material `index` (its field or placement may have changed; the
   * others must be as when `buffer` was built) and splices its segments into `buffer`. Only the
   * pixels whose rays can see a change are re-cast: those of the projection of `region_W` (a box in
   * W, mm, holding every voxel that changed) when given, else the material's old screen rectangle
   * ∪ the projection of its new bounds. The result equals a full Build. */
  void Update(SuperZBuffer& buffer, const std::vector<RenderMaterial>& materials, int index,
              const std::optional<Eigen::AlignedBox3d>& region_W = std::nullopt);

  const BuildStats& last_stats() const { return stats_; }
  const Camera& camera() const { return camera_; }
  const RenderSettings& settings() const { return settings_; }

  /** Screen rectangle (clamped to the image) that covers the projection of a world box. */
  PixelRect ProjectBox(const Eigen::AlignedBox3d& box_W) const;

 private:
  Camera camera_;
  RenderSettings settings_;
  BuildOptions options_;
  BuildStats stats_;
};

}  // namespace superz
