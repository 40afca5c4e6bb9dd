// SaveMesh: Wavefront OBJ written directly (positions and triangles only), with enough digits
// that LoadMesh reads back the same floats.

#include <limits>
#include <sstream>

#include "superz/base/check.h"
#include "superz/base/output_file.h"
#include "superz/geometry/mesh.h"

namespace superz {

void SaveMesh(const std::filesystem::path& path, const Mesh& mesh) {
  if (path.extension() != ".obj")
    throw InputError(path.string() + ": extension: found '" + path.extension().string() +
                     "', expected .obj");
  std::ostringstream out;
  out.precision(std::numeric_limits<float>::max_digits10);
  out << "# superz mesh: " << mesh.num_vertices() << " vertices, " << mesh.num_triangles()
      << " triangles, mm\n";
  for (const Eigen::Vector3f& p : mesh.positions())
    out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const Eigen::Vector3i& t : mesh.triangles())  // OBJ counts vertices from 1
    out << "f " << t.x() + 1 << ' ' << t.y() + 1 << ' ' << t.z() + 1 << '\n';
  WriteFileAtomically(path, out.str());
}

}  // namespace superz
