// Nearest surface points for the contact ground truth. The iso-surface search works on the
// directions from the query point p: d = min over unit u of t(u), the distance along u to the
// first crossing. A shell-by-shell march of well-spread rays finds the basin of that minimum (the
// first shell to hold a crossing bounds d from above, the previous one nearly from below); a
// pattern search over u then finds its bottom. The pattern is eight directions around the current
// one, turned by the golden angle at every step, so that a valley across the pattern (the
// rounded edge of a bar, a terrace of a binary indicator) does not stall it as a fixed compass
// would. An interpolated iso-surface ripples at the voxel scale and a binary one is terraced, so
// t(u) has many shallow hollows: a dense fan of rays around the best then looks over its
// neighbours, out as far as the coarse rays' spacing, and the pattern search settles in the
// deepest found. Any crossing is a surface point, so every trial only tests whether its ray is
// beyond the surface at the best distance so far (one sample) and bisects only when it is.

#include "superz/geometry/surface_distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "superz/base/check.h"

namespace superz {
namespace {

using Vec3 = Eigen::Vector3d;
using Sdf = std::function<double(const Vec3&)>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kGoldenAngle = kPi * (3.0 - 2.2360679774997897);  // rad
constexpr double kSdfStep = 1e-4;         // mm, central differences of an analytic SDF
constexpr double kOnSurface = 1e-10;      // mm, |sdf| that needs no Newton projection
constexpr int kDirections = 160;          // rays of the coarse search, about 0.28 rad apart
constexpr int kMaxSeeds = 3;              // basins refined: the nearest and two others
constexpr double kSeedSeparation = 0.7;   // rad between refined seeds, 2.5 ray spacings
constexpr double kFirstAngle = 0.15;      // rad, the pattern's first step, half a ray spacing
constexpr int kMaxPatternSteps = 100;     // a bound, far above the 10 to 30 steps taken
constexpr double kBisectFraction = 1e-3;  // of the resolution: crossings are bisected this close
constexpr double kFanReach = 2.0;         // voxels across the surface, the fan's radius, plus
constexpr double kFanAngle = 0.2;         // rad, as far as a point lies from the nearest coarse ray
constexpr double kFanSpacing = 0.25;      // voxels between the fan's rays on the surface, or
constexpr int kFanRays = 16;              // rays along a radius, at most

Vec3 SdfGradient(const Sdf& sdf, const Vec3& p, long* work) {
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    Vec3 h = Vec3::Zero();
    h[a] = kSdfStep;
    g[a] = (sdf(p + h) - sdf(p - h)) / (2.0 * kSdfStep);
  }
  *work += 6;
  return g;
}

/** Unit directions spread evenly over the sphere (a Fibonacci lattice). */
const std::array<Vec3, kDirections>& SphereDirections() {
  static const std::array<Vec3, kDirections> directions = [] {
    std::array<Vec3, kDirections> d;
    for (int i = 0; i < kDirections; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / kDirections;
      const double r = std::sqrt(1.0 - z * z);
      d[i] = Vec3(r * std::cos(kGoldenAngle * i), r * std::sin(kGoldenAngle * i), z);
    }
    return d;
  }();
  return directions;
}

/** Any two unit vectors completing u to an orthonormal basis. */
void Basis(const Vec3& u, Vec3* e1, Vec3* e2) {
  const Vec3 helper = std::abs(u.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  *e1 = u.cross(helper).normalized();
  *e2 = u.cross(*e1);
}

void CheckIsoArguments(double iso, double max_distance, double resolution) {
  std::ostringstream s;
  if (!std::isfinite(iso))
    s << "NearestOnIsoSurface: iso: found " << iso << ", expected a finite occupancy";
  else if (!std::isfinite(max_distance) || max_distance <= 0.0)
    s << "NearestOnIsoSurface: max_distance: found " << max_distance
      << ", expected a finite distance > 0 mm";
  else if (!std::isfinite(resolution) || resolution <= 0.0)
    s << "NearestOnIsoSurface: resolution: found " << resolution
      << ", expected a finite length > 0 mm";
  if (!s.str().empty()) throw InputError(s.str());
}

/** The search from one query point. g(x) is the occupancy less iso, negated for an inside point,
 * so that g < 0 on the query point's side (g <= 0 for an inside one, whose own value may be iso)
 * and the surface lies where a ray first turns "beyond". */
class IsoSearch {
 public:
  IsoSearch(const ScalarVolume& occupancy, const Vec3& p, double iso, double resolution)
      : occupancy_(occupancy),
        p_(p),
        iso_(iso),
        resolution_(resolution),
        tolerance_(kBisectFraction * resolution),
        occupancy_p_(occupancy.Sample(p)),
        inside_(occupancy_p_ >= iso),
        g_p_(G(occupancy_p_)),
        g_outside_(G(occupancy.outside())) {}

  bool inside() const { return inside_; }
  long work() const { return work_; }
  double g_p() const { return g_p_; }
  double g_outside() const { return g_outside_; }
  bool Beyond(double g) const { return inside_ ? g > 0.0 : g >= 0.0; }

  double GAt(double t, const Vec3& u) {
    ++work_;
    return G(double(occupancy_.Sample(p_ + t * u)));
  }

  /** The crossing in (a, b] along u, a on p's side with value ga, b beyond with gb: regula falsi
   * (Illinois), with a bisection every fourth step so that the bracket always shrinks. */
  double Crossing(const Vec3& u, double a, double ga, double b, double gb) {
    int kept = 0;  // +1: b was replaced last, -1: a was
    for (int i = 0; i < 64 && b - a > tolerance_; ++i) {
      double t = i % 4 == 3 ? 0.5 * (a + b) : (a * gb - b * ga) / (gb - ga);
      if (!(t > a && t < b)) t = 0.5 * (a + b);
      const double g = GAt(t, u);
      if (Beyond(g)) {
        b = t;
        gb = g;
        if (kept == 1) ga *= 0.5;
        kept = 1;
      } else {
        a = t;
        ga = g;
        if (kept == -1) gb *= 0.5;
        kept = -1;
      }
    }
    return 0.5 * (a + b);
  }

  /** Whether the ray along v crosses the surface before t; if so, where (*tv). step: mm, the
   * first step back from t to find the near side of the crossing. */
  bool Nearer(const Vec3& v, double t, double step, double* tv) {
    double b = t, gb = GAt(t, v);
    if (!Beyond(gb)) return false;
    double a = 0.0, ga = g_p_;
    for (double back = step; t - back > 0.0; back *= 2.0) {
      const double g = GAt(t - back, v);
      if (!Beyond(g)) {
        a = t - back;
        ga = g;
        break;
      }
      b = t - back;
      gb = g;
    }
    *tv = Crossing(v, a, ga, b, gb);
    return *tv < t;
  }

  /** Pattern search over the direction from (u, t), a crossing at distance t along u. */
  void Refine(Vec3* u, double* t, double coarse_step) {
    double alpha = kFirstAngle, phase = 0.0;
    for (int s = 0; s < kMaxPatternSteps && alpha * *t > 0.25 * resolution_; ++s) {
      Vec3 e1, e2;
      Basis(*u, &e1, &e2);
      const double back = std::clamp(alpha * *t, 4.0 * tolerance_, coarse_step);
      Vec3 best_u = *u;
      double best_t = *t;
      for (int j = 0; j < 8; ++j) {
        const double a = phase + j * kPi / 4.0;
        const Vec3 v =
            std::cos(alpha) * *u + std::sin(alpha) * (std::cos(a) * e1 + std::sin(a) * e2);
        double tv;
        if (Nearer(v, best_t, back, &tv)) {
          best_t = tv;
          best_u = v;
        }
      }
      phase += kGoldenAngle;
      if (best_t < *t) {
        *u = best_u.normalized();
        *t = best_t;
      } else {
        alpha *= 0.5;
      }
    }
  }

  /** A dense fan of rays around u, a disc of radius `reach` mm across the surface at
   * `spacing` mm: the iso-surface of an interpolated field ripples at the voxel scale, so the
   * pattern search may settle in a ripple's hollow (0.01 to 0.04 mm short of the deepest one);
   * the fan looks over the neighbouring hollows. Returns whether it found a nearer crossing. */
  bool Fan(Vec3* u, double* t, double reach, double spacing) {
    Vec3 e1, e2;
    Basis(*u, &e1, &e2);
    const int n = int(std::ceil(reach / spacing));
    const double back = std::min(spacing, *t);
    const Vec3 centre = *u;
    const double angle = spacing / *t;  // rad between rays
    bool found = false;
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        if ((i == 0 && j == 0) || i * i + j * j > n * n) continue;
        const Vec3 v = (centre + angle * (i * e1 + j * e2)).normalized();
        double tv;
        if (Nearer(v, *t, back, &tv)) {
          *t = tv;
          *u = v;
          found = true;
        }
      }
    return found;
  }

  Vec3 OutwardNormal(const Vec3& x) {
    work_ += 6;
    const Vec3 g = -occupancy_.Gradient(x);
    return g.norm() > 0.0 ? g.normalized() : Vec3::Zero();
  }

  /** The gradient averaged over the 3 x 3 x 3 voxel centres' offsets around x, binomial weights
   * (1 2 1 per axis): the field's gradient low-passed over a voxel either side. */
  Vec3 SmoothedOutwardNormal(const Vec3& x) {
    const Vec3& h = occupancy_.geometry().spacing;
    Vec3 g = Vec3::Zero();
    for (int k = -1; k <= 1; ++k)
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
          const double w = (2 - std::abs(i)) * (2 - std::abs(j)) * (2 - std::abs(k));
          g -= w * occupancy_.Gradient(
                       x + occupancy_.geometry().VectorToWorld(h.cwiseProduct(Vec3(i, j, k))));
        }
    work_ += 27 * 6;
    return g.norm() > 0.0 ? g.normalized() : Vec3::Zero();
  }

 private:
  double G(double occupancy) const { return inside_ ? iso_ - occupancy : occupancy - iso_; }

  const ScalarVolume& occupancy_;
  const Vec3 p_;
  const double iso_, resolution_, tolerance_;
  const double occupancy_p_;
  const bool inside_;
  const double g_p_, g_outside_;
  long work_ = 1;  // the sample at p
};

/** [t_in, t_out] of the ray p + t u, t >= 0, inside the box; t_in > t_out when it misses. */
void RayBox(const Vec3& p, const Vec3& u, const Eigen::AlignedBox3d& box, double* t_in,
            double* t_out) {
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (u[a] == 0.0) {
      if (p[a] < box.min()[a] || p[a] > box.max()[a]) lo = hi + 1.0;
      continue;
    }
    double t0 = (box.min()[a] - p[a]) / u[a], t1 = (box.max()[a] - p[a]) / u[a];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  *t_in = lo;
  *t_out = hi;
}

}  // namespace

std::string ToString(const SurfacePoint& point) {
  std::ostringstream s;
  s << "SurfacePoint{signed_distance " << point.signed_distance << " mm, normal ("
    << point.normal_W.x() << ", " << point.normal_W.y() << ", " << point.normal_W.z()
    << "), smoothed normal (" << point.smoothed_normal_W.x() << ", " << point.smoothed_normal_W.y()
    << ", " << point.smoothed_normal_W.z() << "), closest (" << point.closest_W.x() << ", "
    << point.closest_W.y() << ", " << point.closest_W.z() << ") mm, "
    << (point.valid ? "valid" : "not valid") << ", work " << point.work << "}";
  return s.str();
}

SurfacePoint NearestOnAnalytic(const Sdf& sdf, const Vec3& p_W) {
  SurfacePoint result;
  result.closest_W = p_W;
  const double d = sdf(p_W);
  result.work = 1;
  result.signed_distance = d;
  if (!std::isfinite(d) || !p_W.allFinite()) return result;
  const Vec3 g = SdfGradient(sdf, p_W, &result.work);
  // An exact SDF's gradient has length 1 wherever it is defined; it vanishes where the nearest
  // points surround p (a sphere's centre), and there is no normal to give.
  if (!g.allFinite() || g.norm() < 1e-3) return result;
  result.normal_W = g.normalized();
  result.smoothed_normal_W = result.normal_W;
  Vec3 c = p_W - d * result.normal_W;
  // p - d n is on the surface to the gradient's O(h^2) error; Newton steps remove the rest.
  for (int i = 0; i < 3; ++i) {
    const double dc = sdf(c);
    ++result.work;
    if (std::abs(dc) < kOnSurface) break;
    const Vec3 gc = SdfGradient(sdf, c, &result.work);
    if (!gc.allFinite() || gc.squaredNorm() < 1e-6) break;
    c -= dc * gc / gc.squaredNorm();
  }
  result.closest_W = c;
  result.valid = true;
  return result;
}

SurfacePoint NearestOnIsoSurface(const ScalarVolume& occupancy, const Vec3& p_W, double iso,
                                 double max_distance, double resolution) {
  CheckIsoArguments(iso, max_distance, resolution);
  SurfacePoint result;
  result.closest_W = p_W;
  const GridGeometry& grid = occupancy.geometry();
  if (!p_W.allFinite()) return result;
  IsoSearch search(occupancy, p_W, iso, resolution);
  result.signed_distance = search.inside() ? -max_distance : max_distance;
  result.work = search.work();
  if (grid.num_voxels() == 0) return result;  // a constant field has no surface

  // Sample reads `outside` beyond one voxel past the outermost centres: there the value is known.
  // (A turned grid: the world box holding that support.)
  const Eigen::AlignedBox3d support =
      grid.axis_aligned()
          ? Eigen::AlignedBox3d(grid.origin - grid.spacing,
                                grid.origin + grid.spacing.cwiseProduct(grid.dims.cast<double>()))
          : grid.WorldBox(Vec3::Constant(-1.0), grid.dims.cast<double>());
  const bool outside_beyond = search.Beyond(search.g_outside());
  if (!outside_beyond && support.exteriorDistance(p_W) > max_distance) return result;

  // Coarse search: all rays out together, one shell at a time, until a shell holds a crossing,
  // and one shell more for near ties (the nearest point may lie between rays).
  const std::array<Vec3, kDirections>& directions = SphereDirections();
  const double step = 0.5 * grid.spacing.minCoeff();
  const int shells = int(std::ceil(max_distance / step));
  struct Bracket {
    int ray;
    double a, ga, b, gb;
  };
  std::array<Bracket, kDirections> brackets;
  std::array<double, kDirections> t_in, t_out, g_last;
  std::array<bool, kDirections> crossed;
  for (int i = 0; i < kDirections; ++i) {
    RayBox(p_W, directions[i], support, &t_in[i], &t_out[i]);
    g_last[i] = search.g_p();
    crossed[i] = false;
  }
  int found = 0, first_shell = -1;
  for (int k = 1; k <= shells && (first_shell < 0 || k <= first_shell + 1); ++k) {
    const double r = std::min(k * step, max_distance), r_last = (k - 1) * step;
    for (int i = 0; i < kDirections; ++i) {
      if (crossed[i]) continue;
      const double g =
          r >= t_in[i] && r <= t_out[i] ? search.GAt(r, directions[i]) : search.g_outside();
      if (search.Beyond(g)) {
        crossed[i] = true;
        brackets[found++] = {i, r_last, g_last[i], r, g};
      } else {
        g_last[i] = g;
      }
    }
    if (found > 0 && first_shell < 0) first_shell = k;
  }
  if (found == 0) {
    result.work = search.work();
    return result;
  }

  std::array<double, kDirections> t_cross;
  for (int c = 0; c < found; ++c) {
    const Bracket& b = brackets[c];
    t_cross[c] = search.Crossing(directions[b.ray], b.a, b.ga, b.b, b.gb);
  }
  // Seeds: the nearest crossing, then the nearest ones in directions well apart from those
  // taken (an edge or a corner has two or three basins of nearly equal depth).
  std::array<int, kMaxSeeds> seeds;
  int num_seeds = 0;
  for (; num_seeds < kMaxSeeds; ++num_seeds) {
    int best = -1;
    for (int c = 0; c < found; ++c) {
      bool apart = true;
      for (int s = 0; s < num_seeds; ++s)
        apart = apart && directions[brackets[c].ray].dot(directions[brackets[seeds[s]].ray]) <
                             std::cos(kSeedSeparation);
      if (apart && (best < 0 || t_cross[c] < t_cross[best])) best = c;
    }
    if (best < 0) break;
    seeds[num_seeds] = best;
  }
  Vec3 best_u = directions[brackets[seeds[0]].ray];
  double best_t = t_cross[seeds[0]];
  for (int s = 0; s < num_seeds; ++s) {
    Vec3 u = directions[brackets[seeds[s]].ray];
    double t = t_cross[seeds[s]];
    search.Refine(&u, &t, step);
    if (t < best_t) {
      best_t = t;
      best_u = u;
    }
  }

  // Look over the ripples around the best, from a voxel out on (closer in, the pattern search's
  // first steps already span them), and as far as the rays' spacing (a thin edge's hollow can lie
  // between rays that all missed it), then settle in the hollow found.
  const double voxel = grid.spacing.minCoeff();
  if (best_t > voxel) {
    const double reach = kFanReach * voxel + kFanAngle * best_t;
    const double spacing = std::max(kFanSpacing * voxel, reach / kFanRays);
    if (search.Fan(&best_u, &best_t, reach, spacing)) search.Refine(&best_u, &best_t, step);
  }

  result.closest_W = p_W + best_t * best_u;
  result.signed_distance = search.inside() ? -best_t : best_t;
  result.normal_W = search.OutwardNormal(result.closest_W);
  result.smoothed_normal_W = search.SmoothedOutwardNormal(result.closest_W);
  // A flat field (no gradient) at a crossing is not possible in a trilinear field with values on
  // both sides, but fall back to the direction to p rather than give a zero normal.
  const Vec3 toward_p = search.inside() ? best_u : Vec3(-best_u);
  if (result.normal_W.squaredNorm() == 0.0) result.normal_W = toward_p;
  if (result.smoothed_normal_W.squaredNorm() == 0.0) result.smoothed_normal_W = result.normal_W;
  result.valid = true;
  result.work = search.work();
  return result;
}

}  // namespace superz
