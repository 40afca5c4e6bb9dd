#include "superz/geometry/internal/mesh_file_check.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "superz/base/check.h"
#include "superz/base/input_file.h"

namespace superz {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& field,
                       const std::string& found, const std::string& expected) {
  throw InputError(path.string() + ": " + field + ": found " + found + ", expected " + expected);
}

std::string Line(int number) { return "line " + std::to_string(number); }

/** A count no larger than `cap` (named by `cap_name`) nor `fits` (what the file's size allows). */
std::uint64_t ParseCount(const std::filesystem::path& path, const std::string& field,
                         const std::string& token, std::uint64_t cap, const char* cap_name,
                         std::uint64_t fits) {
  std::uint64_t value = 0;
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  if (token.empty() || result.ec != std::errc() || result.ptr != end)
    Fail(path, field, "'" + token + "'", "a count");
  if (cap_name && value > cap)
    Fail(path, field, std::to_string(value), "at most " + CapText(cap_name, cap));
  if (value > fits)
    Fail(path, field, std::to_string(value),
         "at most " + std::to_string(fits) + " (the file is too short for more)");
  return value;
}

bool ParseNumber(std::string_view token, double* value) {
  const auto result = std::from_chars(token.data(), token.data() + token.size(), *value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size();
}

/** Lines that are neither blank nor '#' comments. */
class ContentLines {
 public:
  explicit ContentLines(std::istream& in) : in_(in) {}
  bool Next(std::string& out) {
    while (std::getline(in_, out)) {
      ++number_;
      if (!out.empty() && out.back() == '\r') out.pop_back();
      const auto first = out.find_first_not_of(" \t");
      if (first == std::string::npos || out[first] == '#') continue;
      return true;
    }
    return false;
  }
  int number() const { return number_; }

 private:
  std::istream& in_;
  int number_ = 0;
};

void CheckStl(const std::filesystem::path& path, std::ifstream& in, std::uintmax_t size,
              const InputLimits& limits) {
  char head[84] = {};
  in.read(head, 84);
  const std::streamsize got = in.gcount();
  const bool ascii = got >= 5 && std::strncmp(head, "solid", 5) == 0;
  std::uint32_t count = 0;
  if (got == 84) std::memcpy(&count, head + 80, 4);
  const bool binary_fits = got == 84 && 84 + 50 * std::uintmax_t(count) == size;
  if (binary_fits) {
    if (count > limits.max_mesh_faces)
      Fail(path, "triangle count", std::to_string(count),
           "at most " + CapText("SUPERZ_MAX_MESH_FACES", limits.max_mesh_faces));
    return;
  }
  if (!ascii)
    Fail(path, "triangle count",
         got < 84 ? "a " + std::to_string(got) + "-byte file" : std::to_string(count),
         "a binary STL of 84 + 50 * count bytes (" + std::to_string(size) + " here)");
  // ASCII: OpenMesh reads a coordinate it cannot parse ("nan", "inf", "1e999") as 0.
  in.clear();
  in.seekg(0);
  ContentLines lines(in);
  std::uint64_t facets = 0;
  for (std::string line; lines.Next(line);) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "facet" && ++facets > limits.max_mesh_faces)
      Fail(path, Line(lines.number()),
           "more than " + std::to_string(limits.max_mesh_faces) + " facets",
           "at most " + CapText("SUPERZ_MAX_MESH_FACES", limits.max_mesh_faces));
    if (word != "vertex") continue;
    std::string xyz[3], extra;
    words >> xyz[0] >> xyz[1] >> xyz[2];
    double v = 0;
    bool ok = !(words >> extra);
    for (const std::string& c : xyz) ok = ok && ParseNumber(c, &v) && std::isfinite(v);
    if (!ok)
      Fail(path, Line(lines.number()), "'" + line.substr(line.find_first_not_of(" \t")) + "'",
           "vertex X Y Z with three finite numbers");
  }
}

/** [ST][C][N][4][n]OFF, the first word of an OFF file: a word that merely holds OFF (and
 * BINARY, say) would make superz and OpenMesh read the counts differently. */
bool IsOffKeyword(std::string_view word) {
  for (std::string_view prefix : {"ST", "C", "N", "4", "n"})
    if (word.substr(0, prefix.size()) == prefix) word.remove_prefix(prefix.size());
  return word == "OFF";
}

/** A decimal integer in [0, vertices). */
bool IsVertexIndex(std::string_view text, std::uint64_t vertices) {
  if (text.empty() || text.size() > 19 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  return std::stoull(std::string(text)) < vertices;
}

void CheckOff(const std::filesystem::path& path, std::ifstream& in, std::uintmax_t size,
              const InputLimits& limits) {
  ContentLines lines(in);
  std::string line;
  if (!lines.Next(line)) Fail(path, "header", "an empty file", "an OFF header");
  std::istringstream words(line);
  std::string keyword;
  words >> keyword;
  if (!IsOffKeyword(keyword)) Fail(path, "header", "'" + keyword + "'", "[ST][C][N][4][n]OFF");
  // The variants add columns (texture, colour, normal, a fourth coordinate, a dimension) that
  // OpenMesh reads from the stream by the keyword's letters; superz checks plain OFF alone.
  if (keyword != "OFF")
    Fail(path, "header", "'" + keyword + "'",
         "plain OFF (superz reads no colour, normal or texture columns: write the mesh as OFF, "
         "OBJ, STL or PLY)");
  std::string rest;
  words >> rest;
  // Binary OFF states no byte order (Geomview writes big endian, OpenMesh reads the host's), so
  // its counts cannot be checked as OpenMesh will read them: refused.
  if (rest == "BINARY")
    Fail(path, "header", "'" + line + "'",
         "ASCII OFF (binary OFF states no byte order: write the mesh as ASCII OFF, OBJ, STL or "
         "PLY)");
  // OpenMesh takes the counts from the line after the keyword's, whatever follows the keyword:
  // counts beside it would be skipped and the first vertex read as counts.
  if (!rest.empty())
    Fail(path, "header", "'" + line + "'", "the keyword alone on its line, the counts on the next");
  std::vector<std::string> counts;
  if (lines.Next(line)) {
    std::istringstream more(line);
    for (std::string w; more >> w;) counts.push_back(w);
  }
  // All three: OpenMesh reads three numbers whatever the line holds, and reserves the third's
  // edges (a missing one is the next line's first number: 101000000000 of them took 17 GB).
  if (counts.size() < 3) Fail(path, "header", "'" + line + "'", "vertex, face and edge counts");
  const std::uint64_t vertices =
      ParseCount(path, "vertex count", counts[0], limits.max_mesh_vertices,
                 "SUPERZ_MAX_MESH_VERTICES", size / 2);
  const std::uint64_t faces = ParseCount(path, "face count", counts[1], limits.max_mesh_faces,
                                         "SUPERZ_MAX_MESH_FACES", size / 2);
  const std::uint64_t edges = ParseCount(path, "edge count", counts[2], 0, nullptr, size);
  std::uint64_t corners_in_all = 0;
  // OpenMesh reads the numbers as one stream, not line by line: a vertex line short of its three
  // coordinates, or a face short of its indices, would shift every count after it (a face
  // count read from a coordinate, -13 as 2^64 - 13), so each line is held to its shape here.
  for (std::uint64_t v = 0; v < vertices; ++v) {
    if (!lines.Next(line))
      Fail(path, "vertices", std::to_string(v) + " lines", std::to_string(vertices));
    std::istringstream numbers_in(line);
    std::size_t numbers = 0;
    double value = 0;
    for (std::string w; numbers_in >> w; ++numbers)
      if (!ParseNumber(w, &value) || !std::isfinite(value))
        Fail(path, Line(lines.number()), "'" + w + "' in a vertex", "finite numbers");
    if (numbers != 3)
      Fail(path, Line(lines.number()), std::to_string(numbers) + " numbers in a vertex", "X Y Z");
  }
  for (std::uint64_t f = 0; f < faces; ++f) {
    if (!lines.Next(line)) Fail(path, "faces", std::to_string(f) + " lines", std::to_string(faces));
    std::istringstream face(line);
    std::string n;
    face >> n;
    const std::uint64_t corners =
        ParseCount(path, Line(lines.number()) + ": face vertex count", n, limits.max_face_vertices,
                   "SUPERZ_MAX_FACE_VERTICES", size);
    if (corners < 3) Fail(path, Line(lines.number()), "a face of " + n + " vertices", "at least 3");
    corners_in_all += corners;
    for (std::uint64_t c = 0; c < corners; ++c) {
      std::string index;
      if (!(face >> index))
        Fail(path, Line(lines.number()), std::to_string(c) + " vertex indices",
             std::to_string(corners) + " as the face's count says");
      if (!IsVertexIndex(index, vertices))
        Fail(path, Line(lines.number()), "vertex index '" + index + "'",
             "an integer in [0, " + std::to_string(vertices) + ")");
    }
    // After the indices only a colour: three or four numbers in [0, 255] (OpenMesh reads them
    // as one); anything else it reads as more of the stream.
    std::size_t colour = 0;
    double value = 0;
    for (std::string w; face >> w; ++colour)
      if (!ParseNumber(w, &value) || !(value >= 0 && value <= 255))
        Fail(path, Line(lines.number()), "'" + w + "' after a face's indices",
             "a colour of numbers in [0, 255]");
    if (colour != 0 && colour != 3 && colour != 4)
      Fail(path, Line(lines.number()), std::to_string(colour) + " numbers after a face's indices",
           "none, or a colour of 3 or 4");
  }
  // Every edge borders a face corner: more is a count OpenMesh would reserve for nothing.
  if (edges > corners_in_all)
    Fail(path, "edge count", std::to_string(edges),
         "at most the faces' " + std::to_string(corners_in_all) + " corners");
}

/** An integer index with an optional minus sign (OBJ counts back from the end with it). */
bool IsObjIndex(std::string_view text) {
  if (!text.empty() && text.front() == '-') text.remove_prefix(1);
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/** V, V/T, V/T/N or V//N: OpenMesh asserts (aborts) on a corner without its vertex index. */
bool IsObjFaceCorner(std::string_view corner) {
  const std::size_t first = corner.find('/');
  if (!IsObjIndex(corner.substr(0, first))) return false;
  if (first == std::string_view::npos) return true;
  const std::string_view rest = corner.substr(first + 1);
  const std::size_t second = rest.find('/');
  const std::string_view texture = rest.substr(0, second);
  if (second == std::string_view::npos) return IsObjIndex(texture);
  return (texture.empty() || IsObjIndex(texture)) && IsObjIndex(rest.substr(second + 1));
}

void CheckObj(const std::filesystem::path& path, std::ifstream& in, const InputLimits& limits) {
  ContentLines lines(in);
  std::uint64_t vertices = 0, faces = 0;
  for (std::string line; lines.Next(line);) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "v" && ++vertices > limits.max_mesh_vertices)
      Fail(path, Line(lines.number()),
           "more than " + std::to_string(limits.max_mesh_vertices) + " vertices",
           "at most " + CapText("SUPERZ_MAX_MESH_VERTICES", limits.max_mesh_vertices));
    if (word == "f") {
      if (++faces > limits.max_mesh_faces)
        Fail(path, Line(lines.number()),
             "more than " + std::to_string(limits.max_mesh_faces) + " faces",
             "at most " + CapText("SUPERZ_MAX_MESH_FACES", limits.max_mesh_faces));
      std::uint64_t corners = 0;
      for (std::string w; words >> w;) {
        if (!IsObjFaceCorner(w))
          Fail(path, Line(lines.number()), "a face corner '" + w + "'",
               "V, V/T, V/T/N or V//N with integer indices");
        ++corners;
      }
      if (corners > limits.max_face_vertices)
        Fail(path, Line(lines.number()), "a face of " + std::to_string(corners) + " vertices",
             "at most " + CapText("SUPERZ_MAX_FACE_VERTICES", limits.max_face_vertices));
    }
    // OpenMesh opens each material library beside the file: a FIFO there would block it.
    if (word == "mtllib")
      for (std::string name; words >> name;) {
        const std::filesystem::path library = path.parent_path() / name;
        std::error_code error;
        if (std::filesystem::exists(library, error)) try {
            RequireRegularFile(library, "a material library");
          } catch (const InputError& e) {
            Fail(path, Line(lines.number()) + ": mtllib", "'" + name + "' (" + e.what() + ")",
                 "a regular file");
          }
      }
  }
}

struct PlyProperty {
  int size = 0;        // bytes of a scalar, or of a list's items
  int count_size = 0;  // bytes of a list's count; 0 for a scalar
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

/** Bytes of a PLY scalar type, or 0 for a name that is not one. */
int PlyTypeSize(const std::string& type) {
  static const std::pair<const char*, int> kTypes[] = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : kTypes)
    if (type == name) return size;
  return 0;
}

std::vector<PlyElement> ReadPlyHeader(const std::filesystem::path& path, std::ifstream& in,
                                      std::uintmax_t size, const InputLimits& limits,
                                      std::string* format) {
  std::vector<PlyElement> elements;
  std::string line;
  int number = 0;
  auto next = [&] {
    if (!std::getline(in, line)) return false;
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next() || line != "ply") Fail(path, Line(1), "'" + line.substr(0, 20) + "'", "'ply'");
  std::uintmax_t read = 0;
  while (true) {
    if (!next()) Fail(path, "header", "no end_header line", "a PLY header ending in end_header");
    read += line.size() + 1;
    if (read > (1u << 20))
      Fail(path, "header", "more than 1 MiB", "a PLY header ending in end_header");
    std::istringstream in_line(line);
    std::vector<std::string> w;
    for (std::string word; in_line >> word;) w.push_back(word);
    const std::string where = Line(number);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      double version = 0;
      if (w.size() != 3 ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian") ||
          !ParseNumber(w[2], &version) || version != 1.0)
        Fail(path, where, "'" + line + "'",
             "format ascii|binary_little_endian|binary_big_endian 1.0");
      *format = w[1];
    } else if (w[0] == "element") {
      if (w.size() != 3) Fail(path, where, "'" + line + "'", "element NAME COUNT");
      PlyElement e;
      e.name = w[1];
      const bool vertex = e.name == "vertex", face = e.name == "face";
      e.count = ParseCount(path, where + ": element " + e.name, w[2],
                           vertex ? limits.max_mesh_vertices : limits.max_mesh_faces,
                           vertex ? "SUPERZ_MAX_MESH_VERTICES"
                           : face ? "SUPERZ_MAX_MESH_FACES"
                                  : nullptr,
                           size);
      elements.push_back(e);
    } else if (w[0] == "property") {
      if (elements.empty())
        Fail(path, where, "'" + line + "' before any element", "an element line first");
      PlyProperty p;
      if (w.size() == 3 && (p.size = PlyTypeSize(w[1])) > 0) {
        elements.back().properties.push_back(p);
        continue;
      }
      const int count_size = w.size() == 5 && w[1] == "list" ? PlyTypeSize(w[2]) : 0;
      p.size = w.size() == 5 ? PlyTypeSize(w[3]) : 0;
      if (count_size == 0 || p.size == 0 || w[2] == "float" || w[2] == "float32" ||
          w[2] == "double" || w[2] == "float64")
        Fail(path, where, "'" + line + "'",
             "property TYPE NAME or property list COUNT_TYPE ITEM_TYPE NAME (an integer count "
             "type)");
      p.count_size = count_size;
      elements.back().properties.push_back(p);
    } else {
      Fail(path, where, "'" + line + "'", "format, element, property, comment or end_header");
    }
  }
  if (format->empty()) Fail(path, "header", "no format line", "format ascii|binary_... 1.0");
  return elements;
}

/** A list's count, from ASCII text or binary bytes of the given order. */
std::uint64_t ReadPlyCount(std::ifstream& in, int count_size, const std::string& format, bool* ok) {
  if (format == "ascii") {
    std::string token;
    in >> token;
    std::int64_t value = -1;
    const auto r = std::from_chars(token.data(), token.data() + token.size(), value);
    *ok =
        !token.empty() && r.ec == std::errc() && r.ptr == token.data() + token.size() && value >= 0;
    return std::uint64_t(*ok ? value : 0);
  }
  unsigned char bytes[4] = {};
  in.read(reinterpret_cast<char*>(bytes), count_size);
  *ok = bool(in);
  std::uint64_t value = 0;
  const bool big = format == "binary_big_endian";
  for (int b = 0; b < count_size; ++b)
    value |= std::uint64_t(bytes[big ? count_size - 1 - b : b]) << (8 * b);
  return value;  // a negative count of a signed type reads as a huge one: the cap refuses it
}

void CheckPly(const std::filesystem::path& path, std::ifstream& in, std::uintmax_t size,
              const InputLimits& limits) {
  std::string format;
  const std::vector<PlyElement> elements = ReadPlyHeader(path, in, size, limits, &format);
  const bool ascii = format == "ascii";
  std::string token;
  for (const PlyElement& e : elements) {
    for (std::uint64_t item = 0; item < e.count; ++item) {
      const std::string where = "element " + e.name + " " + std::to_string(item);
      for (const PlyProperty& p : e.properties) {
        std::uint64_t values = 1;
        if (p.count_size > 0) {
          bool ok = false;
          values = ReadPlyCount(in, p.count_size, format, &ok);
          if (!ok)
            Fail(path, where, "no list count (the file ends or is not a number there)", "a count");
          if (values > limits.max_face_vertices)
            Fail(path, where, "a list of " + std::to_string(values),
                 "at most " + CapText("SUPERZ_MAX_FACE_VERTICES", limits.max_face_vertices));
        }
        if (ascii) {
          for (std::uint64_t v = 0; v < values; ++v) in >> token;
        } else {
          in.ignore(std::streamsize(values * std::uint64_t(p.size)));
        }
        if (!in)
          Fail(path, where, "the end of the file",
               "all " + std::to_string(e.count) + " " + e.name + " items");
      }
    }
  }
}

}  // namespace

void CheckMeshFile(const std::filesystem::path& path, const std::string& ext,
                   const InputLimits& limits) {
  RequireRegularFile(path, "a mesh file");
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  std::ifstream in(path, std::ios::binary);
  if (error || !in) Fail(path, "file", "a file that cannot be opened", "a readable mesh file");
  if (ext == ".stl") CheckStl(path, in, size, limits);
  if (ext == ".off") CheckOff(path, in, size, limits);
  if (ext == ".obj") CheckObj(path, in, limits);
  if (ext == ".ply") CheckPly(path, in, size, limits);
}

}  // namespace superz
