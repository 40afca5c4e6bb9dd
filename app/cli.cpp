#include "app/cli.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "app/commands.h"
#include "superz/base/check.h"

namespace superz {
namespace {

constexpr const char* kUsage = R"(superz — haptic probe simulation on super-z depth buffers

usage: superz COMMAND [ARGS]   (superz COMMAND --help for each; superz --version)

  info FILE                 a volume or mesh: dimensions, spacing, type, labels / faces, bounds
  render SCENE --out IMAGE  one frame (.png, .pfm, .exr); --deep, --stats, --reference, --set
  run SCENE --out DIR       replay the scene's trajectory: frames, frame times, summary
  record SCENE --out CSV    record a trajectory from the virtual device
  report SCENE --out DIR    error against run time sweeps
  bench SCENE               frame-time regression check against a baseline
  view SCENE                interactive window (--frames N --screenshot FILE for headless use)
  export SCENE --out DIR    the scene's volumes (NIfTI), probe (OBJ) and scene.json for a peer
)";

struct Command {
  const char* name;
  int (*run)(const Args&);
};
constexpr Command kCommands[] = {
    {"info", InfoCommand},     {"render", RenderCommand}, {"run", RunCommand},
    {"record", RecordCommand}, {"report", ReportCommand}, {"bench", BenchCommand},
    {"view", ViewCommand},     {"export", ExportCommand},
};

// The release and how this binary was built: what a bug report needs.
void PrintVersion() {
  std::printf("superz %s\nbuilt with %s %s, %s build; geometry (OSMesa): %s; viewer (GLFW): %s\n",
              SUPERZ_VERSION,
#if defined(__clang__)
              "Clang",
#else
              "GCC",
#endif
              __VERSION__, SUPERZ_BUILD_TYPE,
#ifdef SUPERZ_HAS_OSMESA
              "yes",
#else
              "no",
#endif
#ifdef SUPERZ_HAS_VIEWER
              "yes"
#else
              "no"
#endif
  );
}

}  // namespace

bool WantsHelp(const Args& args, const char* usage) {
  for (const std::string& a : args)
    if (a == "--help" || a == "-h") {
      std::fputs(usage, stdout);
      return true;
    }
  return false;
}

int RunCli(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    PrintVersion();
    return 0;
  }
  const std::string name = argv[1];
  const Args args(argv + 2, argv + argc);
  for (const Command& c : kCommands) {
    if (name != c.name) continue;
    try {
      return c.run(args);
    } catch (const InputError& e) {
      std::fprintf(stderr, "superz %s: %s\n", c.name, e.what());
      return 1;
    } catch (const NotCompiledError& e) {
      std::fprintf(stderr, "superz %s: %s\n", c.name, e.what());
      return 3;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "superz %s: error: %s\n", c.name, e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "superz: unknown command '%s'\n%s", name.c_str(), kUsage);
  return 2;
}

}  // namespace superz
