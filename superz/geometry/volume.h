#pragma once
// Voxel grids: labelled volumes (segmentations) and scalar volumes (intensities, occupancies).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace superz {

/** Where a grid's voxels lie in the world W (RAS, mm, as 3D Slicer shows it). Voxel (i, j, k) has
 * its centre at origin + direction · (spacing ⊙ (i, j, k)); x varies fastest in memory. The
 * direction's columns are the world directions of the index axes (orthonormal: a rotation, or a
 * rotation with a flip); the identity, the default, keeps the arithmetic of an axis-aligned grid
 * bit for bit. The grid frame G is the world turned by the direction about the origin:
 * p_G = directionᵀ · (p_W − origin), so index = p_G ⊘ spacing. */
struct GridGeometry {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();           // voxels along i, j, k
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();        // mm
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();         // mm, centre of voxel (0, 0, 0)
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();  // columns: axes i, j, k in W

  /** The direction is exactly the identity: the index axes are world x, y, z. */
  bool axis_aligned() const { return direction == Eigen::Matrix3d::Identity(); }
  std::size_t num_voxels() const {
    return std::size_t(dims.x()) * std::size_t(dims.y()) * std::size_t(dims.z());
  }
  std::size_t Index(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(dims.y()) + std::size_t(j)) * std::size_t(dims.x()) +
           std::size_t(i);
  }
  /** World point of continuous index coordinates q (voxel centres at integers), mm. */
  Eigen::Vector3d ToWorld(const Eigen::Vector3d& q) const {
    if (axis_aligned()) return origin + spacing.cwiseProduct(q);
    return origin + direction * spacing.cwiseProduct(q);
  }
  Eigen::Vector3d VoxelCentre(int i, int j, int k) const {
    return ToWorld(Eigen::Vector3d(i, j, k));
  }
  /** A world vector (a direction, a gradient) in the grid frame G, and back. */
  Eigen::Vector3d VectorToGrid(const Eigen::Vector3d& v_W) const {
    return axis_aligned() ? v_W : Eigen::Vector3d(direction.transpose() * v_W);
  }
  Eigen::Vector3d VectorToWorld(const Eigen::Vector3d& v_G) const {
    return axis_aligned() ? v_G : Eigen::Vector3d(direction * v_G);
  }
  /** Continuous index coordinates of a world point (voxel centres at integers). */
  Eigen::Vector3d ToIndex(const Eigen::Vector3d& p_W) const {
    if (axis_aligned()) return (p_W - origin).cwiseQuotient(spacing);
    return (direction.transpose() * (p_W - origin)).cwiseQuotient(spacing);
  }
  /** World box holding the index box [lo, hi] (continuous index coordinates), mm: the box itself
   * for an axis-aligned grid, else the bounds of its eight turned corners. */
  Eigen::AlignedBox3d WorldBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
  /** World box covered by the voxels (centres ± half a voxel), mm. */
  Eigen::AlignedBox3d Bounds() const {
    if (!axis_aligned())
      return WorldBox(Eigen::Vector3d::Constant(-0.5),
                      dims.cast<double>() - Eigen::Vector3d::Constant(0.5));
    const Eigen::Vector3d half = 0.5 * spacing;
    return {origin - half, origin + spacing.cwiseProduct(dims.cast<double>()) - half};
  }
};

/** Why `direction` cannot be a grid's direction (not finite, or its columns not orthonormal to
 * within 1e-4), or empty when it can. */
std::string DirectionProblem(const Eigen::Matrix3d& direction);
/** The 3 x 3 matrix as "[[a, b, c], [d, e, f], [g, h, i]]" (rows), for messages and `info`. */
std::string MatrixText(const Eigen::Matrix3d& m);

/** Integer labels (8 or 16 bit in the source; held as 16 bit). 0 is background. */
class LabelVolume {
 public:
  LabelVolume() = default;
  LabelVolume(GridGeometry geometry, std::vector<std::uint16_t> labels, int bits_per_label);

  const GridGeometry& geometry() const { return geometry_; }
  const std::vector<std::uint16_t>& labels() const { return labels_; }  // (num_voxels)
  std::vector<std::uint16_t>& mutable_labels() { return labels_; }
  int bits_per_label() const { return bits_per_label_; }
  std::uint16_t at(int i, int j, int k) const { return labels_[geometry_.Index(i, j, k)]; }

  /** Voxel count of every label present, background included. */
  std::map<std::uint16_t, std::size_t> LabelCounts() const;

 private:
  GridGeometry geometry_;
  std::vector<std::uint16_t> labels_;
  int bits_per_label_ = 8;
};

/** Float values on a grid: intensities, or a material's occupancy in [0, 1]. Outside the grid the
 * value is `outside` (0 by default), so a cropped occupancy grid reads 0 beyond its box. */
class ScalarVolume {
 public:
  ScalarVolume() = default;
  ScalarVolume(GridGeometry geometry, std::vector<float> values, float outside = 0.0f);

  const GridGeometry& geometry() const { return geometry_; }
  const std::vector<float>& values() const { return values_; }  // (num_voxels)
  std::vector<float>& mutable_values() { return values_; }
  float outside() const { return outside_; }
  float at(int i, int j, int k) const { return values_[geometry_.Index(i, j, k)]; }

  /** Trilinear interpolation at a world point, mm. */
  float Sample(const Eigen::Vector3d& p_W) const { return SampleIndex(geometry_.ToIndex(p_W)); }
  /** Trilinear interpolation at continuous index coordinates (voxel centres at integers): what a
   * ray stepping through the grid in index space calls, without the world-to-index division. */
  float SampleIndex(const Eigen::Vector3d& q) const;
  /** Gradient of the trilinear field by central differences half a voxel either side, per mm,
   * in W. */
  Eigen::Vector3d Gradient(const Eigen::Vector3d& p_W) const {
    return geometry_.VectorToWorld(GradientIndex(geometry_.ToIndex(p_W)));
  }
  /** The same gradient at continuous index coordinates, per mm, in the grid frame G (along the
   * index axes; GridGeometry::VectorToWorld turns it into W). */
  Eigen::Vector3d GradientIndex(const Eigen::Vector3d& q) const;
  /** Smallest and largest value held. */
  std::pair<float, float> Range() const;

 private:
  // Samples whose neighbourhood reaches the grid's faces or beyond, voxel by voxel with checks.
  float SampleIndexNearFaces(const Eigen::Vector3d& q) const;
  Eigen::Vector3d GradientIndexNearFaces(const Eigen::Vector3d& q) const;

  GridGeometry geometry_;
  std::vector<float> values_;
  float outside_ = 0.0f;
  // The per-sample tests' limits and the strides, from dims once (a grid's dims never change):
  // trilinear samples read no voxel outside for 0 <= q < trilinear_end_, gradients for
  // 0.5 <= q < gradient_end_ (a voxel nearer the far x-face: their x-rows read four voxels).
  Eigen::Vector3d trilinear_end_ = Eigen::Vector3d::Zero(), gradient_end_ = Eigen::Vector3d::Zero();
  std::size_t stride_y_ = 0, stride_z_ = 0;
  // 1 / spacing in (x, y, z, 0) lanes: the gradient multiplies, not divides.
  using Float4 = float __attribute__((vector_size(16)));
  Float4 inverse_spacing_ = {1.0f, 1.0f, 1.0f, 0.0f};
};

namespace internal {

using Double2 = double __attribute__((vector_size(16)));

// The trilinear blend of a cell's corners at fractions (fx, fy, fz) in [0, 1), given as the
// x-pairs (c0yz, c1yz) of its four x-edges: blended over z, then y, then x, two lanes at a time.
// Each blend a + f·(b − a) in double, f < 1, stays within a and b, so the result rounded to float
// stays within the corners, and equal finite corners give their value exactly (what the macro
// cells' empty and uniform claims need).
inline float Trilinear(Double2 y0z0, Double2 y1z0, Double2 y0z1, Double2 y1z1, double fx, double fy,
                       double fz) {
  const Double2 y0 = y0z0 + fz * (y0z1 - y0z0), y1 = y1z0 + fz * (y1z1 - y1z0);
  const Double2 x = y0 + fy * (y1 - y0);
  return float(x[0] + fx * (x[1] - x[0]));
}

}  // namespace internal

// Inline: the ray casters call these once per sample; almost every sample takes the interior path.
inline float ScalarVolume::SampleIndex(const Eigen::Vector3d& q) const {
  // 0 <= q < n − 1 per axis is floor(q) >= 0 and floor(q) + 1 < n; there floor is truncation, one
  // instruction, where std::floor takes some twenty without SSE4.1.
  if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.z() >= 0.0 && q.x() < trilinear_end_.x() &&
        q.y() < trilinear_end_.y() && q.z() < trilinear_end_.z()))
    return SampleIndexNearFaces(q);
  const int i = int(q.x()), j = int(q.y()), k = int(q.z());
  // The eight neighbours by strides, no per-voxel checks, as four x-pairs widened to double.
  const std::size_t sy = stride_y_, sz = stride_z_;
  const float* v = &values_[std::size_t(k) * sz + std::size_t(j) * sy + std::size_t(i)];
  auto pair = [](const float* p) {
    float __attribute__((vector_size(8))) r;
    std::memcpy(&r, p, sizeof r);
    return __builtin_convertvector(r, internal::Double2);
  };
  return internal::Trilinear(pair(v), pair(v + sy), pair(v + sz), pair(v + sz + sy), q.x() - i,
                             q.y() - j, q.z() - k);
}

inline Eigen::Vector3d ScalarVolume::GradientIndex(const Eigen::Vector3d& q) const {
  // The probes q ± ½·e_a share their fraction along a, g = frac(q_a − ½), and sit one voxel
  // apart, so their difference is the bilinear blend (over the other two axes) of
  // (1 − g)·(v[i+1] − v[i]) + g·(v[i+2] − v[i+1]) with i = floor(q_a − ½): 3×2×2 voxels per axis,
  // all inside the 3×3×3 block around q, read once instead of six separate trilinear samples.
  // The probe block reaches lo .. lo + 2, lo = floor(q − ½), and the bilinear axes base ..
  // base + 1, base = floor(q): both inside for 0 <= q − ½ < n − 2, where floor is truncation
  // (and x-rows read four voxels from lo: gradient_end_ keeps the fourth inside too).
  if (!(q.x() >= 0.5 && q.y() >= 0.5 && q.z() >= 0.5 && q.x() < gradient_end_.x() &&
        q.y() < gradient_end_.y() && q.z() < gradient_end_.z()))
    return GradientIndexNearFaces(q);
  int lo[3], base[3];
  double g[3], f[3];
  for (int a = 0; a < 3; ++a) {
    const double h = q[a] - 0.5;
    lo[a] = int(h);
    g[a] = h - lo[a];
    base[a] = int(q[a]);
    f[a] = q[a] - base[a];
  }
  // Each axis's four differences (rows of the other two axes at base and base + 1) side by side
  // in single precision, the way the voxels are held, from whole x-rows read at once (SSE2 has
  // no gather): a fraction of the instructions of voxel-by-voxel reads, and within a few 1e-7
  // of the same blends in double, relative to the voxel differences blended.
  using Float2 = float __attribute__((vector_size(8)));
  const std::size_t sy = stride_y_, sz = stride_z_;
  const float* values = values_.data();
  auto at = [&](int i, int j, int k) {
    return values + (std::size_t(k) * sz + std::size_t(j) * sy + std::size_t(i));
  };
  auto row4 = [](const float* p) {
    Float4 r;
    std::memcpy(&r, p, sizeof r);
    return r;
  };
  // Voxels (i, i + 1) of two rows as one vector: p[0], p[1], p[d], p[d + 1].
  auto pairs = [](const float* p, std::size_t d) {
    Float2 a, b;
    std::memcpy(&a, p, sizeof a);
    std::memcpy(&b, p + d, sizeof b);
    return __builtin_shufflevector(a, b, 0, 1, 2, 3);
  };
  auto difference = [](Float4 v0, Float4 v1, Float4 v2, double fraction) {
    const float ga = float(fraction);
    return (1.0f - ga) * (v1 - v0) + ga * (v2 - v1);
  };
  // Along x: four x-rows from lo (y, z at base and base + 1), turned into columns x = lo .. lo + 2.
  const float* px = at(lo[0], base[1], base[2]);
  const Float4 r0 = row4(px), r1 = row4(px + sy), r2 = row4(px + sz), r3 = row4(px + sz + sy);
  const Float4 t0 = __builtin_shufflevector(r0, r1, 0, 4, 1, 5),
               t1 = __builtin_shufflevector(r2, r3, 0, 4, 1, 5),
               t2 = __builtin_shufflevector(r0, r1, 2, 6, 3, 7),
               t3 = __builtin_shufflevector(r2, r3, 2, 6, 3, 7);
  const Float4 dx = difference(__builtin_shufflevector(t0, t1, 0, 1, 4, 5),
                               __builtin_shufflevector(t0, t1, 2, 3, 6, 7),
                               __builtin_shufflevector(t2, t3, 0, 1, 4, 5), g[0]);
  // Along y: x pairs at base, z at base and base + 1, for y = lo .. lo + 2 (lanes (x, z) turned
  // into (z, x) order).
  const float* py = at(base[0], lo[1], base[2]);
  const Float4 dy_xz = difference(pairs(py, sz), pairs(py + sy, sz), pairs(py + 2 * sy, sz), g[1]);
  const Float4 dy = __builtin_shufflevector(dy_xz, dy_xz, 0, 2, 1, 3);
  // Along z: x pairs at base, y at base and base + 1, for z = lo .. lo + 2.
  const float* pz = at(base[0], base[1], lo[2]);
  const Float4 dz = difference(pairs(pz, sy), pairs(pz + sz, sy), pairs(pz + 2 * sz, sy), g[2]);
  // Each axis's d over its other two axes (b, c) at (base, base), (base + 1, base), (base,
  // base + 1), (base + 1, base + 1), turned into four vectors of (x, y, z) lanes and blended over
  // b, then c, all three axes at once.
  const Float4 zero = {}, xy01 = __builtin_shufflevector(dx, dy, 0, 4, 1, 5),
               xy23 = __builtin_shufflevector(dx, dy, 2, 6, 3, 7),
               z01 = __builtin_shufflevector(dz, zero, 0, 4, 1, 5),
               z23 = __builtin_shufflevector(dz, zero, 2, 6, 3, 7);
  const Float4 e0 = __builtin_shufflevector(xy01, z01, 0, 1, 4, 5),
               e1 = __builtin_shufflevector(xy01, z01, 2, 3, 6, 7),
               e2 = __builtin_shufflevector(xy23, z23, 0, 1, 4, 5),
               e3 = __builtin_shufflevector(xy23, z23, 2, 3, 6, 7);
  const Float4 fb = {float(f[1]), float(f[2]), float(f[0]), 0.0f},
               fc = {float(f[2]), float(f[0]), float(f[1]), 0.0f};
  const Float4 near_c = e0 + fb * (e1 - e0), far_c = e2 + fb * (e3 - e2);
  const Float4 grad = (near_c + fc * (far_c - near_c)) * inverse_spacing_;
  return {grad[0], grad[1], grad[2]};
}

/** The indicator of one label as an occupancy grid cropped to the label's bounding box plus one
 * voxel of margin (trilinear sampling of it is the partial-volume occupancy). An absent label
 * gives an empty grid. */
ScalarVolume LabelIndicator(const LabelVolume& volume, std::uint16_t label);

/** A coarser grid: the mean of each factor³ block of voxels (partial blocks at the far edges
 * average what they hold), its centre at the block's centre. factor 1 returns a copy. */
ScalarVolume Downsample(const ScalarVolume& volume, int factor);

}  // namespace superz
