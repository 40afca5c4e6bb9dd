#include "superz/geometry/mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "superz/base/check.h"
#include "tests/support/bounded_run.h"
#include "tests/support/temp_dir.h"

namespace superz {
namespace {

using superz::testing::RunBounded;
using superz::testing::TempDir;
using superz::testing::WriteBytes;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/** Volume enclosed, by the divergence theorem: positive when triangles face outward. */
double SignedVolume(const Mesh& mesh) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles()) {
    const Eigen::Vector3d a = mesh.positions()[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.positions()[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions()[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

Mesh Tetrahedron() {
  return Mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
              {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

TEST(Mesh, ComputesUnitNormalsAndBounds) {
  const Mesh tet = Tetrahedron();
  ASSERT_EQ(tet.normals().size(), 4u);
  for (const Eigen::Vector3f& n : tet.normals()) EXPECT_NEAR(n.norm(), 1.0f, 1e-6f);
  // The corner at the origin sees three faces with normals -x, -y, -z.
  EXPECT_TRUE(tet.normals()[0].isApprox(-Eigen::Vector3f::Ones().normalized(), 1e-5f));
  EXPECT_TRUE(tet.Bounds().min().isApprox(Eigen::Vector3f::Zero()));
  EXPECT_TRUE(tet.Bounds().max().isApprox(Eigen::Vector3f::Ones()));
  EXPECT_NEAR(SignedVolume(tet), 1.0 / 6.0, 1e-9);
}

TEST(AnalyseTopology, ClosedOpenAndNonManifold) {
  const MeshTopology tet = AnalyseTopology(Tetrahedron());
  EXPECT_TRUE(tet.closed);
  EXPECT_TRUE(tet.manifold);
  EXPECT_EQ(tet.boundary_edges, 0);

  const MeshTopology one = AnalyseTopology(Mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}));
  EXPECT_FALSE(one.closed);
  EXPECT_TRUE(one.manifold);
  EXPECT_EQ(one.boundary_edges, 3);

  // Three triangles on one edge.
  const MeshTopology fin = AnalyseTopology(Mesh(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
  EXPECT_FALSE(fin.manifold);
  EXPECT_EQ(fin.non_manifold_edges, 1);

  // Two triangles touching at one vertex (a bow tie).
  const MeshTopology bowtie = AnalyseTopology(
      Mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}}, {{0, 1, 2}, {0, 3, 4}}));
  EXPECT_FALSE(bowtie.manifold);
  EXPECT_EQ(bowtie.non_manifold_vertices, 1);
  EXPECT_EQ(bowtie.non_manifold_edges, 0);

  // One face of the tetrahedron flipped: its three edges disagree in orientation.
  const MeshTopology flipped = AnalyseTopology(Mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                                    {{0, 1, 2}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}));
  EXPECT_FALSE(flipped.manifold);
  EXPECT_EQ(flipped.non_manifold_edges, 3);
}

TEST(MakeProbeMesh, PaperTriangleCountClosedAndOutward) {
  const ProbeShape shape;
  const Mesh probe = MakeProbeMesh(shape);
  EXPECT_NEAR(double(probe.num_triangles()), 1160.0, 20.0);
  const MeshTopology topology = AnalyseTopology(probe);
  EXPECT_TRUE(topology.closed);
  EXPECT_TRUE(topology.manifold);
  // Tip centre at the origin, pole at -r, shaft along +z.
  const Eigen::AlignedBox3f box = probe.Bounds();
  EXPECT_NEAR(box.min().z(), -shape.radius, 1e-5);
  EXPECT_NEAR(box.max().z(), shape.length, 1e-5);
  EXPECT_NEAR(box.max().x(), shape.radius, 1e-5);
  // Enclosed volume close to the smooth shape's (the polygon loses about 1 % at 24 segments).
  const double r = shape.radius, exact = M_PI * r * r * shape.length + 2.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(SignedVolume(probe) / exact, 1.0, 0.03);
  EXPECT_LT(SignedVolume(probe), exact);
  // Normals point away from the axis on the shaft and away from the tip centre on the tip.
  for (std::size_t v = 0; v < probe.num_vertices(); ++v) {
    const Eigen::Vector3f& p = probe.positions()[v];
    const Eigen::Vector3f out = p.z() < 0.0f ? p : Eigen::Vector3f(p.x(), p.y(), 0.0f);
    if (out.norm() < 1e-3f) continue;  // the pole and the cap centre
    EXPECT_GT(probe.normals()[v].dot(out.normalized()), 0.5f) << v;
  }
  // The count follows the shape: 2 * segments * (tip_rings + shaft_rings).
  ProbeShape coarse;
  coarse.segments = 8;
  coarse.tip_rings = 2;
  coarse.shaft_rings = 3;
  EXPECT_EQ(MakeProbeMesh(coarse).num_triangles(), 2u * 8 * 5);
  coarse.segments = 2;
  EXPECT_THAT([&] { MakeProbeMesh(coarse); },
              ThrowsMessage<InputError>(HasSubstr("probe shape: found radius 1.5 mm")));
}

TEST(MakeSphereMesh, AboutTheTargetClosedWithRadialNormals) {
  const Mesh sphere = MakeSphereMesh(10.0);
  EXPECT_NEAR(double(sphere.num_triangles()), 1200.0, 24.0);
  const MeshTopology topology = AnalyseTopology(sphere);
  EXPECT_TRUE(topology.closed);
  EXPECT_TRUE(topology.manifold);
  for (std::size_t v = 0; v < sphere.num_vertices(); ++v) {
    EXPECT_NEAR(sphere.positions()[v].norm(), 10.0f, 1e-4f);
    EXPECT_GT(sphere.normals()[v].dot(sphere.positions()[v].normalized()), 0.99f);
  }
  EXPECT_NEAR(SignedVolume(sphere) / (4.0 / 3.0 * M_PI * 1000.0), 1.0, 0.02);
  for (int target : {80, 500, 5000}) {
    const Mesh other = MakeSphereMesh(1.0, target);
    EXPECT_NEAR(double(other.num_triangles()), target, 0.1 * target) << target;
    EXPECT_TRUE(AnalyseTopology(other).closed);
  }
  EXPECT_THAT([] { MakeSphereMesh(-1.0); },
              ThrowsMessage<InputError>(HasSubstr("sphere mesh: found radius -1 mm")));
}

const char* kTetraObj =
    "# tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

void ExpectTetrahedron(const Mesh& mesh, const std::string& what) {
  EXPECT_EQ(mesh.num_triangles(), 4u) << what;
  EXPECT_EQ(mesh.num_vertices(), 4u) << what;
  EXPECT_TRUE(AnalyseTopology(mesh).closed) << what;
  EXPECT_NEAR(SignedVolume(mesh), 1.0 / 6.0, 1e-6) << what;
  EXPECT_TRUE(mesh.Bounds().max().isApprox(Eigen::Vector3f::Ones())) << what;
}

std::string BinaryStl(const Mesh& mesh) {
  std::string out(80, ' ');
  const std::uint32_t n = std::uint32_t(mesh.num_triangles());
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const Eigen::Vector3i& t : mesh.triangles()) {
    float values[12] = {0, 0, 0};
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) values[3 + 3 * c + a] = mesh.positions()[t[c]][a];
    out.append(reinterpret_cast<const char*>(values), sizeof(values));
    out.append(2, '\0');
  }
  return out;
}

TEST(LoadMesh, ReadsEachFormat) {
  TempDir dir;
  WriteBytes(dir / "t.obj", kTetraObj);
  ExpectTetrahedron(LoadMesh(dir / "t.obj"), "obj");
  WriteBytes(dir / "t.off",
             "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"
             "3 1 2 3\n");
  ExpectTetrahedron(LoadMesh(dir / "t.off"), "off");
  WriteBytes(dir / "t.ply",
             "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
             "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
             "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  ExpectTetrahedron(LoadMesh(dir / "t.ply"), "ply");
  std::string stl = "solid t\n";
  const Mesh tet = Tetrahedron();
  for (const Eigen::Vector3i& t : tet.triangles()) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3f& p = tet.positions()[t[c]];
      stl += "vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
             std::to_string(p.z()) + "\n";
    }
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid t\n";
  WriteBytes(dir / "t.stl", stl);
  ExpectTetrahedron(LoadMesh(dir / "t.stl"), "ascii stl");
  WriteBytes(dir / "b.stl", BinaryStl(tet));
  ExpectTetrahedron(LoadMesh(dir / "b.stl"), "binary stl");
  // Polygons are triangulated: a cube of quads has 12 triangles.
  WriteBytes(dir / "cube.off",
             "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
             "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n");
  const Mesh cube = LoadMesh(dir / "cube.off");
  EXPECT_EQ(cube.num_triangles(), 12u);
  EXPECT_TRUE(AnalyseTopology(cube).closed);
  EXPECT_NEAR(SignedVolume(cube), 1.0, 1e-6);
}

TEST(LoadMesh, RejectsBadFiles) {
  TempDir dir;
  EXPECT_THAT([&] { LoadMesh(dir / "none.obj"); },
              ThrowsMessage<InputError>(HasSubstr("none.obj: file: found no such file")));
  WriteBytes(dir / "t.xyz", kTetraObj);
  EXPECT_THAT([&] { LoadMesh(dir / "t.xyz"); },
              ThrowsMessage<InputError>(
                  HasSubstr("t.xyz: extension: found '.xyz', expected .obj, .off, .stl or .ply")));
  WriteBytes(dir / "empty.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_THAT([&] { LoadMesh(dir / "empty.obj"); },
              ThrowsMessage<InputError>(
                  HasSubstr("empty.obj: faces: found 0, expected at least one triangle")));
  WriteBytes(dir / "bad.off", "OFF\nthis is not a mesh\n");
  EXPECT_THAT([&] { LoadMesh(dir / "bad.off"); },
              ThrowsMessage<InputError>(
                  HasSubstr("bad.off: vertex count: found 'this', expected a count")));
  // Broken headers: OpenMesh would trust their counts and reserve gigabytes.
  WriteBytes(dir / "bad.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\n");
  EXPECT_THAT([&] { LoadMesh(dir / "bad.ply"); },
              ThrowsMessage<InputError>(
                  HasSubstr("bad.ply: header: found no end_header line, expected a PLY header")));
  WriteBytes(dir / "huge.ply",
             "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nend_header\n");
  EXPECT_THAT([&] { LoadMesh(dir / "huge.ply"); },
              ThrowsMessage<InputError>(
                  HasSubstr("huge.ply: line 3: element vertex: found 4000000000, expected at most "
                            "SUPERZ_MAX_MESH_VERTICES = 50000000")));
  WriteBytes(dir / "long.ply",
             "ply\nformat ascii 1.0\nelement vertex 40000000\nproperty float x\nend_header\n");
  EXPECT_THAT([&] { LoadMesh(dir / "long.ply"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "long.ply: line 3: element vertex: found 40000000, expected at most 73 (the "
                  "file is too short for more)")));
  WriteBytes(dir / "huge.off", "OFF\n900000000 900000000 0\n0 0 0\n");
  EXPECT_THAT([&] { LoadMesh(dir / "huge.off"); },
              ThrowsMessage<InputError>(HasSubstr("huge.off: vertex count: found 900000000")));
  std::string stl = BinaryStl(Tetrahedron());
  stl.resize(stl.size() - 20);
  WriteBytes(dir / "cut.stl", stl);
  EXPECT_THAT(
      [&] { LoadMesh(dir / "cut.stl"); },
      ThrowsMessage<InputError>(HasSubstr(
          "cut.stl: triangle count: found 4, expected a binary STL of 84 + 50 * count bytes")));
  // Three faces on one edge: OpenMesh would split the third off silently.
  WriteBytes(dir / "fin.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  EXPECT_THAT([&] { LoadMesh(dir / "fin.obj"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "fin.obj: faces: found 1 complex face(s) (an edge with more than two faces")));
  WriteBytes(dir / "index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 99\n");
  EXPECT_THAT([&] { LoadMesh(dir / "index.obj"); },
              ThrowsMessage<InputError>(
                  HasSubstr("index.obj: faces: found 1 face(s) with vertex indices out of range")));
  // Two triangles sharing only a vertex.
  WriteBytes(dir / "bowtie.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n");
  EXPECT_THAT([&] { LoadMesh(dir / "bowtie.obj"); },
              ThrowsMessage<InputError>(
                  HasSubstr("bowtie.obj: topology: found 0 non-manifold edge(s) and 1 non-manifold "
                            "vertex(es), expected a manifold mesh")));
}

TEST(SaveMesh, ObjReadsBackTheSameFloatsAndTriangles) {
  TempDir dir;
  const Mesh probe = MakeProbeMesh();
  SaveMesh(dir / "probe.obj", probe);
  const Mesh back = LoadMesh(dir / "probe.obj");
  ASSERT_EQ(back.num_vertices(), probe.num_vertices());
  ASSERT_EQ(back.num_triangles(), probe.num_triangles());
  for (std::size_t i = 0; i < probe.num_vertices(); ++i)
    EXPECT_EQ(back.positions()[i], probe.positions()[i]) << "vertex " << i;
  for (std::size_t i = 0; i < probe.num_triangles(); ++i)
    EXPECT_EQ(back.triangles()[i], probe.triangles()[i]) << "triangle " << i;
}

TEST(SaveMesh, RejectsOtherExtensionsAndMissingFolders) {
  TempDir dir;
  EXPECT_THAT(
      [&] { SaveMesh(dir / "probe.ply", MakeProbeMesh()); },
      ThrowsMessage<InputError>(HasSubstr("probe.ply: extension: found '.ply', expected .obj")));
  EXPECT_THAT(
      [&] { SaveMesh(dir / "no" / "probe.obj", MakeProbeMesh()); },
      ThrowsMessage<InputError>(HasSubstr("no/probe.obj: cannot create a file in the folder '" +
                                          (dir / "no").string() + "': No such file or directory")));
}

constexpr const char* kPlyVertices =
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
constexpr const char* kPlyBody = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

/** The message of loading `path` in a child that may run 10 s; a crash or hang fails. */
std::string LoadError(const std::filesystem::path& path, const InputLimits& limits = {}) {
  const auto result = RunBounded([&] { LoadMesh(path, limits); }, 10.0, 1u << 30);
  EXPECT_TRUE(result.finished) << path << " still loading after 10 s";
  EXPECT_TRUE(result.threw) << path << ": " << result.message;
  return result.message;
}

TEST(LoadMesh, PlyHeadersAreCheckedBeforeOpenMesh) {
  TempDir dir;
  const std::string start = "ply\nformat ascii 1.0\n";
  WriteBytes(dir / "ok.ply", start + kPlyVertices +
                                 "element face 4\nproperty list uchar int vertex_indices\n"
                                 "end_header\n" +
                                 kPlyBody);
  ExpectTetrahedron(LoadMesh(dir / "ok.ply"), "the same header, well formed");
  struct Case {
    const char* name;
    std::string text;
    const char* message;
  };
  const Case cases[] = {
      // OpenMesh: a segmentation fault.
      {"first.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 3\nend_header\n",
       "first.ply: line 3: found 'property float x' before any element, expected an element "
       "line first"},
      // OpenMesh: loops forever.
      {"nan.ply", "ply\nformat ascii nan\n" + std::string(kPlyVertices) + "end_header\n",
       "nan.ply: line 2: found 'format ascii nan', expected format "
       "ascii|binary_little_endian|binary_big_endian 1.0"},
      {"x.ply", "ply\nformat ascii x\n" + std::string(kPlyVertices) + "end_header\n",
       "x.ply: line 2: found 'format ascii x', expected format"},
      {"list.ply",
       start + kPlyVertices + "element face 4\nproperty list uchar\nend_header\n" + kPlyBody,
       "list.ply: line 8: found 'property list uchar', expected property TYPE NAME or property "
       "list COUNT_TYPE ITEM_TYPE NAME"},
      {"type.ply", start + "element vertex 4\nproperty quux x\nend_header\n",
       "type.ply: line 4: found 'property quux x', expected property TYPE NAME"},
      {"word.ply", start + "elephant vertex 4\nend_header\n",
       "word.ply: line 3: found 'elephant vertex 4', expected format, element, property"},
      // OpenMesh: 14 s and 2 GB before std::bad_alloc.
      {"count.ply",
       start + kPlyVertices + "element face 1\nproperty list int int vertex_indices\n" +
           "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2147483647 0 1 2\n",
       "count.ply: element face 0: found a list of 2147483647, expected at most "
       "SUPERZ_MAX_FACE_VERTICES = 1024"},
      {"cut.ply",
       start + kPlyVertices + "element face 4\nproperty list uchar int vertex_indices\n" +
           "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n",
       "cut.ply: element face 1: found no list count (the file ends or is not a number there)"},
  };
  for (const Case& c : cases) {
    WriteBytes(dir / c.name, c.text);
    EXPECT_THAT(LoadError(dir / c.name), HasSubstr(c.message));
  }
}

TEST(LoadMesh, BinaryPlyListCountsAreChecked) {
  TempDir dir;
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
  ply.append(36, '\0');
  const std::int32_t count = 2147483647;
  ply.append(reinterpret_cast<const char*>(&count), 4);
  WriteBytes(dir / "b.ply", ply);
  EXPECT_THAT(LoadError(dir / "b.ply"),
              HasSubstr("b.ply: element face 0: found a list of 2147483647, expected at most "
                        "SUPERZ_MAX_FACE_VERTICES = 1024"));
}

TEST(LoadMesh, CountsAreCheckedAgainstTheCaps) {
  TempDir dir;
  // OpenMesh: 14 s and 2 GB before std::bad_alloc.
  WriteBytes(dir / "face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n");
  EXPECT_THAT(LoadError(dir / "face.off"),
              HasSubstr("face.off: line 6: face vertex count: found 1000000000, expected at most "
                        "SUPERZ_MAX_FACE_VERTICES = 1024"));
  InputLimits small;
  small.max_mesh_vertices = 3;
  small.max_mesh_faces = 3;
  small.max_face_vertices = 3;
  WriteBytes(dir / "t.off",
             "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  EXPECT_THAT(LoadError(dir / "t.off", small),
              HasSubstr("t.off: vertex count: found 4, expected at most "
                        "SUPERZ_MAX_MESH_VERTICES = 3"));
  WriteBytes(dir / "t.obj", kTetraObj);
  EXPECT_THAT(LoadError(dir / "t.obj", small),
              HasSubstr("more than 3 vertices, expected at most SUPERZ_MAX_MESH_VERTICES = 3"));
  WriteBytes(dir / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  small.max_mesh_vertices = 10;
  EXPECT_THAT(LoadError(dir / "quad.obj", small),
              HasSubstr("quad.obj: line 5: found a face of 4 vertices, expected at most "
                        "SUPERZ_MAX_FACE_VERTICES = 3"));
}

TEST(LoadMesh, AsciiStlNonFiniteVerticesNameTheLine) {
  TempDir dir;
  for (const char* bad : {"nan", "inf", "-inf", "1e999", "abc"}) {
    WriteBytes(dir / "s.stl", std::string("solid t\nfacet normal 0 0 1\nouter loop\nvertex ") +
                                  bad +
                                  " 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
                                  "endsolid t\n");
    EXPECT_THAT(
        [&] { LoadMesh(dir / "s.stl"); },
        ThrowsMessage<InputError>(HasSubstr(std::string("s.stl: line 4: found 'vertex ") + bad +
                                            " 0 0', expected vertex X Y Z with three "
                                            "finite numbers")))
        << bad;
  }
}

TEST(LoadMesh, FifosAreRefusedAtOnce) {
  TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "p.ply").c_str(), 0600), 0);
  EXPECT_THAT(LoadError(dir / "p.ply"),
              HasSubstr("p.ply: file: found a FIFO (named pipe), expected a mesh file"));
  // OpenMesh opens an OBJ's material library itself.
  ASSERT_EQ(::mkfifo((dir / "m.mtl").c_str(), 0600), 0);
  WriteBytes(dir / "m.obj", std::string("mtllib m.mtl\n") + kTetraObj);
  EXPECT_THAT(LoadError(dir / "m.obj"), HasSubstr("m.obj: line 1: mtllib: found 'm.mtl' ("));
  EXPECT_THAT(LoadError(dir / "m.obj"), HasSubstr("found a FIFO (named pipe)"));
}

// Inputs the fuzzers found (fuzz/obj_mesh_fuzz, fuzz/off_mesh_fuzz), replayed from tests/data/fuzz.
const std::filesystem::path kFuzzFindings =
    std::filesystem::path(SUPERZ_SOURCE_DIR) / "tests/data/fuzz";

TEST(LoadMesh, AnObjFaceCornerWithoutItsVertexIsAnErrorNotOpenMeshsAssertion) {
  // "f /12/1 3/1/1 4/1/1": OpenMesh's OBJ reader asserted !vhandles.empty() and aborted.
  EXPECT_THAT(LoadError(kFuzzFindings / "obj_face_corner_without_vertex.obj"),
              HasSubstr("line 13: found a face corner '3/7+1', expected V, V/T, V/T/N or V//N"));
  TempDir dir;
  WriteBytes(dir / "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf /1 2 3\n");
  EXPECT_THAT(LoadError(dir / "m.obj"), HasSubstr("line 4: found a face corner '/1'"));
  WriteBytes(dir / "ok.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\n"
             "f 1//1 3//1 2//1\nf 1/1 2/1 4/1\nf -4/1/1 -1/1/1 -2/1/1\nf 2 3 4\n");
  EXPECT_EQ(LoadMesh(dir / "ok.obj").num_triangles(), 4u);
}

TEST(LoadMesh, AnOffKeywordThatOnlyHoldsOffAndBinaryIsRefused) {
  // "OFF-100000000BINARY": superz took it for binary and left the counts to OpenMesh, which read
  // it as ASCII and reserved 4.7 GB for them.
  const std::string message = LoadError(kFuzzFindings / "off_keyword_holding_binary.off");
  // (A NUL byte follows in the file, and what() ends the message there.)
  EXPECT_THAT(message, HasSubstr("header: found 'OFF-100000000BINARY"));
  TempDir dir;
  // The variants with more columns are refused: OpenMesh reads their columns by the keyword's
  // letters (the fuzzer's NOFF of three numbers a vertex shifted the stream into 512 MB).
  for (const char* keyword : {"COFF", "NOFF", "STCN4nOFF"}) {
    WriteBytes(dir / "k.off", std::string(keyword) + "\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    EXPECT_THAT(LoadError(dir / "k.off"),
                HasSubstr(std::string("header: found '") + keyword + "', expected plain OFF"))
        << keyword;
  }
}

TEST(LoadMesh, AnOffLineShortOfItsNumbersIsRefusedBeforeOpenMeshShiftsTheCounts) {
  // A vertex line "1  0" of two numbers: OpenMesh, reading one stream of numbers, took a later
  // coordinate (-13) for a face's vertex count and reserved 800 MB of handles.
  EXPECT_THAT(LoadError(kFuzzFindings / "off_vertex_short_of_coordinates.off"),
              HasSubstr("off_vertex_short_of_coordinates.off: line 4: found 2 numbers in a vertex, "
                        "expected X Y Z"));
  TempDir dir;
  const std::string vertices = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  WriteBytes(dir / "few.off", vertices + "3 0 1\n");
  EXPECT_THAT(LoadError(dir / "few.off"),
              HasSubstr("line 6: found 2 vertex indices, expected 3 as the face's count says"));
  WriteBytes(dir / "far.off", vertices + "3 0 1 3\n");
  EXPECT_THAT(LoadError(dir / "far.off"),
              HasSubstr("line 6: found vertex index '3', expected an integer in [0, 3)"));
  WriteBytes(dir / "neg.off", vertices + "-13 0 1 2\n");
  EXPECT_THAT(LoadError(dir / "neg.off"), HasSubstr("line 6: face vertex count: found '-13'"));
  WriteBytes(dir / "tail.off", vertices + "3 0 1 2 -1\n");  // the fuzzer's: -1 after a face
  EXPECT_THAT(LoadError(dir / "tail.off"),
              HasSubstr("line 6: found '-1' after a face's indices, expected a colour"));
  WriteBytes(dir / "ok.off", vertices + "3 0 1 2 0.5 0.5 0.5\n");  // a face colour after it
  EXPECT_EQ(LoadMesh(dir / "ok.off").num_triangles(), 1u);
}

TEST(LoadMesh, AnOffEdgeCountIsThereAndWithinTheFacesCorners) {
  // "OFF 0 0" then "101000000000...": OpenMesh skips what follows the keyword, read the next
  // line's number as a count and reserved 17 GB.
  EXPECT_THAT(LoadError(kFuzzFindings / "off_edge_count_on_the_next_line.off"),
              HasSubstr("header: found 'OFF 0 0', expected the keyword alone on its line, the "
                        "counts on the next"));
  TempDir binary_dir;
  WriteBytes(binary_dir / "b.off", std::string("OFF BINARY\n\0\0\0\3\0\0\0\1\0\0\0\0", 23));
  EXPECT_THAT(LoadError(binary_dir / "b.off"),
              HasSubstr("header: found 'OFF BINARY', expected ASCII OFF (binary OFF states no "
                        "byte order"));
  EXPECT_THAT(LoadError(kFuzzFindings / "off_counts_beside_the_keyword.off"),
              HasSubstr("expected the keyword alone on its line"));
  TempDir dir;
  WriteBytes(dir / "two.off", "OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(LoadError(dir / "two.off"),
              HasSubstr("header: found '3 1', expected vertex, face and edge counts"));
  WriteBytes(dir / "e.off", "OFF\n3 1 9\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(LoadError(dir / "e.off"),
              HasSubstr("e.off: edge count: found 9, expected at most the faces' 3 corners"));
  WriteBytes(dir / "e.off", "OFF\n3 1 3\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(LoadMesh(dir / "e.off").num_triangles(), 1u);
}

}  // namespace
}  // namespace superz
