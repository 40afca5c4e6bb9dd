#pragma once
// Triangle meshes: probes, tools and surface models. Plain arrays here; OpenMesh does the
// loading, building, checking and decimation behind them.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "superz/base/input_limits.h"

namespace superz {

class Mesh {
 public:
  Mesh() = default;
  Mesh(std::vector<Eigen::Vector3f> positions, std::vector<Eigen::Vector3i> triangles);

  const std::vector<Eigen::Vector3f>& positions() const { return positions_; }  // mm (nv)
  const std::vector<Eigen::Vector3f>& normals() const { return normals_; }      // unit (nv)
  const std::vector<Eigen::Vector3i>& triangles() const { return triangles_; }  // (nt), CCW out
  std::size_t num_vertices() const { return positions_.size(); }
  std::size_t num_triangles() const { return triangles_.size(); }
  Eigen::AlignedBox3f Bounds() const;

 private:
  std::vector<Eigen::Vector3f> positions_;
  std::vector<Eigen::Vector3f> normals_;
  std::vector<Eigen::Vector3i> triangles_;
};

/** How a mesh is shaped as a surface. */
struct MeshTopology {
  bool manifold = true;  // every edge has one or two faces, every vertex one fan
  bool closed = true;    // no boundary edges
  int boundary_edges = 0;
  int non_manifold_edges = 0;
  int non_manifold_vertices = 0;
};
MeshTopology AnalyseTopology(const Mesh& mesh);

/** Loads OBJ, OFF, STL or PLY; throws InputError naming the file for an unreadable, empty or
 * non-manifold mesh, one asking for more than `limits` allow (vertices, faces, a face's vertices)
 * or one that exhausts memory. */
Mesh LoadMesh(const std::filesystem::path& path, const InputLimits& limits = DefaultInputLimits());
/** Writes Wavefront OBJ (positions and triangles, in the mesh's own frame and units); throws
 * InputError naming the file for another extension or a file that cannot be written. */
void SaveMesh(const std::filesystem::path& path, const Mesh& mesh);

/** The paper's probe (Fig. 18): a cylindrical shaft capped by a hemispherical tip. The tip centre
 * is at the origin of the probe frame P and the shaft runs along +z. About 1160 triangles with the
 * defaults. */
struct ProbeShape {
  double radius = 1.5;   // mm, shaft and tip
  double length = 40.0;  // mm, shaft from tip centre to the back cap
  int segments = 24;     // around the axis
  int shaft_rings = 12;  // along the shaft
  int tip_rings = 12;    // from the tip's pole to its equator
};
Mesh MakeProbeMesh(const ProbeShape& shape = {});

/** A UV sphere centred at the origin, about `target_triangles` triangles (1200 by default). */
Mesh MakeSphereMesh(double radius, int target_triangles = 1200);

}  // namespace superz
