// LoadMesh through OpenMesh's readers (OBJ, OFF, STL, PLY; polygons are triangulated). OpenMesh
// keeps going on faces it cannot insert (an edge with more than two faces, or two faces of
// opposite orientation): it says "complex edge/vertex" on its error stream (stderr) and re-adds
// the face with copied vertices, silently changing the surface. We listen to that stream and
// reject; likewise for faces naming vertices that do not exist, which it drops.

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <algorithm>
#include <cctype>
#include <cstring>
#include <iostream>
#include <mutex>
#include <sstream>

#include "superz/base/check.h"
#include "superz/geometry/internal/mesh_file_check.h"
#include "superz/geometry/mesh.h"

namespace superz {
namespace {

using OpenMeshTriangles = OpenMesh::TriMesh_ArrayKernelT<>;

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& field,
                       const std::string& found, const std::string& expected) {
  throw InputError(path.string() + ": " + field + ": found " + found + ", expected " + expected);
}

/** A second target of OpenMesh's error stream (which also goes on to stderr): records into
 * `capture` while a mesh is read. Connected once and never disconnected, because OpenMesh's
 * stream leaks its target wrapper on every disconnect. */
class ErrorSink : public std::streambuf {
 public:
  static ErrorSink& Get() {
    static ErrorSink* sink = [] {
      auto* s = new ErrorSink;  // lives as long as OpenMesh's stream
      static std::ostream stream(s);
      omerr().connect(stream);
      return s;
    }();
    return *sink;
  }
  std::ostringstream* capture = nullptr;

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    const char ch = char(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (capture) capture->write(s, n);
    return n;
  }
};

/** OpenMesh's streams are process-wide: one reader at a time. */
std::mutex& ErrorSinkMutex() {
  static std::mutex mutex;
  return mutex;
}

int CountOccurrences(const std::string& text, const std::string& word) {
  int n = 0;
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

Mesh LoadMeshChecked(const std::filesystem::path& path, const InputLimits& limits) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".obj" && ext != ".off" && ext != ".stl" && ext != ".ply")
    Fail(path, "extension", "'" + path.extension().string() + "'", ".obj, .off, .stl or .ply");
  CheckMeshFile(path, ext, limits);

  OpenMeshTriangles om;
  std::ostringstream messages;
  bool read = false, out_of_memory = false;
  std::string failure;
  {
    std::lock_guard<std::mutex> lock(ErrorSinkMutex());
    ErrorSink& sink = ErrorSink::Get();
    sink.capture = &messages;
    omlog().disable();
    try {
      OpenMesh::IO::Options options;
      read = OpenMesh::IO::read_mesh(om, path.string(), options);
    } catch (const std::bad_alloc&) {
      out_of_memory = true;
    } catch (const std::exception& e) {
      // Its PLY reader throws (even std::bad_alloc) on some broken headers.
      failure.append(" (").append(e.what()).append(")");
    }
    omlog().enable();
    sink.capture = nullptr;
  }
  if (out_of_memory) throw std::bad_alloc();
  if (!read)
    Fail(path, "file", "content OpenMesh cannot read" + failure,
         "a valid " + ext.substr(1) + " mesh (OBJ, OFF, STL or PLY)");
  const int invalid = CountOccurrences(messages.str(), "invalid vertex index");
  if (invalid > 0)
    Fail(path, "faces", std::to_string(invalid) + " face(s) with vertex indices out of range",
         "faces naming existing vertices");
  const int complex = CountOccurrences(messages.str(), "complex");
  if (complex > 0)
    Fail(path, "faces",
         std::to_string(complex) +
             " complex face(s) (an edge with more than two faces, or neighbours of opposite "
             "orientation)",
         "a manifold, consistently oriented mesh");
  if (om.n_faces() == 0) Fail(path, "faces", "0", "at least one triangle");

  std::vector<Eigen::Vector3f> positions;
  positions.reserve(om.n_vertices());
  for (const auto v : om.vertices()) {
    const auto& p = om.point(v);
    positions.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<Eigen::Vector3i> triangles;
  triangles.reserve(om.n_faces());
  for (const auto f : om.faces()) {
    Eigen::Vector3i t;
    int c = 0;
    for (const auto v : om.fv_range(f))
      if (c < 3) t[c++] = v.idx();
    if (c == 3) triangles.push_back(t);
  }
  for (const Eigen::Vector3f& p : positions)
    if (!p.allFinite()) Fail(path, "vertex", "a non-finite coordinate", "finite positions (mm)");
  Mesh mesh(std::move(positions), std::move(triangles));
  const MeshTopology topology = AnalyseTopology(mesh);
  if (!topology.manifold)
    Fail(path, "topology",
         std::to_string(topology.non_manifold_edges) + " non-manifold edge(s) and " +
             std::to_string(topology.non_manifold_vertices) + " non-manifold vertex(es)",
         "a manifold mesh");
  return mesh;
}

}  // namespace

Mesh LoadMesh(const std::filesystem::path& path, const InputLimits& limits) {
  try {
    return LoadMeshChecked(path, limits);
  } catch (const std::bad_alloc&) {
    throw InputError(path.string() +
                     ": out of memory while loading this mesh (the caps in README.md's \"Input "
                     "limits\" bound what a file may ask for)");
  }
}

}  // namespace superz
