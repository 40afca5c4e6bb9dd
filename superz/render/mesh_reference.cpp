#include "superz/render/mesh_reference.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <thread>

#include "superz/base/check.h"
#include "superz/render/classification.h"
#include "superz/render/internal/material_sampler.h"
#include "superz/render/internal/ray_samples.h"

namespace superz {
namespace {

// Exact predicates: a ray through a shared edge finds both triangles, never neither.
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using TriangleIt = std::vector<K::Triangle_3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleIt>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

struct ObjectTree {
  std::vector<K::Triangle_3> triangles;  // in the object's frame B
  std::unique_ptr<Tree> tree;
};

K::Point_3 ToCgal(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

struct MeshReference::Impl {
  Camera camera;
  Eigen::Vector3d light_direction_W;
  std::vector<MeshObject> objects;
  std::vector<ObjectTree> trees;
  explicit Impl(const Camera& c) : camera(c) {}
};

MeshReference::MeshReference(const Camera& camera, const Eigen::Vector3d& light_direction_W,
                             std::vector<MeshObject> objects)
    : impl_(std::make_unique<Impl>(camera)) {
  impl_->light_direction_W = light_direction_W;
  impl_->objects = std::move(objects);
  impl_->trees.resize(impl_->objects.size());
  for (std::size_t i = 0; i < impl_->objects.size(); ++i) {
    const MeshObject& o = impl_->objects[i];
    if (!o.mesh)
      throw InputError("mesh reference: object " + std::to_string(i) + " ('" + o.name +
                       "') has no mesh");
    ObjectTree& t = impl_->trees[i];
    const auto& p = o.mesh->positions();
    for (const Eigen::Vector3i& f : o.mesh->triangles())
      t.triangles.emplace_back(ToCgal(p[f.x()].cast<double>()), ToCgal(p[f.y()].cast<double>()),
                               ToCgal(p[f.z()].cast<double>()));
    t.tree = std::make_unique<Tree>(t.triangles.begin(), t.triangles.end());
    t.tree->accelerate_distance_queries();
  }
}

MeshReference::~MeshReference() = default;

int MeshReference::num_objects() const { return int(impl_->objects.size()); }

void MeshReference::SetMaterial(int i, const MeshMaterial& material) {
  impl_->objects.at(i).material = material;
}

void MeshReference::Hits(int i, int j, std::span<const Eigen::Isometry3d> X_WB,
                         std::vector<SurfaceHit>* hits) const {
  const Impl& m = *impl_;
  SUPERZ_CHECK(X_WB.size() == m.objects.size(), "MeshReference::Hits: one pose per object");
  hits->clear();
  const Ray ray = m.camera.PixelCentreRay(i, j);
  const double depth_max = m.camera.spec().far - m.camera.spec().near;
  std::vector<Tree::Intersection_and_primitive_id<K::Ray_3>::Type> found;
  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    const ObjectTree& t = m.trees[o];
    if (t.triangles.empty()) continue;
    const Eigen::Isometry3d X_BW = X_WB[o].inverse();
    const Eigen::Vector3d origin_B = X_BW * ray.origin;
    const Eigen::Vector3d dir_B = X_BW.linear() * ray.direction;
    found.clear();
    t.tree->all_intersections(K::Ray_3(ToCgal(origin_B), ToCgal(origin_B + dir_B)),
                              std::back_inserter(found));
    const std::size_t first = hits->size();
    const Mesh& mesh = *m.objects[o].mesh;
    for (const auto& [what, id] : found) {
      const K::Point_3* point = boost::get<K::Point_3>(&what);
      if (!point) continue;  // the ray runs inside a triangle's plane: no crossing
      const Eigen::Vector3d q_B(point->x(), point->y(), point->z());
      const double s = (q_B - origin_B).dot(dir_B);
      const double depth = s * ray.depth_per_unit_length;
      if (depth < 0 || depth >= depth_max) continue;
      // Interpolated vertex normal, as the rasterizer's varyings interpolate it.
      const Eigen::Vector3i f = mesh.triangles()[std::size_t(id - t.triangles.begin())];
      const Eigen::Vector3d a = mesh.positions()[f.x()].cast<double>();
      const Eigen::Vector3d b = mesh.positions()[f.y()].cast<double>();
      const Eigen::Vector3d c = mesh.positions()[f.z()].cast<double>();
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double area2 = n.squaredNorm();
      Eigen::Vector3d w(1.0 / 3, 1.0 / 3, 1.0 / 3);
      if (area2 > 0) {
        w.x() = (b - q_B).cross(c - q_B).dot(n) / area2;
        w.y() = (c - q_B).cross(a - q_B).dot(n) / area2;
        w.z() = 1.0 - w.x() - w.y();
      }
      Eigen::Vector3d n_B = n;
      if (mesh.normals().size() == mesh.num_vertices())
        n_B = w.x() * mesh.normals()[f.x()].cast<double>() +
              w.y() * mesh.normals()[f.y()].cast<double>() +
              w.z() * mesh.normals()[f.z()].cast<double>();
      const Eigen::Vector3d n_W = X_WB[o].linear() * n_B;
      SurfaceHit hit;
      hit.depth = depth;
      hit.object = int(o);
      hit.rgba = ShadeSurface(m.objects[o].material, n_W, ray.direction, m.light_direction_W);
      hits->push_back(hit);
    }
    // A ray through a shared edge or vertex meets several triangles at one point: keep one, as
    // the rasterizer's fill rule does.
    std::sort(hits->begin() + long(first), hits->end(),
              [](const SurfaceHit& x, const SurfaceHit& y) { return x.depth < y.depth; });
    auto last = std::unique(hits->begin() + long(first), hits->end(),
                            [](const SurfaceHit& x, const SurfaceHit& y) {
                              return std::abs(x.depth - y.depth) < 1e-6;
                            });
    hits->erase(last, hits->end());
  }
  std::sort(hits->begin(), hits->end(),
            [](const SurfaceHit& x, const SurfaceHit& y) { return x.depth < y.depth; });
}

Eigen::Vector4d CompositeSamplesAndHits(std::span<const VolumeSample> samples,
                                        std::span<const SurfaceHit> hits,
                                        double early_termination) {
  double A = 0;
  Eigen::Vector3d C = Eigen::Vector3d::Zero();
  auto over = [&](double a, const Eigen::Vector3d& c) {
    C += (1.0 - A) * c;
    A += (1.0 - A) * a;
  };
  auto over_hit = [&](const SurfaceHit& h) { over(h.rgba[3], h.rgba.head<3>().cast<double>()); };
  std::size_t h = 0;
  for (const VolumeSample& s : samples) {
    if (A >= early_termination) break;
    while (h < hits.size() && hits[h].depth <= s.z_front) over_hit(hits[h++]);
    // Hits inside the interval split it; each part keeps its share of the optical depth.
    double z = s.z_front;
    const double length = s.z_back - s.z_front;
    const double log1m = std::log1p(-std::min(s.alpha, 1.0 - 1e-16));
    auto part = [&](double z_end) {
      if (length <= 0) return;
      const double x = (z_end - z) / length;
      const double a = s.alpha >= 1.0 ? (x > 0 ? 1.0 : 0.0) : -std::expm1(x * log1m);
      if (s.alpha > 0) over(a, s.color * (a / s.alpha));
      z = z_end;
    };
    while (h < hits.size() && hits[h].depth < s.z_back) {
      part(hits[h].depth);
      over_hit(hits[h++]);
    }
    part(s.z_back);
  }
  while (h < hits.size() && A < early_termination) over_hit(hits[h++]);
  return {C.x(), C.y(), C.z(), A};
}

Image RenderReferenceWithGeometry(const Camera& camera, const RenderSettings& settings,
                                  const std::vector<RenderMaterial>& materials,
                                  std::span<const MaterialLook> looks, CompositeMode mode,
                                  const MeshReference& meshes,
                                  std::span<const Eigen::Isometry3d> X_WB,
                                  const ReferenceOptions& options, const PixelRect& rect) {
  ValidateRenderSettings(settings);
  ValidateLooks(looks);
  if (looks.size() < materials.size())
    throw InputError("reference: " + std::to_string(looks.size()) + " looks for " +
                     std::to_string(materials.size()) + " materials");
  const double alpha_min = options.apply_alpha_min ? settings.alpha_min : 0.0;
  // The reference renderer's fast sampling (index-space walk, empty cells skipped), so both
  // references classify the same samples at the same cost.
  std::vector<MaterialSampler> samplers;
  std::vector<int> index;  // material of each sampler
  for (std::size_t m = 0; m < materials.size(); ++m) {
    ValidateMaterial(materials[m], int(m));
    if (!materials[m].shown() || !(looks[m].transparency > 0)) continue;
    samplers.emplace_back(materials[m], settings, alpha_min);
    index.push_back(int(m));
  }
  const PixelRect region = rect.Intersect(PixelRect::Full(camera.width(), camera.height()));
  Image image(camera.width(), camera.height());
  auto render_rows = [&](int y_begin, int y_step) {
    struct Keyed {
      long k;
      int material;
      double alpha;
      Eigen::Vector3d color;
    };
    std::vector<Keyed> keyed;
    std::vector<VolumeSample> samples;
    std::vector<SurfaceHit> hits;
    std::vector<RayDirectionTerms> terms(samplers.size());
    for (int y = y_begin; y < region.y1; y += y_step) {
      for (int x = region.x0; x < region.x1; ++x) {
        const Ray ray = camera.PixelCentreRay(x, y);
        const double s_max = RayFarDistance(camera, ray);
        keyed.clear();
        for (std::size_t c = 0; c < samplers.size(); ++c) {
          const MaterialLook& look = looks[std::size_t(index[c])];
          MaterialRayCursor cursor(samplers[c], ray, settings.step, s_max, terms[c]);
          for (long k = cursor.range().k0; k <= cursor.range().k1; ++k) {
            const long next = cursor.NextCandidate(k);
            if (next != k) {  // [k, next) all below alpha_min
              k = next - 1;
              continue;
            }
            SampleClass sc;
            sc.alpha = cursor.OpacityAt(k).alpha;
            if (sc.alpha <= 0.0 || sc.alpha < alpha_min) continue;
            cursor.Shade(k, sc);
            const double t = look.transparency;
            const double a = mode == CompositeMode::kExact
                                 ? (sc.alpha >= 1.0 ? 1.0 : -std::expm1(t * std::log1p(-sc.alpha)))
                                 : t * sc.alpha;
            const Eigen::Vector3d colour = look.color.cast<double>() * sc.diffuse +
                                           look.specular_color.cast<double>() * sc.specular;
            keyed.push_back({k, index[c], a, a * colour});
          }
        }
        std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
          return a.k != b.k ? a.k < b.k : a.material < b.material;
        });
        samples.clear();
        for (std::size_t q = 0; q < keyed.size();) {
          std::size_t r = q;
          while (r < keyed.size() && keyed[r].k == keyed[q].k) ++r;
          VolumeSample s;
          s.z_front = SampleDepth(keyed[q].k, settings.step, ray);
          s.z_back = SampleDepth(keyed[q].k + 1, settings.step, ray);
          if (r == q + 1 || mode == CompositeMode::kPaper) {
            // One material, or the paper's order: one after the other.
            for (std::size_t u = q; u < r; ++u) {
              s.alpha = keyed[u].alpha;
              s.color = keyed[u].color;
              samples.push_back(s);
            }
          } else {
            // Coincident samples of several materials merge as deep "tidy" does (DESIGN §5).
            double transmit = 1, u_sum = 0;
            Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
            for (std::size_t v = q; v < r; ++v) {
              const double a = std::min(keyed[v].alpha, 1.0 - 1e-12);
              const double u = -std::log1p(-a);
              transmit *= 1 - a;
              u_sum += u;
              weighted += keyed[v].color * (u / a);
            }
            s.alpha = 1 - transmit;
            s.color =
                u_sum > 0 ? Eigen::Vector3d(weighted * (s.alpha / u_sum)) : Eigen::Vector3d::Zero();
            samples.push_back(s);
          }
          q = r;
        }
        meshes.Hits(x, y, X_WB, &hits);
        const Eigen::Vector4d rgba =
            CompositeSamplesAndHits(samples, hits, settings.early_termination);
        float* out = image.pixel(x, y);
        for (int c = 0; c < 3; ++c)
          out[c] = float(rgba[c] + (1.0 - rgba[3]) * settings.background[c]);
        out[3] = float(rgba[3]);
      }
    }
  };
  const int threads =
      options.threads > 0 ? options.threads : std::max(1, int(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(render_rows, region.y0 + t, threads);
  render_rows(region.y0, threads);
  for (std::thread& t : pool) t.join();
  return image;
}

}  // namespace superz
