// Mesh arrays, vertex normals and topology analysis. The analysis runs on the plain arrays rather
// than on OpenMesh's half-edge structure, because OpenMesh cannot hold the non-manifold input we
// want to report (it drops or splits such faces).

#include "superz/geometry/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include "superz/base/check.h"

namespace superz {
namespace {

std::uint64_t EdgeKey(int a, int b) {
  const auto lo = std::uint32_t(std::min(a, b)), hi = std::uint32_t(std::max(a, b));
  return (std::uint64_t(lo) << 32) | hi;
}

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

Mesh::Mesh(std::vector<Eigen::Vector3f> positions, std::vector<Eigen::Vector3i> triangles)
    : positions_(std::move(positions)), triangles_(std::move(triangles)) {
  const int nv = int(positions_.size());
  for (const Eigen::Vector3i& t : triangles_)
    SUPERZ_CHECK(t.minCoeff() >= 0 && t.maxCoeff() < nv, "triangle indices must name vertices");
  // Angle-weighted face normals: independent of how a surface is split into triangles.
  std::vector<Eigen::Vector3d> sum(positions_.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& t : triangles_) {
    const Eigen::Vector3d p[3] = {positions_[t[0]].cast<double>(), positions_[t[1]].cast<double>(),
                                  positions_[t[2]].cast<double>()};
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    if (n.squaredNorm() == 0.0) continue;
    const Eigen::Vector3d unit = n.normalized();
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d u = p[(c + 1) % 3] - p[c], w = p[(c + 2) % 3] - p[c];
      const double angle = std::atan2(u.cross(w).norm(), u.dot(w));
      sum[t[c]] += angle * unit;
    }
  }
  normals_.resize(positions_.size());
  for (std::size_t v = 0; v < sum.size(); ++v)
    normals_[v] = sum[v].squaredNorm() > 0.0 ? Eigen::Vector3f(sum[v].normalized().cast<float>())
                                             : Eigen::Vector3f::UnitZ();  // isolated vertex
}

Eigen::AlignedBox3f Mesh::Bounds() const {
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : positions_) box.extend(p);
  return box;
}

MeshTopology AnalyseTopology(const Mesh& mesh) {
  MeshTopology topology;
  // Directed use of each undirected edge: a manifold, consistently oriented edge is used once in
  // each direction.
  struct EdgeUse {
    int forward = 0, backward = 0;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(mesh.num_triangles() * 2);
  for (const Eigen::Vector3i& t : mesh.triangles())
    for (int c = 0; c < 3; ++c) {
      const int a = t[c], b = t[(c + 1) % 3];
      EdgeUse& use = edges[EdgeKey(a, b)];
      (a < b ? use.forward : use.backward) += 1;
    }
  for (const auto& [key, use] : edges) {
    const int faces = use.forward + use.backward;
    if (faces == 1) ++topology.boundary_edges;
    // More than two faces, or two that disagree in orientation.
    if (faces > 2 || (faces == 2 && use.forward != 1)) ++topology.non_manifold_edges;
  }

  // A vertex is manifold when its faces form one fan: the graph of its link (each face joins its
  // two other corners) is connected.
  const std::size_t nv = mesh.num_vertices();
  std::vector<std::vector<int>> faces_of(nv);
  for (std::size_t f = 0; f < mesh.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) faces_of[mesh.triangles()[f][c]].push_back(int(f));
  std::vector<int> link, parent;
  for (std::size_t v = 0; v < nv; ++v) {
    if (faces_of[v].size() < 2) continue;
    link.clear();
    for (int f : faces_of[v])
      for (int c = 0; c < 3; ++c)
        if (mesh.triangles()[f][c] != int(v)) link.push_back(mesh.triangles()[f][c]);
    std::sort(link.begin(), link.end());
    link.erase(std::unique(link.begin(), link.end()), link.end());
    parent.resize(link.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto slot = [&](int w) {
      return int(std::lower_bound(link.begin(), link.end(), w) - link.begin());
    };
    int components = int(link.size());
    for (int f : faces_of[v]) {
      int other[2], n = 0;
      for (int c = 0; c < 3; ++c)
        if (mesh.triangles()[f][c] != int(v) && n < 2) other[n++] = mesh.triangles()[f][c];
      if (n < 2) continue;  // degenerate face
      const int a = Find(parent, slot(other[0])), b = Find(parent, slot(other[1]));
      if (a != b) {
        parent[a] = b;
        --components;
      }
    }
    if (components > 1) ++topology.non_manifold_vertices;
  }
  topology.closed = topology.boundary_edges == 0;
  topology.manifold = topology.non_manifold_edges == 0 && topology.non_manifold_vertices == 0;
  return topology;
}

}  // namespace superz
