// Procedural phantoms. Each solid is a signed distance function (mm, negative inside), exact
// everywhere: it is also the contact ground truth (geometry/surface_distance.h), so a min/max
// combination is used only where it is exact (the inside of an intersection, the outside of a
// union, a shell between nested surfaces) and the knee's composite parts are written out piece by
// piece (Femur, HemisphericalShell). A voxel whose centre lies further than a half diagonal
// from the surface is exactly 0 or 1; the others average n^3 sub-samples, each a linear ramp of
// the distance across its sub-cell (unbiased for a smooth surface, so the summed occupancy matches
// the closed-form volume far better than counting sub-samples).
//
// Why each is exact. A solid of revolution's nearest surface point lies in the meridian half-plane
// through the query point, so its distance is the 2-D distance to its profile in (radius, z):
//   sphere, spherical shell: distances to concentric spheres; the shell's max(r - r_out, r_in - r)
//            is the nearer of its two surfaces, inside and out.
//   cylinder (BoxSdf2), cone (ConeProfileSdf): exact 2-D distances to a rectangle and a triangle
//            (convex: inside, max of the edges' signed line distances; outside, nearest edge).
//   femur:   shaft and hemisphere; min(shaft, sphere) would be exact outside but would underrate
//            the depth inside (by 4 mm on the axis 10 mm above the hemisphere's centre), since
//            the shaft's bottom face is not surface. Below the centre plane the nearest point is on
//            the hemisphere, above it on the shaft's side or top (Femur).
//   femoral cartilage: the lower half of a shell; max(shell, z - zc) is exact inside and below
//            the rim's plane, but above it the nearest point is on the rim's annulus (z = zc,
//            r_in..r_out), which max underrates (5 mm for 6.4 mm, 5 mm above the plane and 4 mm
//            in from the rim's inner edge; HemisphericalShell).
//   skin:    outer cylinder minus inner: max(outer, -inner) is exact everywhere, as the nearest
//            point is on the outer surface from outside and on the inner one from the cavity.
// The gradient of each is the outward unit normal except on the medial surface (points with two
// nearest surface points: a sphere's centre, a cylinder's axis, the diagonals of its cross
// section, the plane half way through a shell).
//
// Layouts, relative to the grid centre C = (dims - 1) / 2 * spacing (the origin is 0). L is the
// smallest extent of the grid, dims * spacing, in mm; everything scales with it, and every solid
// lies inside the grid so its closed-form volume is exact.
//   sphere:  centre C, radius 0.3 L.
//   cone:    axis +z, base disc at C - 0.3 L z, base radius 0.3 L, apex at C + 0.3 L z.
//   bar:     vertical cylinder (axis z) at C, radius 0.12 L, from z = -0.4 L to +0.4 L.
//   spheres: Fig. 28: inner sphere r < 0.15 L, middle shell 0.15..0.28 L, outer 0.28..0.40 L.
//   solids:  Fig. 15, interpenetrating (offsets in units of L):
//            sphere  centre C + (-0.10, -0.10, 0.05), radius 0.20;
//            cone    axis +z, base centre C + (0.08, 0.05, -0.30), radius 0.20, height 0.55;
//            bar     vertical, axis through C + (0.02, 0.08, 0), radius 0.06, z -0.40..0.40.
//   knee:    in knee units k = L / 128 (1 mm for the default 128^3 at 1 mm); z up = proximal,
//            -y = anterior (the patella's side). At the default, C = (63.5, 63.5, 63.5) mm.
//            femur             cylinder r 14 on the z axis from z = +20 to +50, closed below by
//                              a hemisphere of r 14 centred at (0, 0, +20) (lowest point z = +6);
//            femoral_cartilage hemispherical shell r 14..17 around (0, 0, +20), below z = +20
//                              (lowest point z = +3);
//            tibia             cylinder r 16 on the z axis from z = -50 to -4 (plateau at -4);
//            tibial_cartilage  disc r 16 from z = -4 to -1; the joint gap is z = -1..+3;
//            patella           sphere r 8 centred at (0, -27, +18);
//            skin              closed cylindrical shell around all: outer r 44, z -58..+58,
//                              inner r 40, z -54..+54 (4 k thick).
//            Labels: femur 1, tibia 2, femoral_cartilage 3, tibial_cartilage 4, patella 5, skin 6.
//            World coordinates at the default 128^3, 1 mm (add 63.5 to the offsets above): bone
//            axes at x = y = 63.5; femur z 69.5 (lowest) .. 113.5, tibia z 13.5 .. 59.5 (front
//            surface y = 47.5), tibial cartilage top z 62.5, femoral cartilage lowest z 66.5,
//            patella centre (63.5, 36.5, 81.5), skin outer surface y = 19.5 in front (inner 23.5).

#include "superz/geometry/phantom.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>
#include <thread>

#include "superz/base/check.h"

namespace superz {
namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Sdf = std::function<double(const Vec3&)>;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSubsamples = 4;  // per axis, in voxels near a surface

struct Solid {
  std::string name;
  Sdf sdf;
  Eigen::AlignedBox3d box;  // contains the solid, mm
  double volume = 0.0;      // closed form, mm^3
};

double SphereSdf(const Vec3& p, const Vec3& c, double r) { return (p - c).norm() - r; }

/** Exact distance to a 2-D rectangle |x| <= hx, |y| <= hy. */
double BoxSdf2(const Vec2& q, double hx, double hy) {
  const Vec2 d(std::abs(q.x()) - hx, std::abs(q.y()) - hy);
  return std::min(std::max(d.x(), d.y()), 0.0) + d.cwiseMax(0.0).norm();
}

double SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - a - t * ab).norm();
}

/** Exact signed distance to the triangle (-R, 0), (R, 0), (0, H): a cone's profile. */
double ConeProfileSdf(const Vec2& q, double radius, double height) {
  const std::array<Vec2, 3> v = {Vec2(-radius, 0), Vec2(radius, 0), Vec2(0, height)};
  double inside = -1e300, outside = 1e300;
  for (int e = 0; e < 3; ++e) {
    const Vec2& a = v[e];
    const Vec2& b = v[(e + 1) % 3];
    const Vec2 edge = b - a;
    const Vec2 normal = Vec2(edge.y(), -edge.x()).normalized();  // outward: vertices are CCW
    inside = std::max(inside, (q - a).dot(normal));
    outside = std::min(outside, SegmentDistance(q, a, b));
  }
  return inside <= 0.0 ? inside : outside;
}

/** A vertical (z) capped cylinder centred at c. */
Solid Cylinder(std::string name, const Vec3& c, double r, double half) {
  Solid s;
  s.name = std::move(name);
  s.sdf = [c, r, half](const Vec3& p) {
    const Vec3 d = p - c;
    return BoxSdf2(Vec2(std::hypot(d.x(), d.y()), d.z()), r, half);
  };
  s.box = Eigen::AlignedBox3d(c - Vec3(r, r, half), c + Vec3(r, r, half));
  s.volume = kPi * r * r * 2.0 * half;
  return s;
}

Solid Sphere(std::string name, const Vec3& c, double r) {
  Solid s;
  s.name = std::move(name);
  s.sdf = [c, r](const Vec3& p) { return SphereSdf(p, c, r); };
  s.box = Eigen::AlignedBox3d(c - Vec3::Constant(r), c + Vec3::Constant(r));
  s.volume = 4.0 / 3.0 * kPi * r * r * r;
  return s;
}

/** A spherical shell r_in <= |p - c| <= r_out. */
Solid SphereShell(std::string name, const Vec3& c, double r_in, double r_out) {
  Solid s = Sphere(std::move(name), c, r_out);
  s.sdf = [c, r_in, r_out](const Vec3& p) {
    const double d = (p - c).norm();
    return std::max(d - r_out, r_in - d);
  };
  s.volume -= 4.0 / 3.0 * kPi * r_in * r_in * r_in;
  return s;
}

/** A cone with axis +z, base disc centred at `base`. */
Solid Cone(std::string name, const Vec3& base, double radius, double height) {
  Solid s;
  s.name = std::move(name);
  s.sdf = [base, radius, height](const Vec3& p) {
    const Vec3 d = p - base;
    return ConeProfileSdf(Vec2(std::hypot(d.x(), d.y()), d.z()), radius, height);
  };
  s.box = Eigen::AlignedBox3d(base - Vec3(radius, radius, 0), base + Vec3(radius, radius, height));
  s.volume = kPi * radius * radius * height / 3.0;
  return s;
}

/** A vertical shaft of radius r from `end` up to end + length z, closed below by a hemisphere
 * centred at `end` (the femur). */
Solid Femur(std::string name, const Vec3& end, double r, double length) {
  Solid s;
  s.name = std::move(name);
  s.sdf = [end, r, length](const Vec3& p) {
    const Vec3 d = p - end;
    // Below the centre plane the hemisphere holds the nearest point, inside and out.
    if (d.z() < 0.0) return d.norm() - r;
    // Above it the hemisphere is never nearer than the side: the shaft as if it went on down.
    const Vec2 q(std::hypot(d.x(), d.y()) - r, d.z() - length);
    return std::min(std::max(q.x(), q.y()), 0.0) + q.cwiseMax(0.0).norm();
  };
  s.box = Eigen::AlignedBox3d(end - Vec3::Constant(r), end + Vec3(r, r, length));
  s.volume = kPi * r * r * length + 2.0 / 3.0 * kPi * r * r * r;
  return s;
}

/** The half of the shell r_in <= |p - c| <= r_out below the plane z = c.z (the femoral
 * cartilage). */
Solid HemisphericalShell(std::string name, const Vec3& c, double r_in, double r_out) {
  Solid s = SphereShell(std::move(name), c, r_in, r_out);
  s.sdf = [c, r_in, r_out](const Vec3& p) {
    const Vec3 d = p - c;
    if (d.z() <= 0.0) {
      // Inside, the nearest of the three surfaces; outside, the radial projection onto the shell
      // stays below the plane, so the full shell's distance is the half's.
      const double r = d.norm();
      return std::max({r - r_out, r_in - r, d.z()});
    }
    // Above the plane the rim's annulus is at least as near as any point of the half shell.
    const double rho = std::hypot(d.x(), d.y());
    return std::hypot(std::max({r_in - rho, rho - r_out, 0.0}), d.z());
  };
  s.box.max().z() = c.z();
  s.volume *= 0.5;
  return s;
}

std::vector<Solid> Layout(PhantomKind kind, const Vec3& C, double L) {
  std::vector<Solid> solids;
  const auto at = [&](double x, double y, double z) { return Vec3(C + L * Vec3(x, y, z)); };
  switch (kind) {
    case PhantomKind::kSphere:
      solids.push_back(Sphere("sphere", C, 0.3 * L));
      break;
    case PhantomKind::kCone:
      solids.push_back(Cone("cone", at(0, 0, -0.3), 0.3 * L, 0.6 * L));
      break;
    case PhantomKind::kBar:
      solids.push_back(Cylinder("bar", C, 0.12 * L, 0.4 * L));
      break;
    case PhantomKind::kSpheres:
      solids.push_back(Sphere("inner", C, 0.15 * L));
      solids.push_back(SphereShell("middle", C, 0.15 * L, 0.28 * L));
      solids.push_back(SphereShell("outer", C, 0.28 * L, 0.40 * L));
      break;
    case PhantomKind::kSolids:
      solids.push_back(Sphere("sphere", at(-0.10, -0.10, 0.05), 0.20 * L));
      solids.push_back(Cone("cone", at(0.08, 0.05, -0.30), 0.20 * L, 0.55 * L));
      solids.push_back(Cylinder("bar", at(0.02, 0.08, 0.0), 0.06 * L, 0.40 * L));
      break;
    case PhantomKind::kKnee: {
      const double k = L / 128.0;
      const auto knee = [&](double x, double y, double z) { return Vec3(C + k * Vec3(x, y, z)); };
      // Femur: shaft r 14 from z 20 to 50, hemispherical end centred at z 20.
      const Vec3 end = knee(0, 0, 20);
      solids.push_back(Femur("femur", end, 14 * k, 30 * k));
      solids.push_back(Cylinder("tibia", knee(0, 0, -27), 16 * k, 23 * k));
      solids.push_back(HemisphericalShell("femoral_cartilage", end, 14 * k, 17 * k));

      solids.push_back(Cylinder("tibial_cartilage", knee(0, 0, -2.5), 16 * k, 1.5 * k));
      solids.push_back(Sphere("patella", knee(0, -27, 18), 8 * k));

      Solid skin = Cylinder("skin", C, 44 * k, 58 * k);
      const Sdf outer = skin.sdf;
      const Solid inner = Cylinder("", C, 40 * k, 54 * k);
      skin.sdf = [outer, inner_sdf = inner.sdf](const Vec3& p) {
        return std::max(outer(p), -inner_sdf(p));
      };
      skin.volume -= inner.volume;
      solids.push_back(std::move(skin));
      break;
    }
  }
  return solids;
}

/** Occupancy of one voxel centred at p with the given spacing. */
double VoxelOccupancy(const Sdf& sdf, const Vec3& p, const Vec3& spacing, double reach,
                      double ramp) {
  const double d = sdf(p);
  if (d >= reach) return 0.0;
  if (d <= -reach) return 1.0;
  const Vec3 h = spacing / kSubsamples;
  const Vec3 first = p - 0.5 * spacing + 0.5 * h;
  double sum = 0.0;
  for (int c = 0; c < kSubsamples; ++c)
    for (int b = 0; b < kSubsamples; ++b)
      for (int a = 0; a < kSubsamples; ++a) {
        const double ds = sdf(first + h.cwiseProduct(Vec3(a, b, c)));
        sum += std::clamp(0.5 - ds / ramp, 0.0, 1.0);
      }
  return sum / (kSubsamples * kSubsamples * kSubsamples);
}

/** The solid's occupancy, on the voxels its box touches plus one voxel, clipped to the grid. */
ScalarVolume Rasterise(const Solid& solid, const GridGeometry& grid) {
  const Vec3 lo_f = grid.ToIndex(solid.box.min()).array() - 0.5;
  const Vec3 hi_f = grid.ToIndex(solid.box.max()).array() + 0.5;
  Eigen::Vector3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, int(std::floor(lo_f[a])) - 1);
    hi[a] = std::min(grid.dims[a] - 1, int(std::ceil(hi_f[a])) + 1);
  }
  GridGeometry crop;
  crop.spacing = grid.spacing;
  if ((hi.array() < lo.array()).any()) return ScalarVolume(crop, {});
  crop.dims = hi - lo + Eigen::Vector3i::Ones();
  crop.origin = grid.VoxelCentre(lo.x(), lo.y(), lo.z());
  std::vector<float> values(crop.num_voxels(), 0.0f);

  const double ramp = std::cbrt(grid.spacing.prod()) / kSubsamples;
  const double reach = 0.5 * grid.spacing.norm() + ramp;
  auto slab = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < crop.dims.y(); ++j)
        for (int i = 0; i < crop.dims.x(); ++i)
          values[crop.Index(i, j, k)] = float(
              VoxelOccupancy(solid.sdf, crop.VoxelCentre(i, j, k), grid.spacing, reach, ramp));
  };
  const int threads = std::clamp(int(std::thread::hardware_concurrency()), 1, 2);
  if (threads == 1 || crop.dims.z() < 8) {
    slab(0, crop.dims.z());
  } else {
    const int mid = crop.dims.z() / 2;
    std::thread other(slab, mid, crop.dims.z());
    slab(0, mid);
    other.join();
  }
  return ScalarVolume(crop, std::move(values));
}

void CheckSpec(const PhantomSpec& spec) {
  if ((spec.size.array() < 1).any() || (spec.size.array() > 4096).any()) {
    std::ostringstream s;
    s << "phantom size: found " << spec.size.transpose() << ", expected 1..4096 voxels per axis";
    throw InputError(s.str());
  }
  if (!spec.spacing.allFinite() || (spec.spacing.array() <= 0).any()) {
    std::ostringstream s;
    s << "phantom spacing: found " << spec.spacing.transpose()
      << ", expected finite spacings > 0 mm";
    throw InputError(s.str());
  }
}

}  // namespace

PhantomKind ParsePhantomKind(const std::string& name) {
  for (PhantomKind kind : {PhantomKind::kSphere, PhantomKind::kCone, PhantomKind::kBar,
                           PhantomKind::kSpheres, PhantomKind::kSolids, PhantomKind::kKnee})
    if (ToString(kind) == name) return kind;
  throw InputError("phantom: found '" + name +
                   "', expected one of sphere, cone, bar, spheres, solids, knee");
}

std::string ToString(PhantomKind kind) {
  switch (kind) {
    case PhantomKind::kSphere:
      return "sphere";
    case PhantomKind::kCone:
      return "cone";
    case PhantomKind::kBar:
      return "bar";
    case PhantomKind::kSpheres:
      return "spheres";
    case PhantomKind::kSolids:
      return "solids";
    case PhantomKind::kKnee:
      return "knee";
  }
  return "unknown";
}

Phantom MakePhantom(const PhantomSpec& spec) {
  CheckSpec(spec);
  GridGeometry grid;
  grid.dims = spec.size;
  grid.spacing = spec.spacing;
  grid.origin = Vec3::Zero();
  const Vec3 extent = spec.spacing.cwiseProduct(spec.size.cast<double>());
  const Vec3 centre =
      0.5 * spec.spacing.cwiseProduct((spec.size.array() - 1).matrix().cast<double>());
  const std::vector<Solid> solids = Layout(spec.kind, centre, extent.minCoeff());

  Phantom phantom;
  std::vector<float> best(grid.num_voxels(), 0.0f);
  std::vector<std::uint16_t> labels(grid.num_voxels(), 0);
  for (std::size_t m = 0; m < solids.size(); ++m) {
    SUPERZ_CHECK(grid.Bounds().contains(solids[m].box), "phantom solids lie inside the grid");
    PhantomMaterial material;
    material.label = std::uint16_t(m + 1);
    material.name = solids[m].name;
    material.occupancy = Rasterise(solids[m], grid);
    material.analytic_volume = solids[m].volume;
    material.signed_distance = solids[m].sdf;
    // Each voxel takes the label of its largest occupancy (the first on ties), if >= 1/2.
    const GridGeometry& crop = material.occupancy.geometry();
    const Eigen::Vector3i lo = grid.ToIndex(crop.origin).array().round().cast<int>();
    for (int k = 0; k < crop.dims.z(); ++k)
      for (int j = 0; j < crop.dims.y(); ++j)
        for (int i = 0; i < crop.dims.x(); ++i) {
          const float occ = material.occupancy.at(i, j, k);
          const std::size_t v = grid.Index(lo.x() + i, lo.y() + j, lo.z() + k);
          if (occ >= 0.5f && occ > best[v]) {
            best[v] = occ;
            labels[v] = material.label;
          }
        }
    phantom.materials.push_back(std::move(material));
  }
  phantom.labels = LabelVolume(grid, std::move(labels), 8);
  return phantom;
}

}  // namespace superz
