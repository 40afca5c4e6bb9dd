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
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include "superz/base/check.h"
#include "superz/geometry/mesh.h"

namespace superz {
namespace {

using OpenMeshTriangles = OpenMesh::TriMesh_ArrayKernelT<>;

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& field,
                       const std::string& found, const std::string& expected) {
  throw InputError(path.string() + ": " + field + ": found " + found + ", expected " + expected);
}

std::uintmax_t ParseCount(const std::filesystem::path& path, const std::string& field,
                          const std::string& token, std::uintmax_t limit) {
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    if (token.empty() || token[0] == '-') throw std::invalid_argument(token);
    value = std::stoull(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != token.size()) Fail(path, field, "'" + token + "'", "a count");
  if (value > limit)
    Fail(path, field, std::to_string(value),
         "at most " + std::to_string(limit) + " (the file is too short for more)");
  return value;
}

/** Checks the element counts of OFF, PLY and binary STL headers against the file size before
 * OpenMesh reads them: it trusts them and reserves memory accordingly (gigabytes for a broken
 * header). */
void CheckHeaderCounts(const std::filesystem::path& path, const std::string& ext) {
  const std::uintmax_t size = std::filesystem::file_size(path);
  std::ifstream in(path, std::ios::binary);
  if (ext == ".stl") {
    char head[84] = {};
    in.read(head, 84);
    const bool ascii = in.gcount() >= 5 && std::strncmp(head, "solid", 5) == 0;
    std::uint32_t count = 0;
    if (in.gcount() == 84) std::memcpy(&count, head + 80, 4);
    const bool binary_fits = in.gcount() == 84 && 84 + 50 * std::uintmax_t(count) == size;
    if (!ascii && !binary_fits)
      Fail(path, "triangle count",
           in.gcount() < 84 ? "a " + std::to_string(in.gcount()) + "-byte file"
                            : std::to_string(count),
           "a binary STL of 84 + 50 * count bytes (" + std::to_string(size) + " here)");
    return;
  }
  std::string line;
  auto next = [&](std::string& out) {
    while (std::getline(in, out)) {
      if (!out.empty() && out.back() == '\r') out.pop_back();
      const auto first = out.find_first_not_of(" \t");
      if (first == std::string::npos || out[first] == '#') continue;
      return true;
    }
    return false;
  };
  if (ext == ".off") {
    if (!next(line)) Fail(path, "header", "an empty file", "an OFF header");
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword.find("OFF") == std::string::npos)
      Fail(path, "header", "'" + keyword + "'", "a first word ending in OFF");
    if (keyword.find("BINARY") != std::string::npos) return;
    std::vector<std::string> counts;
    for (std::string w; words >> w;) counts.push_back(w);
    if (counts.empty() && next(line)) {
      std::istringstream more(line);
      for (std::string w; more >> w;) counts.push_back(w);
    }
    if (counts.size() < 2) Fail(path, "header", "'" + line + "'", "vertex, face and edge counts");
    ParseCount(path, "vertex count", counts[0], size / 2);
    ParseCount(path, "face count", counts[1], size / 2);
  } else if (ext == ".ply") {
    std::size_t read = 0;
    bool ended = false;
    while (std::getline(in, line) && read < (1u << 20)) {
      read += line.size() + 1;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::istringstream words(line);
      std::string word, name, count;
      words >> word;
      if (word == "end_header") {
        ended = true;
        break;
      }
      if (word == "element") {
        words >> name >> count;
        ParseCount(path, "element " + name, count, size);
      }
    }
    if (!ended) Fail(path, "header", "no end_header line", "a PLY header ending in end_header");
  }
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

}  // namespace

Mesh LoadMesh(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".obj" && ext != ".off" && ext != ".stl" && ext != ".ply")
    Fail(path, "extension", "'" + path.extension().string() + "'", ".obj, .off, .stl or .ply");
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    Fail(path, "file", "no such file", "an existing mesh file");

  CheckHeaderCounts(path, ext);

  OpenMeshTriangles om;
  std::ostringstream messages;
  bool read = false;
  std::string failure;
  {
    std::lock_guard<std::mutex> lock(ErrorSinkMutex());
    ErrorSink& sink = ErrorSink::Get();
    sink.capture = &messages;
    omlog().disable();
    try {
      OpenMesh::IO::Options options;
      read = OpenMesh::IO::read_mesh(om, path.string(), options);
    } catch (const std::exception& e) {
      // Its PLY reader throws (even std::bad_alloc) on some broken headers.
      failure.append(" (").append(e.what()).append(")");
    }
    omlog().enable();
    sink.capture = nullptr;
  }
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

}  // namespace superz
