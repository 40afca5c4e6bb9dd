// DESIGN.md §1's dependency rule, checked from the includes of every source file:
//   base ← geometry ← render ← sim ← app,   base ← devices ← sim;
// a library's internal/ headers are included by that library's own sources (and its tests and
// benchmarks) alone, and never by a public header; GLFW is the program's alone.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace superz {
namespace {

namespace fs = std::filesystem;

// What each library may include, itself included.
const std::map<std::string, std::set<std::string>>& Allowed() {
  static const std::map<std::string, std::set<std::string>> allowed = {
      {"base", {"base"}},
      {"geometry", {"base", "geometry"}},
      {"render", {"base", "geometry", "render"}},
      {"devices", {"base", "devices"}},
      {"sim", {"base", "geometry", "render", "devices", "sim"}},
      {"app", {"base", "geometry", "render", "devices", "sim", "app"}},
  };
  return allowed;
}

struct SourceFile {
  std::string path;  // relative to the repository root, '/' separated
  std::string text;
};

// "superz/render/internal/x.h" → {"render", true}; the program's "app/x.h" → {"app", false}.
struct Owner {
  std::string library;  // empty: not a library's file (tests, bench, examples)
  bool internal = false;
};

Owner OwnerOf(const std::string& path) {
  static const std::regex library(R"(^superz/(\w+)/(internal/)?[^/]+$)");
  static const std::regex program(R"(^app/[^/]+$)");
  std::smatch m;
  if (std::regex_match(path, m, library)) return {m[1].str(), m[2].matched};
  if (std::regex_match(path, program)) return {"app", false};
  return {};
}

bool IsHeader(const std::string& path) { return path.ends_with(".h"); }

// Every broken rule, one line each: "file:line: includes X (why)".
std::vector<std::string> Violations(const std::vector<SourceFile>& files) {
  static const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<std::string> violations;
  for (const SourceFile& file : files) {
    const Owner owner = OwnerOf(file.path);
    const std::string top = file.path.substr(0, file.path.find('/'));
    std::istringstream lines(file.text);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      const std::string target = m[1].str();
      const std::string where = file.path + ":" + std::to_string(number) + ": includes " + target;
      if (target.starts_with("GLFW/") && owner.library != "app") {
        violations.push_back(where + " (GLFW is the program's alone)");
        continue;
      }
      const Owner to = OwnerOf(target);
      if (to.library.empty()) continue;  // a system or third-party header, or a test's
      if (!owner.library.empty() && !Allowed().at(owner.library).contains(to.library))
        violations.push_back(where + " (" + owner.library + " may not depend on " + to.library +
                             ")");
      if (!to.internal) continue;
      // Tests and benchmarks of a library may look inside it; nobody else may.
      const bool own_library = owner.library == to.library;
      const bool own_tests = (top == "tests" || top == "bench") && !owner.internal;
      if (!own_library && !own_tests)
        violations.push_back(where + " (" + to.library + "'s internals are its own)");
      else if (own_library && !owner.internal && IsHeader(file.path))
        violations.push_back(where + " (a public header must not show internals)");
    }
  }
  return violations;
}

std::vector<SourceFile> SourceTree() {
  const fs::path root = SUPERZ_SOURCE_DIR;
  std::vector<SourceFile> files;
  for (const char* top : {"superz", "app", "tests", "bench", "examples"}) {
    if (!fs::exists(root / top)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const fs::path& p = entry.path();
      if (!entry.is_regular_file() || (p.extension() != ".h" && p.extension() != ".cpp")) continue;
      std::ifstream in(p);
      std::stringstream text;
      text << in.rdbuf();
      files.push_back({fs::relative(p, root).generic_string(), text.str()});
    }
  }
  return files;
}

TEST(IncludeRules, TheSourceTreeKeepsThem) {
  const std::vector<SourceFile> files = SourceTree();
  std::size_t libraries = 0;
  for (const SourceFile& f : files) libraries += !OwnerOf(f.path).library.empty();
  ASSERT_GT(libraries, 100u) << "the tree was not found under " << SUPERZ_SOURCE_DIR;
  for (const std::string& v : Violations(files)) ADD_FAILURE() << v;
}

TEST(IncludeRules, ALowerLayerIncludingAHigherOneIsCaught) {
  const std::vector<std::string> v = Violations({
      {"superz/render/compositor.cpp", "#include \"superz/sim/scene.h\"\n"},
      {"superz/devices/trajectory.cpp", "#include \"superz/geometry/volume.h\"\n"},
      {"superz/geometry/mesh.cpp", "  #  include <superz/render/camera.h>\n"},
      {"superz/sim/scene.cpp", "#include \"app/cli.h\"\n"},
  });
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0],
            "superz/render/compositor.cpp:1: includes superz/sim/scene.h (render may not depend on "
            "sim)");
  EXPECT_NE(v[1].find("devices may not depend on geometry"), std::string::npos);
  EXPECT_NE(v[2].find("geometry may not depend on render"), std::string::npos);
  EXPECT_NE(v[3].find("sim may not depend on app"), std::string::npos);
}

TEST(IncludeRules, InternalsStayInsideTheirLibrary) {
  const std::vector<std::string> v = Violations({
      // Allowed: the library's own sources, internal headers, its tests and benchmarks.
      {"superz/render/compositor.cpp", "#include \"superz/render/internal/lanes.h\"\n"},
      {"superz/render/internal/lanes.h", "#include \"superz/render/internal/maths.h\"\n"},
      {"tests/render/lanes_test.cpp", "#include \"superz/render/internal/lanes.h\"\n"},
      {"bench/lists_bench.cpp", "#include \"superz/render/internal/lanes.h\"\n"},
      // Refused: a public header showing them, another library, the program.
      {"superz/render/compositor.h", "\n#include \"superz/render/internal/lanes.h\"\n"},
      {"superz/sim/list_contact.cpp", "#include \"superz/render/internal/lanes.h\"\n"},
      {"app/report.cpp", "#include \"superz/render/internal/lanes.h\"\n"},
      {"examples/recomposite/main.cpp", "#include <superz/render/internal/lanes.h>\n"},
  });
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(
      v[0],
      "superz/render/compositor.h:2: includes superz/render/internal/lanes.h (a public header "
      "must not show internals)");
  EXPECT_NE(v[1].find("render's internals are its own"), std::string::npos);
  EXPECT_NE(v[2].find("render's internals are its own"), std::string::npos);
  EXPECT_NE(v[3].find("render's internals are its own"), std::string::npos);
}

TEST(IncludeRules, GlfwIsTheProgramsAlone) {
  const std::vector<std::string> v = Violations({
      {"app/viewer_glfw.cpp", "#include <GLFW/glfw3.h>\n"},
      {"superz/render/gl_context_osmesa.cpp", "#include <GLFW/glfw3.h>\n"},
  });
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("superz/render/gl_context_osmesa.cpp:1"), std::string::npos);
}

}  // namespace
}  // namespace superz
