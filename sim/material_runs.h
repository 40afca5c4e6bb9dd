#pragma once
// The runs of each material along each pixel ray (DESIGN.md §7): consecutive segments of one
// material merged, so that what they answer does not depend on δ. Built once from a super-z
// buffer, off the haptic clock; queried in the haptic step without allocation.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/superz_buffer.h"

namespace superz {

class MaterialRuns {
 public:
  /** Cells of the coarse grid that tells empty space apart: kCellPixels² pixels by kCellDepth mm
   * of depth. */
  static constexpr int kCellPixels = 8;
  static constexpr double kCellDepth = 4.0;  // mm

  MaterialRuns() = default;
  /** Merges `buffer`'s segments of each material into runs: a segment continues the material's
   * latest run at that pixel when it starts at most a hundredth of a step after the run's back. */
  explicit MaterialRuns(const SuperZBuffer& buffer);

  int width() const { return width_; }
  int height() const { return height_; }
  double step() const { return step_; }
  std::size_t num_runs() const { return front_.size(); }
  int num_materials() const { return num_materials_; }

  /** Runs of pixel p = y·width + x: [begin(p), end(p)), sorted by front. */
  std::uint32_t begin(std::size_t p) const { return offset_[p]; }
  std::uint32_t end(std::size_t p) const { return offset_[p + 1]; }
  float front(std::uint32_t r) const { return front_[r]; }  // mm, z_front of the first segment
  float back(std::uint32_t r) const { return back_[r]; }    // mm, z_back of the last segment
  int material(std::uint32_t r) const { return material_[r]; }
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
  int width_ = 0, height_ = 0, num_materials_ = 0;
  double step_ = 0;
  std::vector<std::uint32_t> offset_;    // (width·height + 1)
  std::vector<float> front_, back_;      // (num_runs), mm
  std::vector<std::uint16_t> material_;  // (num_runs)
  // Coarse occupancy: cell (cx, cy, cz) is set when some run overlaps it.
  int cells_x_ = 0, cells_y_ = 0, cells_z_ = 0;
  double depth0_ = 0;                // mm, depth of the first cell layer
  std::vector<std::uint8_t> cells_;  // (cells_z · cells_y · cells_x)
};

}  // namespace superz
