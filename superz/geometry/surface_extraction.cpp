#include "superz/geometry/surface_extraction.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Decimater/Observer.hh>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <unordered_map>

#include "superz/base/check.h"

namespace superz {
namespace {

using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// Values with one voxel of `outside` around the grid, so that surfaces close at the border.
struct PaddedField {
  Eigen::Vector3i dims;  // of the padded grid
  std::vector<float> v;
  float at(int i, int j, int k) const {
    return v[(std::size_t(k) * dims.y() + std::size_t(j)) * dims.x() + std::size_t(i)];
  }
};

PaddedField Pad(const ScalarVolume& field, int smoothing_passes) {
  const GridGeometry& g = field.geometry();
  PaddedField p;
  p.dims = g.dims + Eigen::Vector3i::Constant(2);
  p.v.assign(std::size_t(p.dims.prod()), field.outside());
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i)
        p.v[(std::size_t(k + 1) * p.dims.y() + std::size_t(j + 1)) * p.dims.x() +
            std::size_t(i + 1)] = field.at(i, j, k);
  std::vector<float> tmp(p.v.size());
  const std::size_t stride[3] = {1, std::size_t(p.dims.x()),
                                 std::size_t(p.dims.x()) * std::size_t(p.dims.y())};
  for (int pass = 0; pass < smoothing_passes; ++pass)
    for (int axis = 0; axis < 3; ++axis) {
      const std::size_t s = stride[axis];
      for (int k = 0; k < p.dims.z(); ++k)
        for (int j = 0; j < p.dims.y(); ++j)
          for (int i = 0; i < p.dims.x(); ++i) {
            const int c = axis == 0 ? i : axis == 1 ? j : k;
            const std::size_t q = (std::size_t(k) * p.dims.y() + std::size_t(j)) * p.dims.x() + i;
            const float lo = c > 0 ? p.v[q - s] : field.outside();
            const float hi = c + 1 < p.dims[axis] ? p.v[q + s] : field.outside();
            tmp[q] = 0.25f * lo + 0.5f * p.v[q] + 0.25f * hi;
          }
      p.v.swap(tmp);
    }
  return p;
}

// `field` smoothed as Pad smooths it, on its own grid.
ScalarVolume Smoothed(const ScalarVolume& field, int smoothing_passes) {
  const PaddedField p = Pad(field, smoothing_passes);
  const GridGeometry& g = field.geometry();
  std::vector<float> values(g.num_voxels());
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i) values[g.Index(i, j, k)] = p.at(i + 1, j + 1, k + 1);
  return ScalarVolume(g, std::move(values), field.outside());
}

struct EdgeKey {
  std::size_t operator()(std::uint64_t k) const { return std::hash<std::uint64_t>()(k); }
};

}  // namespace

Mesh ExtractSurface(const ScalarVolume& field, const SurfaceOptions& options) {
  if (!std::isfinite(options.iso))
    throw InputError("surface extraction: iso must be finite; got " + std::to_string(options.iso));
  if (options.smoothing_passes < 0 || options.target_triangles < 0)
    throw InputError(
        "surface extraction: smoothing_passes and target_triangles must be >= 0; got " +
        std::to_string(options.smoothing_passes) + " and " +
        std::to_string(options.target_triangles));
  if (options.downsample < 1)
    throw InputError("surface extraction: downsample must be >= 1; got " +
                     std::to_string(options.downsample));
  const GridGeometry& g = field.geometry();
  if (g.num_voxels() == 0) return Mesh();
  if (options.downsample > 1) {
    // Smoothed on the fine grid, then averaged: smoothing the coarse grid would blur over
    // blocks, and a wall little thicker than a block (the knee's 4 mm skin in 3 mm blocks) would
    // fall below the iso-value wherever it lies across two of them, leaving a hole.
    SurfaceOptions coarse = options;
    coarse.smoothing_passes = 0;
    coarse.downsample = 1;
    return ExtractSurface(Downsample(Smoothed(field, options.smoothing_passes), options.downsample),
                          coarse);
  }
  const PaddedField p = Pad(field, options.smoothing_passes);
  const double iso = options.iso;
  const Eigen::Vector3i n = p.dims;
  auto id = [&](int i, int j, int k) {
    return (std::uint64_t(k) * std::uint64_t(n.y()) + std::uint64_t(j)) * std::uint64_t(n.x()) +
           std::uint64_t(i);
  };
  auto position = [&](const Eigen::Vector3d& padded_index) -> Eigen::Vector3f {
    return g.ToWorld(padded_index - Eigen::Vector3d::Ones()).cast<float>();
  };
  const bool mirrored = g.direction.determinant() < 0.0;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3i> triangles;
  std::unordered_map<std::uint64_t, int, EdgeKey> edge_vertex;
  const std::uint64_t total = std::uint64_t(n.prod());

  // Cube corner c has offset (c & 1, c >> 1 & 1, c >> 2 & 1); the six Kuhn tetrahedra run from
  // corner 0 to corner 7 adding one axis at a time.
  static constexpr int kAxis[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                      {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const double slices = std::max(1, n.z() - 1);
  for (int k = 0; k + 1 < n.z(); ++k) {
    if (options.progress) options.progress("extracting", k, slices);
    for (int j = 0; j + 1 < n.y(); ++j)
      for (int i = 0; i + 1 < n.x(); ++i) {
        float corner[8];
        bool any_in = false, any_out = false;
        for (int c = 0; c < 8; ++c) {
          corner[c] = p.at(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1));
          (corner[c] > iso ? any_in : any_out) = true;
        }
        if (!any_in || !any_out) continue;
        for (const auto& axes : kAxis) {
          int tet[4] = {0, 0, 0, 7};
          tet[1] = 1 << axes[0];
          tet[2] = tet[1] | (1 << axes[1]);
          std::array<int, 4> in{}, out{};
          int n_in = 0, n_out = 0;
          for (int t : tet) (corner[t] > iso ? in[n_in++] : out[n_out++]) = t;
          if (n_in == 0 || n_out == 0) continue;
          auto grid = [&](int c) {
            return Eigen::Vector3i(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1));
          };
          auto vertex = [&](int a, int b) {  // a inside, b outside
            const Eigen::Vector3i ga = grid(a), gb = grid(b);
            const std::uint64_t ia = id(ga.x(), ga.y(), ga.z()), ib = id(gb.x(), gb.y(), gb.z());
            const std::uint64_t key = std::min(ia, ib) * total + std::max(ia, ib);
            const auto found = edge_vertex.find(key);
            if (found != edge_vertex.end()) return found->second;
            // Kept off the corners, so that vertices of different edges never coincide.
            const double t =
                std::clamp((iso - corner[a]) / (double(corner[b]) - corner[a]), 1e-4, 1.0 - 1e-4);
            positions.push_back(position(ga.cast<double>() + t * (gb - ga).cast<double>()));
            edge_vertex.emplace(key, int(positions.size()) - 1);
            return int(positions.size()) - 1;
          };
          // Outward: from the inside corners towards the outside ones.
          Eigen::Vector3d in_c = Eigen::Vector3d::Zero(), out_c = Eigen::Vector3d::Zero();
          for (int q = 0; q < n_in; ++q) in_c += grid(in[q]).cast<double>() / n_in;
          for (int q = 0; q < n_out; ++q) out_c += grid(out[q]).cast<double>() / n_out;
          const Eigen::Vector3d outward = out_c - in_c;
          auto emit = [&](int a, int b, int c) {
            const Eigen::Vector3d pa = positions[a].cast<double>(),
                                  pb = positions[b].cast<double>(),
                                  pc = positions[c].cast<double>();
            // Compare in index space: spacing is positive, so orientation is the same (a
            // turned grid's edges are first taken back to its frame, and a flip in its direction
            // reverses the winding in W).
            const Eigen::Vector3d nrm = g.VectorToGrid(pb - pa)
                                            .cross(g.VectorToGrid(pc - pa))
                                            .cwiseQuotient(g.spacing.cwiseProduct(g.spacing));
            if ((nrm.dot(outward) >= 0) != mirrored)
              triangles.emplace_back(a, b, c);
            else
              triangles.emplace_back(a, c, b);
          };
          if (n_in == 1 || n_out == 1) {
            const bool one_in = n_in == 1;
            const int apex = one_in ? in[0] : out[0];
            const std::array<int, 4>& others = one_in ? out : in;
            int v[3];
            for (int q = 0; q < 3; ++q)
              v[q] = one_in ? vertex(apex, others[q]) : vertex(others[q], apex);
            emit(v[0], v[1], v[2]);
          } else {
            // Two in, two out: a quad over the four crossing edges, in cyclic order.
            const int a = vertex(in[0], out[0]), b = vertex(in[0], out[1]);
            const int c = vertex(in[1], out[1]), d = vertex(in[1], out[0]);
            emit(a, b, c);
            emit(a, c, d);
          }
        }
      }
  }
  if (options.progress) options.progress("extracting", slices, slices);
  Mesh mesh(std::move(positions), std::move(triangles));
  if (options.target_triangles > 0 && int(mesh.num_triangles()) > options.target_triangles)
    return DecimateMesh(mesh, options.target_triangles, options.progress);
  return mesh;
}

Mesh ExtractLabelSurface(const LabelVolume& volume, std::uint16_t label,
                         const SurfaceOptions& options) {
  if (!(options.iso > 0.0 && options.iso < 1.0))
    throw InputError("surface extraction: a label's iso must be in (0, 1); got " +
                     std::to_string(options.iso));
  const auto counts = volume.LabelCounts();
  const auto found = counts.find(label);
  if (found == counts.end() || found->second == 0) {
    std::string present;
    for (const auto& [l, c] : counts) present += (present.empty() ? "" : ", ") + std::to_string(l);
    throw InputError("surface extraction: label " + std::to_string(label) +
                     " has no voxel in the volume (labels present: " + present + ")");
  }
  return ExtractSurface(LabelIndicator(volume, label), options);
}

namespace {

// Reports a decimation's collapses; each removes two triangles, so about (n - target) / 2 in all.
class CollapseProgress : public OpenMesh::Decimater::Observer {
 public:
  CollapseProgress(const std::function<void(std::string_view, double, double)>& progress,
                   double total)
      : Observer(std::max<std::size_t>(1, std::size_t(total / 200))),
        progress_(progress),
        total_(total) {}
  void notify(std::size_t step) override { progress_("decimating", double(step), total_); }

 private:
  const std::function<void(std::string_view, double, double)>& progress_;
  double total_;
};

}  // namespace

Mesh DecimateMesh(const Mesh& mesh, int target_triangles,
                  const std::function<void(std::string_view, double, double)>& progress) {
  if (target_triangles < 4)
    throw InputError("decimation: target_triangles must be at least 4; got " +
                     std::to_string(target_triangles));
  OmMesh om;
  std::vector<OmMesh::VertexHandle> handles;
  handles.reserve(mesh.num_vertices());
  for (const Eigen::Vector3f& p : mesh.positions())
    handles.push_back(om.add_vertex(OmMesh::Point(p.x(), p.y(), p.z())));
  for (const Eigen::Vector3i& t : mesh.triangles())
    om.add_face(handles[t.x()], handles[t.y()], handles[t.z()]);
  om.request_face_normals();
  om.update_face_normals();
  OpenMesh::Decimater::DecimaterT<OmMesh> decimater(om);
  OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OmMesh>::Handle no_flip;
  decimater.add(quadric);
  decimater.add(no_flip);
  // A small bound keeps thin shells (the skin) from folding into slots.
  decimater.module(no_flip).set_max_normal_deviation(20.0);
  decimater.initialize();
  const double collapses =
      std::max(1.0, (double(mesh.num_triangles()) - double(target_triangles)) / 2.0);
  std::optional<CollapseProgress> observer;
  if (progress) {
    progress("decimating", 0, collapses);
    decimater.set_observer(&observer.emplace(progress, collapses));
  }
  decimater.decimate_to_faces(0, std::size_t(target_triangles));
  decimater.set_observer(nullptr);
  if (progress) progress("decimating", collapses, collapses);
  om.garbage_collection();
  std::vector<Eigen::Vector3f> positions;
  positions.reserve(om.n_vertices());
  for (const auto v : om.vertices()) {
    const OmMesh::Point& p = om.point(v);
    positions.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<Eigen::Vector3i> triangles;
  triangles.reserve(om.n_faces());
  for (const auto f : om.faces()) {
    Eigen::Vector3i t;
    int q = 0;
    for (const auto v : om.fv_range(f)) t[q++] = v.idx();
    triangles.push_back(t);
  }
  return Mesh(std::move(positions), std::move(triangles));
}

}  // namespace superz
