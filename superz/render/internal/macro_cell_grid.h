#pragma once
// Macro cells of one material's field, for the cast's two shortcuts along a ray:
// - an empty cell (no sample inside can reach the opacity threshold) is jumped over in one step
//   instead of classifying every sample in it: most of a material's bounding box is empty;
// - a uniform cell (every voxel its samples read holds one value: a label's interior) gives every
//   sample the same opacity and a zero gradient, so a run of them needs no sampling or shading.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace superz {

class MaterialClassifier;

enum class CellKind : std::uint8_t {
  kMixed,    // samples vary: classify each
  kEmpty,    // every sample below the threshold (or zero)
  kUniform,  // every sample holds uniform_value() exactly, with a zero gradient
};

class MacroCellGrid {
 public:
  static constexpr int kCell = 4;  // voxels a side

  MacroCellGrid() = default;
  /** Classifies every cell from the smallest and largest voxel value its samples read (trilinear
   * samples lie between them): empty when MaxAlphaOver(lo, hi) is zero or below `threshold`,
   * uniform when lo == hi and the voxels its samples' central-difference gradients read, one
   * wider on each side, hold that value too. Both hold for the points whose floor(q) lies in
   * [low, low + kCell), as Locate finds them; a ray walking the grid keeps a margin at a cell's
   * exit face, where rounding could carry a sample across. */
  MacroCellGrid(const MaterialClassifier& classifier, double threshold);

  /** Cell holding index-space point q (voxel centres at integers), or -1 outside the grid; `low`
   * gets its index-space box's lower corner (the box is [low, low + kCell) per axis). The cell is
   * the one whose voxels q's trilinear sample reads: it is found from floor(q), exactly. */
  long Locate(const Eigen::Vector3d& q, Eigen::Vector3d& low) const {
    long c[3];
    for (int a = 0; a < 3; ++a) {
      if (!(q[a] >= -1.0 && q[a] < end_[a])) return -1;
      long v = long(q[a]);  // floor by truncation, one down for q in (−1, 0)
      if (double(v) > q[a]) --v;
      c[a] = (v + 1) / kCell;
      low[a] = double(c[a] * kCell - 1);
    }
    return (c[2] * cells_.y() + c[1]) * cells_.x() + c[0];
  }
  CellKind kind(long cell) const { return kind_[std::size_t(cell)]; }
  /** The value of a uniform cell. */
  float uniform_value(long cell) const { return value_[std::size_t(cell)]; }

  /** Cells along x, y, z (zero for an empty field). */
  const Eigen::Vector3i& cells() const { return cells_; }
  std::size_t CountOf(CellKind kind) const;

 private:
  // Cell c along an axis covers q in [c·kCell − 1, (c + 1)·kCell − 1): the grid spans [−1, n],
  // where trilinear samples can be non-zero.
  Eigen::Vector3i cells_ = Eigen::Vector3i::Zero();
  Eigen::Vector3d end_ = Eigen::Vector3d::Constant(-1.0);  // cells · kCell − 1: the grid's far end
  std::vector<CellKind> kind_;                             // (cells)
  std::vector<float> value_;                               // (cells): a uniform cell's value
};

}  // namespace superz
