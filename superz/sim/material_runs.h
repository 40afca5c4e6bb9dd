#pragma once
// The runs of each material along each pixel ray (DESIGN.md §7): consecutive segments of one
// material merged, so that what they answer does not depend on δ. Built once from a super-z
// buffer, off the haptic clock; queried in the haptic step without allocation.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "superz/geometry/volume.h"
#include "superz/render/camera.h"
#include "superz/render/superz_buffer.h"

namespace superz {

class MaterialRuns {
 public:
  /** Cells of the coarse grid that tells empty space apart: kCellPixels² pixels by kCellDepth mm
   * of depth. */
  static constexpr int kCellPixels = 8;
  static constexpr double kCellDepth = 4.0;  // mm

  MaterialRuns() = default;
  /** Merges `buffer`'s segments of each material into runs: a segment continues the material's
   * latest run at that pixel when it starts at most a hundredth of a step after the run's back.
   * A material m with an occupancy (occupancy[m] not null, a field of W) has its runs' ends moved
   * along the pixel's centre ray to where that occupancy crosses 1/2, found by bisection: the
   * surface itself, not the sample where α first reached α_min, so the ends carry no sample-grid
   * phase and no ramp offset. A run whose ray never reaches 1/2 (a grazing ray at a silhouette,
   * where only the anti-aliased rim was seen) is dropped. Other materials keep their samples'
   * depths. */
  MaterialRuns(const SuperZBuffer& buffer, const Camera* camera = nullptr,
               const std::vector<const ScalarVolume*>& occupancy = {});

  int width() const { return width_; }
  int height() const { return height_; }
  double step() const { return step_; }
  std::size_t num_runs() const { return front_.size(); }
  int num_materials() const { return num_materials_; }

  /** Runs of pixel p = y·width + x: [begin(p), end(p)), sorted by front. */
  std::uint32_t begin(std::size_t p) const { return offset_[p]; }
  std::uint32_t end(std::size_t p) const { return offset_[p + 1]; }
  float front(std::uint32_t r) const { return front_[r]; }  // mm, depth where the run starts
  float back(std::uint32_t r) const { return back_[r]; }    // mm, depth where it ends
  int material(std::uint32_t r) const { return material_[r]; }
  /** Whether material m's run ends lie on its 0.5-isosurface (else: z_front of the first
   * segment, z_back of the last, a sample grid's steps). */
  bool on_isosurface(int m) const {
    return m >= 0 && std::size_t(m) < on_isosurface_.size() && on_isosurface_[std::size_t(m)];
  }
  /** The same as arrays (num_runs; offsets: width·height + 1), for loops over many runs: held in
   * registers, they need not be read again after every store the loop makes. */
  const std::uint32_t* offsets() const { return offset_.data(); }
  const float* fronts() const { return front_.data(); }
  const float* backs() const { return back_.data(); }
  const std::uint16_t* materials() const { return material_.data(); }

  /** The run of `material` (any material when -1) at pixel (x, y) whose [front, back] holds
   * depth z, the innermost (latest front) when several do; -1 when none or outside the image.
   * `work` counts the runs looked at. */
  int RunAt(int x, int y, double z, int material, long* work) const;

  /** False only when no run lies in the image box [x0, x1] × [y0, y1] (pixel units) and depths
   * [z0, z1] (mm): a conservative test on the coarse grid, so empty space costs a few cells. */
  bool MayHoldRuns(double x0, double y0, double z0, double x1, double y1, double z1) const;

 private:
  // Moves the ends of the runs from first_run on (one pixel's, along `ray`) to their materials'
  // 0.5-isosurfaces, drops those that never reach it and re-sorts them by front.
  void MoveEndsToIsosurface(const Ray& ray, const std::vector<const ScalarVolume*>& occupancy,
                            std::uint32_t first_run);

  int width_ = 0, height_ = 0, num_materials_ = 0;
  double step_ = 0;
  std::vector<std::uint32_t> offset_;        // (width·height + 1)
  std::vector<float> front_, back_;          // (num_runs), mm
  std::vector<std::uint16_t> material_;      // (num_runs)
  std::vector<std::uint8_t> on_isosurface_;  // (num_materials)
  // Coarse occupancy: cell (cx, cy, cz) is set when some run overlaps it.
  int cells_x_ = 0, cells_y_ = 0, cells_z_ = 0;
  double depth0_ = 0;                // mm, depth of the first cell layer
  std::vector<std::uint8_t> cells_;  // (cells_z · cells_y · cells_x)
};

}  // namespace superz
