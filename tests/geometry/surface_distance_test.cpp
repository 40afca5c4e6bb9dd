#include "superz/geometry/surface_distance.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "superz/base/check.h"
#include "superz/geometry/phantom.h"

namespace superz {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

Phantom Make(PhantomKind kind, int size, double spacing) {
  PhantomSpec spec;
  spec.kind = kind;
  spec.size = Eigen::Vector3i::Constant(size);
  spec.spacing = Vec3::Constant(spacing);
  return MakePhantom(spec);
}

// 40 mm at 0.5 mm: radius 12 mm about (19.75, 19.75, 19.75).
const PhantomMaterial& Sphere() {
  static const Phantom p = Make(PhantomKind::kSphere, 80, 0.5);
  return p.materials[0];
}
const Vec3 kSphereCentre = Vec3::Constant(19.75);
constexpr double kSphereRadius = 12.0;

// 64 mm at 0.5 mm: radius 7.68 mm, z 31.75 +- 25.6 mm, axis x = y = 31.75.
const PhantomMaterial& Bar() {
  static const Phantom p = Make(PhantomKind::kBar, 128, 0.5);
  return p.materials[0];
}
const Vec3 kBarCentre = Vec3::Constant(31.75);
constexpr double kBarRadius = 7.68, kBarHalf = 25.6;

// The default knee, 128 mm at 1 mm, centre (63.5, 63.5, 63.5); the layout is in phantom.cpp.
const Phantom& Knee() {
  static const Phantom p = Make(PhantomKind::kKnee, 128, 1.0);
  return p;
}
const Vec3 kKneeCentre = Vec3::Constant(63.5);

const PhantomMaterial& Find(const Phantom& p, const std::string& name) {
  for (const PhantomMaterial& m : p.materials)
    if (m.name == name) return m;
  throw std::runtime_error("no material " + name);
}

double Degrees(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

// The first crossing of the iso-surface along one ray from p, marched at 0.01 mm and bisected;
// infinity when there is none within `limit`. Its minimum over directions is the reference.
double AlongRay(const ScalarVolume& v, const Vec3& p, const Vec3& u, double limit,
                double step = 0.01) {
  const bool inside = v.Sample(p) >= 0.5f;
  auto beyond = [&](double t) { return (v.Sample(p + t * u) >= 0.5f) != inside; };
  double t = 0.0;
  while (t < limit && !beyond(t + step)) t += step;
  if (t >= limit) return std::numeric_limits<double>::infinity();
  double a = t, b = t + step;
  for (int i = 0; i < 30; ++i) (beyond(0.5 * (a + b)) ? b : a) = 0.5 * (a + b);
  return b;
}

// A dense search: 6000 directions, then three finer fans around the best.
double DenseSearch(const ScalarVolume& v, const Vec3& p, double limit) {
  const int n = 6000;
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_u = Vec3::UnitX();
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    const double a = i * kPi * (3.0 - std::sqrt(5.0));
    const Vec3 u(r * std::cos(a), r * std::sin(a), z);
    const double t = AlongRay(v, p, u, std::min(best, limit), 0.05);
    if (t < best) {
      best = t;
      best_u = u;
    }
  }
  for (double cone : {0.06, 0.015, 0.004}) {
    const Vec3 c = best_u;
    const Vec3 e1 = c.cross(std::abs(c.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY()).normalized();
    const Vec3 e2 = c.cross(e1);
    for (int i = -12; i <= 12; ++i)
      for (int j = -12; j <= 12; ++j) {
        const Vec3 u = (c + cone / 12.0 * (i * e1 + j * e2)).normalized();
        const double t = AlongRay(v, p, u, best + 0.05);
        if (t < best) {
          best = t;
          best_u = u;
        }
      }
  }
  return best;
}

TEST(NearestOnAnalytic, SphereFromInsideAndOutside) {
  const PhantomMaterial& sphere = Sphere();
  for (const Vec3& dir :
       {Vec3(0, -1, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, -1),
        Vec3(Vec3(1, 1, 1).normalized()), Vec3(Vec3(0.3, -0.5, 0.8).normalized())})
    for (double r : {2.0, 9.0, 11.9, 12.1, 15.0, 22.0}) {
      const Vec3 p = kSphereCentre + r * dir;
      const SurfacePoint q = NearestOnAnalytic(sphere.signed_distance, p);
      ASSERT_TRUE(q.valid) << ToString(q);
      EXPECT_NEAR(q.signed_distance, r - kSphereRadius, 1e-9) << dir.transpose() << " r " << r;
      EXPECT_LT((q.normal_W - dir).norm(), 1e-6) << ToString(q);
      EXPECT_LT((q.closest_W - (kSphereCentre + kSphereRadius * dir)).norm(), 1e-6) << ToString(q);
      EXPECT_EQ(q.smoothed_normal_W, q.normal_W);
      EXPECT_GE(q.work, 7);
    }
}

TEST(NearestOnAnalytic, SphereCentreHasNoNormal) {
  const SurfacePoint q = NearestOnAnalytic(Sphere().signed_distance, kSphereCentre);
  EXPECT_FALSE(q.valid);
  EXPECT_NEAR(q.signed_distance, -kSphereRadius, 1e-12);
}

struct Case {
  const char* where;
  Vec3 p;        // offset from the knee's centre, mm
  double d;      // mm
  Vec3 normal;   // unit
  Vec3 closest;  // offset from the knee's centre, mm
};

void ExpectAnalytic(const PhantomMaterial& m, const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const SurfacePoint q = NearestOnAnalytic(m.signed_distance, kKneeCentre + c.p);
    ASSERT_TRUE(q.valid) << m.name << " " << c.where;
    EXPECT_NEAR(q.signed_distance, c.d, 1e-9) << m.name << " " << c.where;
    EXPECT_LT((q.normal_W - c.normal.normalized()).norm(), 1e-6)
        << m.name << " " << c.where << ": " << ToString(q);
    EXPECT_LT((q.closest_W - (kKneeCentre + c.closest)).norm(), 1e-6)
        << m.name << " " << c.where << ": " << ToString(q);
  }
}

// The tibia: radius 16 mm on the knee's axis, z -50 .. -4 mm from its centre.
const std::vector<Case>& TibiaCases() {
  const double c30 = std::cos(kPi / 6), s30 = std::sin(kPi / 6);
  static const std::vector<Case> cases = {
      {"in front", {0, -23.5, -25}, 7.5, {0, -1, 0}, {0, -16, -25}},
      {"behind", {0, 20, -30}, 4.0, {0, 1, 0}, {0, 16, -30}},
      {"beside, inside", {10, 0, -30}, -6.0, {1, 0, 0}, {16, 0, -30}},
      {"above the plateau", {3, -2, -2}, 2.0, {0, 0, 1}, {3, -2, -4}},
      {"under the plateau", {5, 0, -6}, -2.0, {0, 0, 1}, {5, 0, -4}},
      {"beyond the plateau's rim", {19, 0, -0}, 5.0, {3, 0, 4}, {16, 0, -4}},
      {"oblique", {20 * c30, 20 * s30, -30}, 4.0, {c30, s30, 0}, {16 * c30, 16 * s30, -30}},
      {"below", {2, 3, -53}, 3.0, {0, 0, -1}, {2, 3, -50}},
      {"beyond the lower rim", {19.6, 0, -54.8}, 6.0, {0.6, 0, -0.8}, {16, 0, -50}},
  };
  return cases;
}

TEST(NearestOnAnalytic, KneeTibiaFromEverySide) {
  ExpectAnalytic(Find(Knee(), "tibia"), TibiaCases());
}

TEST(NearestOnAnalytic, KneeFemurCartilageAndSkin) {
  const Vec3 below = Vec3(10, 0, -2).normalized();
  ExpectAnalytic(
      Find(Knee(), "femur"),
      {{"inside, above the hemisphere's centre", {10, 0, 22}, -4.0, {1, 0, 0}, {14, 0, 22}},
       {"inside the hemisphere",
        {10, 0, 18},
        std::hypot(10.0, 2.0) - 14.0,
        below,
        Vec3(0, 0, 20) + 14.0 * below}});
  ExpectAnalytic(Find(Knee(), "femoral_cartilage"),
                 {{"beyond the rim", {20, 0, 25}, std::hypot(3.0, 5.0), {3, 0, 5}, {17, 0, 20}},
                  {"below", {0, 0, 2}, 1.0, {0, 0, -1}, {0, 0, 3}}});
  ExpectAnalytic(Find(Knee(), "skin"),
                 {{"outside", {0, -50, 0}, 6.0, {0, -1, 0}, {0, -44, 0}},
                  {"in the cavity", {0, -35, 0}, 5.0, {0, 1, 0}, {0, -40, 0}},
                  {"in the shell, near the cavity", {0, -41, 0}, -1.0, {0, 1, 0}, {0, -40, 0}},
                  {"in the shell, near the outside", {0, -43.5, 0}, -0.5, {0, -1, 0}, {0, -44, 0}},
                  {"under the cavity's top", {5, 0, 50}, 4.0, {0, 0, -1}, {5, 0, 54}}});
}

// The iso-surface of the phantom's own anti-aliased occupancy lies within a few hundredths of a
// millimetre of the solid's surface; its normal ripples at the voxel scale, the smoothed one not.
TEST(NearestOnIsoSurface, SphereAgreesWithTheAnalyticSurface) {
  const PhantomMaterial& sphere = Sphere();
  const std::vector<Vec3> axes = {Vec3(0, -1, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, -1)};
  const std::vector<Vec3> oblique = {Vec3(1, 1, 1).normalized(), Vec3(0.3, -0.5, 0.8).normalized(),
                                     Vec3(-0.7, 0.2, 0.1).normalized()};
  for (bool along_axis : {true, false})
    for (const Vec3& dir : along_axis ? axes : oblique)
      for (double d : {-6.0, -3.0, -0.5, 0.5, 3.0, 7.0}) {
        const Vec3 p = kSphereCentre + (kSphereRadius + d) * dir;
        const SurfacePoint q = NearestOnIsoSurface(sphere.occupancy, p);
        ASSERT_TRUE(q.valid) << dir.transpose() << " d " << d;
        const std::string where = ToString(q);
        EXPECT_NEAR(q.signed_distance, d, 0.05) << where;
        EXPECT_NEAR((q.closest_W - p).norm(), std::abs(q.signed_distance), 1e-9) << where;
        EXPECT_NEAR(sphere.occupancy.Sample(q.closest_W), 0.5, 1e-3) << where;
        EXPECT_LT((q.closest_W - (kSphereCentre + kSphereRadius * dir)).norm(), 0.75) << where;
        EXPECT_LT(Degrees(q.normal_W, dir), along_axis ? 1.0 : 15.0) << where;
        EXPECT_LT(Degrees(q.smoothed_normal_W, dir), along_axis ? 1.0 : 5.0) << where;
      }
}

// Statistics over points at random, inside and outside apart: from inside, the sphere's
// distance varies slowly over the surface, so the ripple moves the nearest point further along
// it and turns its normal more.
TEST(NearestOnIsoSurface, SphereAtRandomPointsWithinTenMillimetres) {
  const PhantomMaterial& sphere = Sphere();
  std::mt19937 rng(1999);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> depth(0.1, 9.0);
  for (double side : {1.0, -1.0}) {
    double max_error = 0, sum_error = 0, max_raw = 0, sum_raw = 0, max_smooth = 0, sum_smooth = 0;
    long work = 0;
    const int n = 150;
    double seconds = 0;
    for (int i = 0; i < n; ++i) {
      const Vec3 dir = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
      const double d = side * depth(rng);
      const Vec3 p = kSphereCentre + (kSphereRadius + d) * dir;
      const auto start = std::chrono::steady_clock::now();
      const SurfacePoint q = NearestOnIsoSurface(sphere.occupancy, p);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ASSERT_TRUE(q.valid) << p.transpose();
      const double error = std::abs(q.signed_distance - d);
      max_error = std::max(max_error, error);
      sum_error += error;
      max_raw = std::max(max_raw, Degrees(q.normal_W, dir));
      sum_raw += Degrees(q.normal_W, dir);
      max_smooth = std::max(max_smooth, Degrees(q.smoothed_normal_W, dir));
      sum_smooth += Degrees(q.smoothed_normal_W, dir);
      work += q.work;
    }
    std::printf(
        "sphere r 12 at 0.5 mm, %d points %s, 0.1 .. 9 mm: distance error mean %.4f max %.4f mm; "
        "normal error mean %.2f max %.2f deg, smoothed mean %.2f max %.2f deg; %.0f samples, "
        "%.1f us a call\n",
        n, side > 0 ? "outside" : "inside", sum_error / n, max_error, sum_raw / n, max_raw,
        sum_smooth / n, max_smooth, double(work) / n, 1e6 * seconds / n);
    EXPECT_LT(max_error, 0.06);
    EXPECT_LT(sum_error / n, 0.03);
    EXPECT_LT(sum_raw / n, 6.0);
    EXPECT_LT(sum_smooth / n, side > 0 ? 1.5 : 2.5);
    EXPECT_LT(max_smooth, side > 0 ? 6.0 : 12.0);
    EXPECT_LT(double(work) / n, side > 0 ? 3000.0 : 6000.0);
  }
}

// The search against a dense one (6000 rays and fans): on the phantom's anti-aliased bar, and on
// a binary label indicator (a file volume's occupancy), whose iso-surface is terraced.
TEST(NearestOnIsoSurface, MatchesADenseSearch) {
  const ScalarVolume indicator =
      LabelIndicator(Knee().labels, Find(Knee(), "tibial_cartilage").label);
  struct Field {
    const ScalarVolume* v;
    const PhantomMaterial* solid;  // to pick points within 0.2 .. 8 mm of it
    Vec3 centre;
    double tolerance;
  };
  std::mt19937 rng(7);
  for (const Field& f : {Field{&Bar().occupancy, &Bar(), kBarCentre, 0.003},
                         Field{&indicator, &Find(Knee(), "tibial_cartilage"),
                               kKneeCentre + Vec3(0, 0, -2.5), 0.03}}) {
    std::uniform_real_distribution<double> offset(-24.0, 24.0);
    for (int i = 0; i < 8; ++i) {
      const Vec3 p = f.centre + Vec3(offset(rng), offset(rng), 0.3 * offset(rng));
      const double d = std::abs(f.solid->signed_distance(p));
      if (d < 0.2 || d > 8.0) {
        --i;
        continue;
      }
      const SurfacePoint q = NearestOnIsoSurface(*f.v, p);
      const double dense = DenseSearch(*f.v, p, 10.0);
      ASSERT_TRUE(q.valid) << p.transpose() << ": dense " << dense;
      EXPECT_LE(std::abs(q.signed_distance), dense + f.tolerance) << p.transpose();
      // A surface point on both counts: the search cannot beat the nearest by more than the
      // dense search's own error.
      EXPECT_GE(std::abs(q.signed_distance), dense - 0.02) << p.transpose();
    }
  }
}

// Near the bar's side at 45 degrees, and beyond its top rim: the nearest point is off every axis,
// so a search along one direction (a view ray) would overestimate the distance or find nothing.
TEST(NearestOnIsoSurface, NearestPointOffTheAxes) {
  const ScalarVolume& bar = Bar().occupancy;
  auto nearest_along_axes = [&](const Vec3& p) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
      for (double sign : {-1.0, 1.0}) {
        Vec3 u = Vec3::Zero();
        u[a] = sign;
        nearest = std::min(nearest, AlongRay(bar, p, u, 10.0));
      }
    return nearest;
  };
  const Vec3 diagonal = Vec3(1, 1, 0).normalized();
  const Vec3 beside = kBarCentre + (kBarRadius + 2.0) * diagonal;
  const SurfacePoint q = NearestOnIsoSurface(bar, beside);
  ASSERT_TRUE(q.valid);
  EXPECT_NEAR(q.signed_distance, 2.0, 0.05) << ToString(q);
  EXPECT_LT(Degrees(q.smoothed_normal_W, diagonal), 3.0) << ToString(q);
  const double along = nearest_along_axes(beside);
  EXPECT_GT(along, 3.2);  // 3.35 mm along x and y, analytically
  EXPECT_LT(q.signed_distance, along - 1.0);

  const Vec3 rim = kBarCentre + Vec3(kBarRadius, 0, kBarHalf);
  const Vec3 above = rim + Vec3(3, 0, 4);
  const SurfacePoint r = NearestOnIsoSurface(bar, above);
  ASSERT_TRUE(r.valid);
  // The iso-surface cuts the rim's corner by half a voxel (the occupancy is 0.2 at the rim):
  // 0.26 mm further than 5 mm.
  EXPECT_GT(r.signed_distance, 5.0) << ToString(r);
  EXPECT_LT(r.signed_distance, 5.0 + 0.35) << ToString(r);
  EXPECT_LT(Degrees(r.normal_W, Vec3(3, 0, 4)), 5.0) << ToString(r);
  EXPECT_LT((r.closest_W - rim).norm(), 0.4) << ToString(r);
  EXPECT_FALSE(std::isfinite(nearest_along_axes(above)));
}

// The knee at 1 mm: the tibia's faces agree with the analytic distance; at its rims the
// iso-surface cuts the corner by 0.3 voxel. The skin from outside, inside and its cavity.
TEST(NearestOnIsoSurface, KneeTibiaAndSkinAgreeWithTheAnalyticSurface) {
  const PhantomMaterial& tibia = Find(Knee(), "tibia");
  for (const Case& c : TibiaCases()) {
    const SurfacePoint q = NearestOnIsoSurface(tibia.occupancy, kKneeCentre + c.p);
    ASSERT_TRUE(q.valid) << c.where;
    const bool rim = std::string(c.where).find("rim") != std::string::npos;
    // Cut by 0.29 mm at a rim; on a face within 0.005 mm, obliquely 0.03 mm.
    EXPECT_NEAR(q.signed_distance, c.d, rim ? 0.35 : 0.05) << c.where << ": " << ToString(q);
    EXPECT_LT(Degrees(q.smoothed_normal_W, c.normal), rim ? 5.0 : 2.0)
        << c.where << ": " << ToString(q);
  }
  const PhantomMaterial& skin = Find(Knee(), "skin");
  for (const Vec3& p : {Vec3(0, -50, 0), Vec3(0, -35, 0), Vec3(0, -41, 0), Vec3(0, -43.5, 0),
                        Vec3(30, -30, 10), Vec3(5, 0, 50), Vec3(25, 20, 60)}) {
    const SurfacePoint analytic = NearestOnAnalytic(skin.signed_distance, kKneeCentre + p);
    const SurfacePoint q = NearestOnIsoSurface(skin.occupancy, kKneeCentre + p);
    ASSERT_TRUE(q.valid) << p.transpose();
    EXPECT_NEAR(q.signed_distance, analytic.signed_distance, 0.05) << p.transpose();
    EXPECT_LT(Degrees(q.smoothed_normal_W, analytic.normal_W), 2.0) << p.transpose();
  }
}

TEST(NearestOnIsoSurface, IsoPicksTheSurface) {
  // Outside the sphere, a lower iso lies further out.
  const Vec3 p = kSphereCentre + Vec3(0, 0, 15);
  const double low = NearestOnIsoSurface(Sphere().occupancy, p, 0.25).signed_distance;
  const double mid = NearestOnIsoSurface(Sphere().occupancy, p, 0.5).signed_distance;
  const double high = NearestOnIsoSurface(Sphere().occupancy, p, 0.75).signed_distance;
  EXPECT_LT(low, mid - 0.05);
  EXPECT_LT(mid, high - 0.05);
}

TEST(NearestOnIsoSurface, NothingWithinReachIsNotValid) {
  const ScalarVolume& sphere = Sphere().occupancy;
  // 18 mm from the sphere, 17 beyond its occupancy's grid: no sample is needed past the first.
  const SurfacePoint far = NearestOnIsoSurface(sphere, kSphereCentre + Vec3(0, 0, 30));
  EXPECT_FALSE(far.valid);
  EXPECT_EQ(far.signed_distance, 10.0);
  EXPECT_EQ(far.normal_W, Vec3::Zero());
  EXPECT_LE(far.work, 1);
  // 12 mm deep, looking 5 mm.
  const SurfacePoint deep = NearestOnIsoSurface(sphere, kSphereCentre, 0.5, 5.0);
  EXPECT_FALSE(deep.valid);
  EXPECT_EQ(deep.signed_distance, -5.0);
  // 3 mm outside, looking 2 mm, then 4.
  const Vec3 p = kSphereCentre + Vec3(0, -15, 0);
  EXPECT_FALSE(NearestOnIsoSurface(sphere, p, 0.5, 2.0).valid);
  EXPECT_NEAR(NearestOnIsoSurface(sphere, p, 0.5, 4.0).signed_distance, 3.0, 0.05);
  EXPECT_FALSE(NearestOnIsoSurface(ScalarVolume(), p).valid);
}

TEST(NearestOnIsoSurface, RejectsBadArguments) {
  const ScalarVolume& sphere = Sphere().occupancy;
  EXPECT_THAT(
      [&] { NearestOnIsoSurface(sphere, kSphereCentre, 0.5, -1.0); },
      ThrowsMessage<InputError>(HasSubstr(
          "NearestOnIsoSurface: max_distance: found -1, expected a finite distance > 0 mm")));
  EXPECT_THAT([&] { NearestOnIsoSurface(sphere, kSphereCentre, 0.5, 10.0, 0.0); },
              ThrowsMessage<InputError>(HasSubstr(
                  "NearestOnIsoSurface: resolution: found 0, expected a finite length > 0 mm")));
  EXPECT_THAT([&] { NearestOnIsoSurface(sphere, kSphereCentre, std::nan("")); },
              ThrowsMessage<InputError>(
                  HasSubstr("NearestOnIsoSurface: iso: found nan, expected a finite occupancy")));
}

TEST(SurfacePoint, ToStringNamesEveryField) {
  SurfacePoint q;
  q.signed_distance = -1.5;
  q.normal_W = Vec3(0, 0, 1);
  q.smoothed_normal_W = Vec3(0, 1, 0);
  q.closest_W = Vec3(1, 2, 3);
  q.valid = true;
  q.work = 42;
  EXPECT_EQ(ToString(q),
            "SurfacePoint{signed_distance -1.5 mm, normal (0, 0, 1), smoothed normal (0, 1, 0), "
            "closest (1, 2, 3) mm, valid, work 42}");
}

// What a call costs on this machine, printed (never asserted: machines differ); the sample
// counts, which do not, are bounded.
TEST(NearestOnIsoSurface, CostPerCall) {
  const ScalarVolume& sphere = Sphere().occupancy;
  struct Probe {
    const char* what;
    Vec3 p;
  };
  for (const Probe& probe : {Probe{"0.5 mm outside", kSphereCentre + 12.5 * Vec3(1, 2, 2) / 3.0},
                             Probe{"5 mm outside", kSphereCentre + Vec3(0, -17, 0)},
                             Probe{"9 mm inside", kSphereCentre + Vec3(1, 1, 2.8)},
                             Probe{"nothing within 10 mm", kSphereCentre + Vec3(0, 0, 0.5)}}) {
    const int n = 50;
    long work = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) work += NearestOnIsoSurface(sphere, probe.p, 0.5, 10.0).work;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("NearestOnIsoSurface, sphere at 0.5 mm, %s: %.0f samples, %.1f us a call\n",
                probe.what, double(work) / n, 1e6 * seconds / n);
    EXPECT_LT(work / n, 8000) << probe.what;
  }
}

}  // namespace
}  // namespace superz
