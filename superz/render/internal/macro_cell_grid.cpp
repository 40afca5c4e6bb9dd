#include "superz/render/internal/macro_cell_grid.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "superz/geometry/volume.h"
#include "superz/render/classification.h"

namespace superz {
namespace {

// Voxels a cell's samples read along one axis: trilinear reads floor(q) and floor(q) + 1 for
// q in [c·C − 1, (c + 1)·C − 1), so voxels c·C − 1 .. (c + 1)·C − 1 (what decides emptiness);
// the gradient's probes at q ± 0.5 one more either side (what a uniform cell must hold too).
int FirstVoxel(long c) { return int(c * MacroCellGrid::kCell - 1); }
int LastVoxel(long c) { return int((c + 1) * MacroCellGrid::kCell - 1); }

// Whether every voxel the gradients of cell (cx, cy, cz) read, one wider than its samples' on
// each side, holds `value` (those outside the grid hold the field's outside value).
bool GradientBlockHolds(const ScalarVolume& field, long cx, long cy, long cz, float value) {
  const Eigen::Vector3i& n = field.geometry().dims;
  const long c[3] = {cx, cy, cz};
  long first[3], last[3];
  bool reaches_outside = false;
  for (int a = 0; a < 3; ++a) {
    first[a] = FirstVoxel(c[a]) - 1;
    last[a] = LastVoxel(c[a]) + 1;
    reaches_outside |= first[a] < 0 || last[a] >= n[a];
  }
  if (reaches_outside && field.outside() != value) return false;
  for (long k = std::max(first[2], 0L); k <= std::min(last[2], long(n.z()) - 1); ++k)
    for (long j = std::max(first[1], 0L); j <= std::min(last[1], long(n.y()) - 1); ++j)
      for (long i = std::max(first[0], 0L); i <= std::min(last[0], long(n.x()) - 1); ++i)
        if (field.at(int(i), int(j), int(k)) != value) return false;
  return true;
}

using Range = std::pair<float, float>;  // smallest, largest

// Min and max along one axis of a 3-D array of ranges (`at(i)`: element i), from `dims` to cell
// resolution on `axis`. Voxels outside [0, n) hold `outside`.
template <class At>
std::vector<Range> ReduceAxis(const At& at, Eigen::Vector3i& dims, int axis, int cells,
                              float outside) {
  Eigen::Vector3i out_dims = dims;
  out_dims[axis] = cells;
  const int n = dims[axis];
  std::size_t stride = 1;
  for (int a = 0; a < axis; ++a) stride *= std::size_t(dims[a]);
  std::vector<Range> out(std::size_t(out_dims.prod()));
  const std::size_t outer = std::size_t(dims.prod()) / (stride * std::size_t(n));
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t s = 0; s < stride; ++s)
      for (int c = 0; c < cells; ++c) {
        const int v0 = FirstVoxel(c), v1 = LastVoxel(c);
        float lo = outside, hi = outside;
        bool any = v0 < 0 || v1 >= n;  // the cell reads outside the grid
        for (int v = std::max(v0, 0); v <= std::min(v1, n - 1); ++v) {
          const auto [a, b] = at((o * std::size_t(n) + std::size_t(v)) * stride + s);
          lo = any ? std::min(lo, a) : a;
          hi = any ? std::max(hi, b) : b;
          any = true;
        }
        out[(o * std::size_t(cells) + std::size_t(c)) * stride + s] = {lo, hi};
      }
  dims = out_dims;
  return out;
}

}  // namespace

MacroCellGrid::MacroCellGrid(const MaterialClassifier& classifier, double threshold) {
  const ScalarVolume& field = classifier.field();
  const GridGeometry& g = field.geometry();
  if (g.num_voxels() == 0) return;
  for (int a = 0; a < 3; ++a) cells_[a] = (g.dims[a] + 1) / kCell + 1;  // covers q up to n
  end_ = (cells_ * kCell).cast<double>().array() - 1.0;
  // x then y slice by slice, so that the one array at voxel resolution along two axes is a
  // slice's (a few kB, where the whole field's first pass was a fresh allocation of megabytes to
  // fault in); then z.
  const std::vector<float>& v = field.values();
  const float outside = field.outside();
  const std::size_t slice_voxels = std::size_t(g.dims.x()) * std::size_t(g.dims.y());
  const std::size_t slice_cells = std::size_t(cells_.x()) * std::size_t(cells_.y());
  std::vector<Range> xy(slice_cells * std::size_t(g.dims.z()));
  for (int z = 0; z < g.dims.z(); ++z) {
    const float* slice = v.data() + std::size_t(z) * slice_voxels;
    Eigen::Vector3i dims(g.dims.x(), g.dims.y(), 1);
    const std::vector<Range> rows = ReduceAxis(
        [&](std::size_t i) {
          return Range{slice[i], slice[i]};
        },
        dims, 0, cells_.x(), outside);
    const std::vector<Range> cells =
        ReduceAxis([&](std::size_t i) { return rows[i]; }, dims, 1, cells_.y(), outside);
    std::copy(cells.begin(), cells.end(),
              xy.begin() + std::ptrdiff_t(std::size_t(z) * slice_cells));
  }
  Eigen::Vector3i dims(cells_.x(), cells_.y(), g.dims.z());
  const std::vector<Range> range =
      ReduceAxis([&](std::size_t i) { return xy[i]; }, dims, 2, cells_.z(), outside);
  kind_.resize(range.size());
  value_.resize(range.size());
  std::size_t c = 0;
  for (long cz = 0; cz < cells_.z(); ++cz)
    for (long cy = 0; cy < cells_.y(); ++cy)
      for (long cx = 0; cx < cells_.x(); ++cx, ++c) {
        const auto [lo, hi] = range[c];
        const double a = classifier.MaxAlphaOver(lo, hi);
        kind_[c] = !(a > 0.0) || a < threshold                             ? CellKind::kEmpty
                   : lo == hi && GradientBlockHolds(field, cx, cy, cz, lo) ? CellKind::kUniform
                                                                           : CellKind::kMixed;
        value_[c] = lo;
      }
}

std::size_t MacroCellGrid::CountOf(CellKind kind) const {
  return std::size_t(std::count(kind_.begin(), kind_.end(), kind));
}

}  // namespace superz
