#include "superz/sim/material_runs.h"

#include <algorithm>
#include <cmath>

namespace superz {

MaterialRuns::MaterialRuns(const SuperZBuffer& buffer, const Camera* camera,
                           const std::vector<const ScalarVolume*>& occupancy)
    : width_(buffer.width),
      height_(buffer.height),
      num_materials_(int(buffer.material_rects.size())),
      step_(buffer.step) {
  on_isosurface_.assign(std::size_t(num_materials_), 0);
  if (camera)
    for (std::size_t m = 0; m < on_isosurface_.size() && m < occupancy.size(); ++m)
      on_isosurface_[m] = occupancy[m] != nullptr;
  const std::size_t pixels = buffer.num_pixels();
  offset_.assign(pixels + 1, 0);
  front_.reserve(buffer.num_segments() / 2 + 16);
  back_.reserve(buffer.num_segments() / 2 + 16);
  material_.reserve(buffer.num_segments() / 2 + 16);
  // Segments of one run touch (z_back of one is z_front of the next), up to float rounding.
  const float join = float(0.01 * buffer.step);
  float lo = INFINITY, hi = -INFINITY;
  for (std::size_t p = 0; p < pixels; ++p) {
    const std::uint32_t first_run = std::uint32_t(front_.size());
    for (std::uint32_t s = buffer.offset[p]; s < buffer.offset[p + 1]; ++s) {
      const std::uint16_t m = buffer.material[s];
      // The material's latest run at this pixel, if any: lists are short, a backward scan is cheap.
      std::int64_t latest = -1;
      for (std::int64_t r = std::int64_t(front_.size()) - 1; r >= first_run; --r)
        if (material_[std::size_t(r)] == m) {
          latest = r;
          break;
        }
      if (latest >= 0 && buffer.z_front[s] <= back_[std::size_t(latest)] + join) {
        back_[std::size_t(latest)] = std::max(back_[std::size_t(latest)], buffer.z_back[s]);
      } else {
        front_.push_back(buffer.z_front[s]);
        back_.push_back(buffer.z_back[s]);
        material_.push_back(m);
      }
    }
    if (camera) {
      const int x = int(p % std::size_t(width_)), y = int(p / std::size_t(width_));
      MoveEndsToIsosurface(camera->PixelRay(x + 0.5, y + 0.5), occupancy, first_run);
    }
    offset_[p + 1] = std::uint32_t(front_.size());
    for (std::uint32_t r = first_run; r < front_.size(); ++r) {
      lo = std::min(lo, front_[r]);
      hi = std::max(hi, back_[r]);
    }
  }

  if (front_.empty()) return;
  cells_x_ = (width_ + kCellPixels - 1) / kCellPixels;
  cells_y_ = (height_ + kCellPixels - 1) / kCellPixels;
  depth0_ = lo;
  cells_z_ = int(std::floor((hi - lo) / kCellDepth)) + 1;
  cells_.assign(std::size_t(cells_x_) * cells_y_ * cells_z_, 0);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const std::size_t p = std::size_t(y) * width_ + x;
      const std::size_t column = std::size_t(y / kCellPixels) * cells_x_ + x / kCellPixels;
      for (std::uint32_t r = offset_[p]; r < offset_[p + 1]; ++r) {
        const int z0 = int((front_[r] - depth0_) / kCellDepth);
        const int z1 = std::min(cells_z_ - 1, int((back_[r] - depth0_) / kCellDepth));
        for (int z = z0; z <= z1; ++z) cells_[std::size_t(z) * cells_x_ * cells_y_ + column] = 1;
      }
    }
}

void MaterialRuns::MoveEndsToIsosurface(const Ray& ray,
                                        const std::vector<const ScalarVolume*>& occupancy,
                                        std::uint32_t first_run) {
  std::uint32_t kept = first_run;
  for (std::uint32_t r = first_run; r < front_.size(); ++r) {
    const std::size_t m = material_[r];
    const ScalarVolume* field = on_isosurface_[m] ? occupancy[m] : nullptr;
    if (field) {
      const auto inside = [&](double z) {
        return field->Sample(ray.origin + ray.direction * (z / ray.depth_per_unit_length)) >= 0.5f;
      };
      // March in quarter voxels (or half steps) from a step before the first sample, where the
      // occupancy is still below 1/2, to the crossing, then bisect; the same from the back.
      const double h = 0.5 * std::min(step_, 0.5 * field->geometry().spacing.minCoeff());
      const double lo = front_[r] - step_, hi = back_[r] + step_;
      double out = lo, z = lo;
      while (z <= hi && !inside(z)) out = z, z += h;
      if (z > hi) continue;  // never reaches 1/2: the rim of a surface the ray grazes
      const auto bisect = [&](double a, double b) {  // inside(b) and not inside(a)
        for (int i = 0; i < 12; ++i) {
          const double mid = 0.5 * (a + b);
          (inside(mid) ? b : a) = mid;
        }
        return 0.5 * (a + b);
      };
      const double front = z == lo ? lo : bisect(out, z);
      double in = hi;
      out = hi;
      while (in > front && !inside(in)) out = in, in -= h;
      const double back = in <= front ? front : (in == hi ? hi : bisect(out, in));
      front_[r] = float(front);
      back_[r] = float(back);
    }
    front_[kept] = front_[r];
    back_[kept] = back_[r];
    material_[kept] = material_[r];
    ++kept;
  }
  front_.resize(kept);
  back_.resize(kept);
  material_.resize(kept);
  // Keep the pixel's runs sorted by front (moved ends may pass one another); lists are short.
  for (std::uint32_t i = first_run + 1; i < kept; ++i)
    for (std::uint32_t j = i; j > first_run && front_[j] < front_[j - 1]; --j) {
      std::swap(front_[j], front_[j - 1]);
      std::swap(back_[j], back_[j - 1]);
      std::swap(material_[j], material_[j - 1]);
    }
}

int MaterialRuns::RunAt(int x, int y, double z, int material, long* work) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return -1;
  const std::size_t p = std::size_t(y) * width_ + x;
  int found = -1;
  for (std::uint32_t r = offset_[p]; r < offset_[p + 1]; ++r) {
    ++*work;
    if (front_[r] > z) break;  // sorted by front: nothing further can hold z
    if (z <= back_[r] && (material < 0 || material_[r] == material)) found = int(r);
  }
  return found;
}

bool MaterialRuns::MayHoldRuns(double x0, double y0, double z0, double x1, double y1,
                               double z1) const {
  if (cells_.empty()) return false;
  if (!(x0 <= x1 && y0 <= y1 && z0 <= z1)) return true;  // NaN: let the exact test decide
  const auto clamp_cell = [](double v, int n) {
    return int(std::clamp(std::floor(v), 0.0, double(n - 1)));
  };
  if (x1 < 0 || y1 < 0 || x0 >= width_ || y0 >= height_) return false;
  if (z1 < depth0_ || z0 > depth0_ + cells_z_ * kCellDepth) return false;
  const int cx0 = clamp_cell(x0 / kCellPixels, cells_x_),
            cx1 = clamp_cell(x1 / kCellPixels, cells_x_);
  const int cy0 = clamp_cell(y0 / kCellPixels, cells_y_),
            cy1 = clamp_cell(y1 / kCellPixels, cells_y_);
  const int cz0 = clamp_cell((z0 - depth0_) / kCellDepth, cells_z_);
  const int cz1 = clamp_cell((z1 - depth0_) / kCellDepth, cells_z_);
  for (int cz = cz0; cz <= cz1; ++cz)
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx)
        if (cells_[(std::size_t(cz) * cells_y_ + cy) * cells_x_ + cx]) return true;
  return false;
}

}  // namespace superz
