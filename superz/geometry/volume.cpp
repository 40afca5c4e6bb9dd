#include "superz/geometry/volume.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "superz/base/check.h"

namespace superz {

Eigen::AlignedBox3d GridGeometry::WorldBox(const Eigen::Vector3d& lo,
                                           const Eigen::Vector3d& hi) const {
  if (axis_aligned()) return {ToWorld(lo), ToWorld(hi)};
  Eigen::AlignedBox3d box;
  for (int c = 0; c < 8; ++c)
    box.extend(ToWorld(Eigen::Vector3d(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                       c & 4 ? hi.z() : lo.z())));
  return box;
}

std::string DirectionProblem(const Eigen::Matrix3d& direction) {
  if (!direction.allFinite()) return "it is not finite";
  const double error =
      (direction.transpose() * direction - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(error <= 1e-4)) {
    char text[96];
    std::snprintf(text, sizeof text,
                  "its columns are not orthonormal (|DᵀD − I| reaches %.3g, at most 1e-4 allowed)",
                  error);
    return text;
  }
  return {};
}

std::string MatrixText(const Eigen::Matrix3d& m) {
  std::string text = "[";
  for (int r = 0; r < 3; ++r) {
    char row[96];
    std::snprintf(row, sizeof row, "%s[%.6g, %.6g, %.6g]", r ? ", " : "", m(r, 0) + 0.0,
                  m(r, 1) + 0.0, m(r, 2) + 0.0);  // + 0.0: −0 prints as 0
    text += row;
  }
  return text + "]";
}

LabelVolume::LabelVolume(GridGeometry geometry, std::vector<std::uint16_t> labels,
                         int bits_per_label)
    : geometry_(std::move(geometry)), labels_(std::move(labels)), bits_per_label_(bits_per_label) {
  SUPERZ_CHECK(labels_.size() == geometry_.num_voxels(), "label count must match the grid");
  SUPERZ_CHECK(bits_per_label == 8 || bits_per_label == 16, "labels are 8 or 16 bit");
}

std::map<std::uint16_t, std::size_t> LabelVolume::LabelCounts() const {
  std::vector<std::size_t> counts(65536, 0);
  for (std::uint16_t l : labels_) ++counts[l];
  std::map<std::uint16_t, std::size_t> result;
  for (std::size_t l = 0; l < counts.size(); ++l)
    if (counts[l] > 0) result[std::uint16_t(l)] = counts[l];
  return result;
}

ScalarVolume::ScalarVolume(GridGeometry geometry, std::vector<float> values, float outside)
    : geometry_(std::move(geometry)), values_(std::move(values)), outside_(outside) {
  SUPERZ_CHECK(values_.size() == geometry_.num_voxels(), "value count must match the grid");
  const Eigen::Vector3d n = geometry_.dims.cast<double>();
  trilinear_end_ = n.array() - 1.0;
  gradient_end_ = n.array() - 1.5;
  gradient_end_.x() -= 1.0;
  stride_y_ = std::size_t(geometry_.dims.x());
  stride_z_ = stride_y_ * std::size_t(geometry_.dims.y());
  for (int a = 0; a < 3; ++a) inverse_spacing_[a] = float(1.0 / geometry_.spacing[a]);
}

float ScalarVolume::SampleIndexNearFaces(const Eigen::Vector3d& q) const {
  const Eigen::Vector3i& n = geometry_.dims;
  if (!(q.x() > -1.0 && q.y() > -1.0 && q.z() > -1.0 && q.x() < n.x() && q.y() < n.y() &&
        q.z() < n.z()))
    return outside_;
  const int i = int(std::floor(q.x())), j = int(std::floor(q.y())), k = int(std::floor(q.z()));
  auto at = [&](int a, int b, int c) -> double {
    if (a < 0 || b < 0 || c < 0 || a >= n.x() || b >= n.y() || c >= n.z()) return outside_;
    return values_[geometry_.Index(a, b, c)];
  };
  auto pair = [&](int b, int c) { return internal::Double2{at(i, b, c), at(i + 1, b, c)}; };
  // q − floor(q) rounds to 1 for q just below 0; Trilinear's bounds hold for fractions below 1.
  auto fraction = [](double f) { return std::min(f, 0x1.fffffffffffffp-1); };
  return internal::Trilinear(pair(j, k), pair(j + 1, k), pair(j, k + 1), pair(j + 1, k + 1),
                             fraction(q.x() - i), fraction(q.y() - j), fraction(q.z() - k));
}

Eigen::Vector3d ScalarVolume::GradientIndexNearFaces(const Eigen::Vector3d& q) const {
  // Six samples, each with its own checks.
  Eigen::Vector3d grad;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    h[a] = 0.5;
    grad[a] = (double(SampleIndex(q + h)) - double(SampleIndex(q - h))) / geometry_.spacing[a];
  }
  return grad;
}

std::pair<float, float> ScalarVolume::Range() const {
  if (values_.empty()) return {0.0f, 0.0f};
  const auto [lo, hi] = std::minmax_element(values_.begin(), values_.end());
  return {*lo, *hi};
}

ScalarVolume LabelIndicator(const LabelVolume& volume, std::uint16_t label) {
  const GridGeometry& g = volume.geometry();
  Eigen::Vector3i lo = g.dims, hi = Eigen::Vector3i::Constant(-1);
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i)
        if (volume.at(i, j, k) == label) {
          lo = lo.cwiseMin(Eigen::Vector3i(i, j, k));
          hi = hi.cwiseMax(Eigen::Vector3i(i, j, k));
        }
  if ((hi.array() < 0).any()) return ScalarVolume(GridGeometry{}, {});
  // One voxel of margin so the trilinear ramp down to 0 lies inside the crop.
  lo = (lo.array() - 1).matrix();
  hi = (hi.array() + 1).matrix();
  GridGeometry crop;
  crop.dims = hi - lo + Eigen::Vector3i::Ones();
  crop.spacing = g.spacing;
  crop.direction = g.direction;
  crop.origin = g.ToWorld(lo.cast<double>());
  std::vector<float> values(crop.num_voxels(), 0.0f);
  for (int k = 0; k < crop.dims.z(); ++k)
    for (int j = 0; j < crop.dims.y(); ++j)
      for (int i = 0; i < crop.dims.x(); ++i) {
        const int x = lo.x() + i, y = lo.y() + j, z = lo.z() + k;
        if (x < 0 || y < 0 || z < 0 || x >= g.dims.x() || y >= g.dims.y() || z >= g.dims.z())
          continue;
        values[crop.Index(i, j, k)] = volume.at(x, y, z) == label ? 1.0f : 0.0f;
      }
  return ScalarVolume(crop, std::move(values));
}

ScalarVolume Downsample(const ScalarVolume& volume, int factor) {
  SUPERZ_CHECK(factor >= 1, "downsampling factor must be at least 1");
  if (factor == 1) return volume;
  const GridGeometry& g = volume.geometry();
  GridGeometry coarse;
  coarse.dims = (g.dims.array() + factor - 1) / factor;
  coarse.spacing = g.spacing * factor;
  coarse.direction = g.direction;
  coarse.origin = g.ToWorld(Eigen::Vector3d::Constant(0.5 * (factor - 1)));
  std::vector<float> values(coarse.num_voxels(), 0.0f);
  for (int z = 0; z < coarse.dims.z(); ++z)
    for (int y = 0; y < coarse.dims.y(); ++y)
      for (int x = 0; x < coarse.dims.x(); ++x) {
        double sum = 0;
        int n = 0;
        for (int k = z * factor; k < std::min((z + 1) * factor, g.dims.z()); ++k)
          for (int j = y * factor; j < std::min((y + 1) * factor, g.dims.y()); ++j)
            for (int i = x * factor; i < std::min((x + 1) * factor, g.dims.x()); ++i) {
              sum += volume.at(i, j, k);
              ++n;
            }
        values[coarse.Index(x, y, z)] = float(sum / n);
      }
  return ScalarVolume(coarse, std::move(values), volume.outside());
}

}  // namespace superz
