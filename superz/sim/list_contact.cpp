#include "superz/sim/list_contact.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace superz {
namespace {

// Fronts that a plane fit accepts at most this steep (depth per lateral mm, about 74°): steeper
// surfaces are silhouettes, answered by the runs' columns.
constexpr double kMaxSlope = 3.5;
constexpr double kMinFitCosine = 0.26;  // cos 75°: a flatter fit is left to the columns
// The plane fit's window, (2r + 1)² pixels. 7 × 7 averages the fronts' steps better but reaches
// past the curvature of small features; 5 × 5 is the better compromise on the phantoms.
constexpr int kFitRadius = 2;

// The label materials' occupancies, on whose 0.5-isosurfaces the runs end.
std::vector<const ScalarVolume*> Occupancies(const std::vector<RenderMaterial>& materials) {
  std::vector<const ScalarVolume*> fields;
  for (const RenderMaterial& m : materials)
    fields.push_back(m.field && !m.is_transfer() ? m.field.get() : nullptr);
  return fields;
}

/** Least squares of a plane value = c0 + c1·a + c2·b over pixel offsets (a, b) from a point. The
 * normal equations' sums as scalars: accumulating Eigen's 3 × 3 on the stack stalled on store
 * forwarding, and the matrix is symmetric. */
struct PixelPlaneFit {
  double count = 0, sa = 0, sb = 0, saa = 0, sab = 0, sbb = 0, r1 = 0, ra = 0, rb = 0;
  void Add(double a, double b, double value) {
    count += 1;
    sa += a;
    sb += b;
    saa += a * a;
    sab += a * b;
    sbb += b * b;
    r1 += value;
    ra += a * value;
    rb += b * value;
  }
  /** (c0, c1, c2); false with fewer than four points or a degenerate spread. */
  bool Solve(Eigen::Vector3d* c) const {
    if (count < 4) return false;
    Eigen::Matrix3d normal_matrix;
    normal_matrix << count, sa, sb, sa, saa, sab, sb, sab, sbb;
    if (!(normal_matrix.determinant() > 1e-6)) return false;
    *c = normal_matrix.ldlt().solve(Eigen::Vector3d(r1, ra, rb));
    return c->allFinite();
  }
};

/** From image point (u, v) to the nearest point of pixel (x, y)'s square, in pixels (zero
 * inside it). */
Eigen::Vector2d ToPixelSquare(int x, int y, double u, double v) {
  const auto axis = [](int lo, double t) {
    return t < lo ? lo - t : (t > lo + 1 ? lo + 1 - t : 0.0);
  };
  return {axis(x, u), axis(y, v)};
}

}  // namespace

const char* ToString(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::kNone:
      return "none";
    case SurfaceKind::kFront:
      return "front";
    case SurfaceKind::kBack:
      return "back";
    case SurfaceKind::kSide:
      return "side";
  }
  return "none";
}

ListContact::ListContact(const SuperZBuffer& buffer, const Camera& camera,
                         const std::vector<RenderMaterial>& materials)
    : camera_(&camera), runs_(buffer, &camera, Occupancies(materials)) {}

double ListContact::PixelSize(double u, double v, double z) const {
  return (camera_->Unproject(u + 1, v, z) - camera_->Unproject(u, v, z)).norm();
}

int ListContact::MaterialAt(const Eigen::Vector3d& p_W, long* work) const {
  const Eigen::Vector3d q = camera_->Project(p_W);
  if (!q.allFinite()) return -1;
  const int r = runs_.RunAt(int(std::floor(q.x())), int(std::floor(q.y())), q.z(), -1, work);
  return r < 0 ? -1 : runs_.material(std::uint32_t(r));
}

bool ListContact::MayTouch(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                           double reach) const {
  const Eigen::Vector3d a = camera_->Project(a_W), b = camera_->Project(b_W);
  if (!a.allFinite() || !b.allFinite()) return false;
  const double pixels = reach / PixelSize(a.x(), a.y(), a.z()) + 1.0;
  const double depth = reach + runs_.step();
  return runs_.MayHoldRuns(std::min(a.x(), b.x()) - pixels, std::min(a.y(), b.y()) - pixels,
                           std::min(a.z(), b.z()) - depth, std::max(a.x(), b.x()) + pixels,
                           std::max(a.y(), b.y()) + pixels, std::max(a.z(), b.z()) + depth);
}

bool ListContact::IsSilhouette(int m, int x, int y, double z, double slack, long* work) const {
  const std::size_t p = std::size_t(y) * runs_.width() + x;
  for (std::uint32_t r = runs_.begin(p); r < runs_.end(p); ++r) {
    ++*work;
    if (runs_.material(r) == m && runs_.front(r) <= z + slack && runs_.back(r) >= z - slack)
      return false;
  }
  return true;
}

ListContact::Fit ListContact::FitRunField(int m, double u, double v, double z_ref, bool front,
                                          long* work) const {
  Fit fit;
  const int i0 = int(std::floor(u)), j0 = int(std::floor(v));
  const double pixel = PixelSize(u, v, z_ref);
  PixelPlaneFit plane;
  const std::uint32_t* pixel_runs = runs_.offsets();
  const std::uint16_t* materials = runs_.materials();
  const float* surface = front ? runs_.fronts() : runs_.backs();
  long visited = 0;
  for (int dy = -kFitRadius; dy <= kFitRadius; ++dy)
    for (int dx = -kFitRadius; dx <= kFitRadius; ++dx) {
      const int x = i0 + dx, y = j0 + dy;
      if (x < 0 || y < 0 || x >= runs_.width() || y >= runs_.height()) continue;
      const std::size_t p = std::size_t(y) * runs_.width() + x;
      // The run of m whose front (back) continues the reference surface.
      double best = INFINITY;
      visited += pixel_runs[p + 1] - pixel_runs[p];
      for (std::uint32_t r = pixel_runs[p]; r < pixel_runs[p + 1]; ++r) {
        if (materials[r] != m) continue;
        const double value = surface[r];
        if (std::abs(value - z_ref) < std::abs(best - z_ref)) best = value;
      }
      const double reach = (1 + std::max(std::abs(dx), std::abs(dy))) * pixel * kMaxSlope;
      if (!(std::abs(best - z_ref) <= reach + runs_.step())) continue;
      plane.Add(x + 0.5 - u, y + 0.5 - v, best);
    }
  *work += visited;
  Eigen::Vector3d c;  // depth at (u, v), per px in x, y
  if (!plane.Solve(&c)) return fit;
  fit.depth = c[0] + EndShift(m);  // the run ends' surface
  const Camera& cam = *camera_;
  const Eigen::Vector3d tx = cam.Unproject(u + 0.5, v, fit.depth + 0.5 * c[1]) -
                             cam.Unproject(u - 0.5, v, fit.depth - 0.5 * c[1]);
  const Eigen::Vector3d ty = cam.Unproject(u, v + 0.5, fit.depth + 0.5 * c[2]) -
                             cam.Unproject(u, v - 0.5, fit.depth - 0.5 * c[2]);
  Eigen::Vector3d n = tx.cross(ty);
  if (!n.allFinite() || !(n.norm() > 1e-12)) return fit;
  n.normalize();
  const double facing = n.dot(cam.PixelRay(u, v).direction);
  if (front == (facing > 0)) n = -n;  // fronts face the eye, backs face away
  fit.normal = n;
  fit.point = cam.Unproject(u, v, fit.depth);
  fit.ok = std::abs(facing) >= kMinFitCosine;
  return fit;
}

ListContact::Column ListContact::NearestColumn(double u, double v, double z, double pixel,
                                               double reach, int rp,
                                               const std::vector<std::uint8_t>& blocking,
                                               long* work) const {
  // A pixel or run is skipped only when it must lie farther than the best by more than rounding,
  // and ties go to the earliest run as in row order, so the answer is that of the full scan; the
  // point's own pixel comes first, where the nearest run usually is.
  constexpr double kMargin = 1e-9;  // mm, relative in the squared test
  Column best;
  const double half_step = 0.5 * runs_.step();
  const std::uint32_t* pixel_runs = runs_.offsets();
  const float* fronts = runs_.fronts();
  const float* backs = runs_.backs();
  const std::uint16_t* materials = runs_.materials();
  const std::uint8_t* blocks = blocking.data();
  long visited = 0;
  const auto visit = [&](int x, int y) {
    const Eigen::Vector2d to_square = ToPixelSquare(x, y, u, v);
    const double lateral = pixel * to_square.norm();
    if (lateral > reach) return;
    if (lateral > 0 && lateral > best.distance + kMargin) return;
    const std::size_t p = std::size_t(y) * runs_.width() + x;
    for (std::uint32_t r = pixel_runs[p]; r < pixel_runs[p + 1]; ++r) {
      ++visited;
      // Fronts are sorted: the rest lie further still (whatever their material's shift).
      if (z < fronts[r] - half_step - reach) break;
      const int m = materials[r];
      if (!blocks[m]) continue;
      const double shift = EndShift(m);
      const double fs = fronts[r] + shift;
      const double bs = backs[r] + shift;
      if (z > bs + reach) continue;
      const double dz = std::max({0.0, fs - z, z - bs});
      double d;
      if (lateral == 0 && dz == 0) {
        d = -std::min(z - fs, bs - z);
      } else {
        // Outside the column: never nearer than a point inside one, and hypot only for a run
        // that may be nearer than the best.
        if (best.distance < 0) continue;
        const double side = lateral;
        if (side * side + dz * dz > best.distance * best.distance * (1 + kMargin)) continue;
        d = std::hypot(side, dz);
      }
      if (d < best.distance || (d == best.distance && r < best.run)) {
        best.distance = d;
        best.material = m;
        best.run = r;
        best.offset << to_square, (fs - z > 0 ? fs - z : (z - bs > 0 ? bs - z : 0.0));
      }
    }
  };
  const int i0 = int(std::floor(u)), j0 = int(std::floor(v));
  const bool own = i0 >= 0 && j0 >= 0 && i0 < runs_.width() && j0 < runs_.height();
  if (own) visit(i0, j0);
  for (int y = std::max(0, j0 - rp); y <= std::min(runs_.height() - 1, j0 + rp); ++y) {
    const double row = pixel * std::abs(ToPixelSquare(i0, y, u, v).y());
    if (row > 0 && row > best.distance + kMargin) continue;
    for (int x = std::max(0, i0 - rp); x <= std::min(runs_.width() - 1, i0 + rp); ++x)
      if (!(own && x == i0 && y == j0)) visit(x, y);
  }
  *work += visited;
  return best;
}

ListContact::Silhouette ListContact::FitSilhouette(int m, double u, double v, double z, int cx,
                                                   int cy, long* work) const {
  Silhouette out;
  const int i0 = cx, j0 = cy;
  PixelPlaneFit plane;  // of L²
  double middles = 0;
  const double shift = EndShift(m);
  for (int dy = -kFitRadius; dy <= kFitRadius; ++dy)
    for (int dx = -kFitRadius; dx <= kFitRadius; ++dx) {
      const int x = i0 + dx, y = j0 + dy;
      if (x < 0 || y < 0 || x >= runs_.width() || y >= runs_.height()) continue;
      const std::size_t p = std::size_t(y) * runs_.width() + x;
      // The run of m nearest depth z (holding it, or the nearest end).
      double best_gap = INFINITY, length = 0, middle = 0;
      for (std::uint32_t r = runs_.begin(p); r < runs_.end(p); ++r) {
        ++*work;
        if (runs_.material(r) != m) continue;
        const double f = runs_.front(r) + shift, b = runs_.back(r) + shift;
        const double gap = std::max({0.0, f - z, z - b});
        if (gap < best_gap) best_gap = gap, length = b - f, middle = 0.5 * (f + b);
      }
      // A run far from z belongs to another part of the material, not to this rim.
      if (!(best_gap <= length)) continue;
      plane.Add(x + 0.5 - u, y + 0.5 - v, length * length);
      middles += middle;
    }
  Eigen::Vector3d c;
  if (!plane.Solve(&c)) return out;
  const double slope = std::hypot(c[1], c[2]);  // mm² per pixel
  if (!(slope > 1e-9)) return out;
  // L² grows inward: the outward normal is down its gradient (image y runs down, W's up up).
  const Eigen::Vector3d n = -(c[1] * camera_->right() - c[2] * camera_->up());
  out.normal = n.normalized();
  out.inside = c[0] / slope;
  out.middle = middles / plane.count;
  out.radius = slope / PixelSize(u, v, z) / 8.0;
  out.ok = out.normal.allFinite() && out.radius > 0 && std::isfinite(out.radius);
  return out;
}

ListSurface ListContact::Nearest(const Eigen::Vector3d& p_W, double reach,
                                 const std::vector<std::uint8_t>& blocking) const {
  ListSurface out;
  const Eigen::Vector3d q = camera_->Project(p_W);
  if (!q.allFinite() || !(reach >= 0)) return out;
  const double u = q.x(), v = q.y(), z = q.z();
  const int i0 = int(std::floor(u)), j0 = int(std::floor(v));
  const double pixel = PixelSize(u, v, z);
  const int rp = std::min(kMaxReachPixels, int(std::ceil(reach / pixel)));
  if (!runs_.MayHoldRuns(u - rp - 1, v - rp - 1, z - reach - runs_.step(), u + rp + 1, v + rp + 1,
                         z + reach + runs_.step()))
    return out;

  // Pass 1: the runs as columns, the nearest over the blocking materials.
  const Eigen::Vector3d along = camera_->PixelRay(u, v).direction;
  const Column column = NearestColumn(u, v, z, pixel, reach, rp, blocking, &out.work);
  const double best = column.distance;
  if (column.material < 0 || best > reach) return out;
  const int m = column.material;
  const double best_front = runs_.front(column.run), best_back = runs_.back(column.run);
  const Eigen::Vector3d& best_offset = column.offset;
  const double fs = best_front + EndShift(m);
  const double bs = best_back + EndShift(m);

  // The columns' answer: which part of the boundary is nearest (in front of, behind or beside
  // the column; inside, the nearest exit among the front, the back and the nearest pixel whose
  // runs of m do not hold z), its distance and the direction away from it.
  const auto image_to_world = [&](const Eigen::Vector3d& d) -> Eigen::Vector3d {
    return pixel * d.x() * camera_->right() - pixel * d.y() * camera_->up() +
           d.z() * camera_->forward();
  };
  SurfaceKind kind = SurfaceKind::kSide;
  double distance = best;
  Eigen::Vector3d normal = -image_to_world(best_offset);
  if (best < 0) {
    kind = (z - fs <= bs - z) ? SurfaceKind::kFront : SurfaceKind::kBack;
    normal = kind == SurfaceKind::kFront ? Eigen::Vector3d(-along) : along;
    for (int y = std::max(0, j0 - rp); y <= std::min(runs_.height() - 1, j0 + rp); ++y)
      for (int x = std::max(0, i0 - rp); x <= std::min(runs_.width() - 1, i0 + rp); ++x) {
        const Eigen::Vector2d to_square = ToPixelSquare(x, y, u, v);
        const double edge = pixel * to_square.norm();
        // The silhouette lies between the centres of a pixel with a run and one without, on
        // average at the pixel's edge: an exit `edge` away.
        if (edge == 0 || edge >= -distance) continue;
        if (!IsSilhouette(m, x, y, z - EndShift(m), kMaxSlope * edge, &out.work)) continue;
        distance = -edge;
        kind = SurfaceKind::kSide;
        normal = image_to_world(Eigen::Vector3d(to_square.x(), to_square.y(), 0));
      }
  } else if (best_offset.z() != 0 &&
             std::abs(best_offset.z()) >= pixel * best_offset.head<2>().norm()) {
    kind = best_offset.z() > 0 ? SurfaceKind::kFront : SurfaceKind::kBack;
  }
  // The columns place a silhouette to half a pixel and turn its normal toward a pixel's square;
  // the runs' lengths across the rim do better, where they agree with the columns to a pixel.
  struct Rim {
    bool ok = false;
    bool steep = false;  // the surface there is steeper than a fitted plane may be (kMaxSlope)
    double distance = 0;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  };
  const auto rim_answer = [&](double columns) {  // the columns' distance
    Rim answer;
    // Outside, the pixels around the nearest column: the point's own may see none of the rim.
    const auto column_pixel = [](double t, double to_square) {
      if (to_square == 0) return int(std::floor(t));
      const int edge = int(std::lround(t + to_square));
      return to_square > 0 ? edge : edge - 1;
    };
    const Silhouette rim = FitSilhouette(m, u, v, z, column_pixel(u, best_offset.x()),
                                         column_pixel(v, best_offset.y()), &out.work);
    if (!rim.ok || !(std::abs(-rim.inside * pixel - columns) <= pixel)) return answer;
    // Across the rim (s inward across the view, t along it from the runs' middles) the surface
    // is the parabola s = t²/2R: the point's nearest point on it by Newton's method, from t.
    const double s = rim.inside * pixel, t = z - rim.middle, R = rim.radius;
    double foot = t;
    for (int i = 0; i < 8; ++i) {
      const double g = (foot * foot / (2 * R) - s) * foot / R + (foot - t);
      const double h = (3 * foot * foot / (2 * R) - s) / R + 1;
      if (!(h > 0)) break;
      foot -= g / h;
    }
    const double ds = foot * foot / (2 * R) - s, dt = foot - t;
    answer.distance = std::hypot(ds, dt) * (s > t * t / (2 * R) ? -1.0 : 1.0);
    answer.normal = (rim.normal + (foot / R) * camera_->forward()).normalized();
    answer.steep = std::abs(foot) / R < 1.0 / kMaxSlope;
    answer.ok = std::isfinite(answer.distance) && answer.normal.allFinite() &&
                std::abs(answer.distance - columns) <= pixel;
    return answer;
  };
  if (kind == SurfaceKind::kSide) {
    if (const Rim rim = rim_answer(distance); rim.ok) distance = rim.distance, normal = rim.normal;
  }
  if (!normal.allFinite() || !(normal.norm() > 1e-12)) normal = -along;
  out.material = m;
  out.distance = distance;
  out.normal_W = normal.normalized();
  out.kind = kind;

  // A plane fitted through the runs' fronts (backs) around the point is far more accurate than
  // the columns' steps wherever the surface is no steeper than 75° to the view; silhouettes keep
  // the columns' answer, and so does an inside point nearer a side exit than the plane.
  const bool front =
      best < 0 ? kind != SurfaceKind::kBack || z - fs <= bs - z : z <= 0.5 * (fs + bs);
  // Where the surface is steeper than a plane fit may follow, a fit sees only its flatter side and
  // tilts toward the view: the rim's answer stands.
  const Rim rim = kind != SurfaceKind::kSide ? rim_answer(best) : Rim{};
  if (rim.ok && rim.steep) {
    out.distance = rim.distance;
    out.normal_W = rim.normal;
    out.kind = SurfaceKind::kSide;
    return out;
  }
  Fit fit = FitRunField(m, u, v, front ? best_front : best_back, front, &out.work);
  if (!fit.ok) return out;
  double d = fit.normal.dot(p_W - fit.point);
  if (std::abs(d) > 0.5 * pixel) {
    // On a curved surface the plane under the point is not the nearest one: fit again under the
    // foot of the point on the first plane.
    const Eigen::Vector3d foot = camera_->Project(p_W - d * fit.normal);
    const Fit again = FitRunField(m, foot.x(), foot.y(), foot.z(), front, &out.work);
    if (again.ok) {
      fit = again;
      d = fit.normal.dot(p_W - fit.point);
    }
  }
  if (best < 0 && kind == SurfaceKind::kSide && distance > d) return out;
  // Outside, beside a column: the point is outside every run, so a plane that puts it inside (a
  // steep front fitted near a silhouette) or much farther than the column is the wrong surface.
  if (best >= 0 && kind == SurfaceKind::kSide && !(d > -0.5 * pixel && d <= best + pixel))
    return out;
  // Outside, a plane steeper than 60° to the view is a rim's flank, which the rim's own model
  // may place nearer.
  if (best >= 0 && rim.ok && std::abs(fit.normal.dot(along)) < 0.5 && rim.distance >= 0 &&
      rim.distance < d) {
    out.distance = rim.distance;
    out.normal_W = rim.normal;
    out.kind = SurfaceKind::kSide;
    return out;
  }
  out.distance = d;
  out.normal_W = fit.normal;
  out.kind = front ? SurfaceKind::kFront : SurfaceKind::kBack;
  return out;
}

}  // namespace superz
