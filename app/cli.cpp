#include "app/cli.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iterator>
#include <string>

#include "app/commands.h"
#include "superz/base/check.h"

namespace superz {
namespace {

constexpr const char* kDescription = "superz — haptic probe simulation on super-z depth buffers\n";
constexpr const char* kFooter =
    "superz COMMAND --help for each command's options and outputs; superz --version for the build.";

struct Command {
  const char* name;
  const char* summary;  // the line under "Commands:" in superz --help
  int (*run)(const Args&);
};
constexpr Command kCommands[] = {
    {"info", "FILE: a volume or mesh: dimensions, spacing, type, labels / faces, bounds",
     InfoCommand},
    {"render", "SCENE --out IMAGE: one frame (.png, .pfm, .exr); --deep, --stats, --reference",
     RenderCommand},
    {"run", "SCENE --out DIR: replay the scene's trajectory: frames, frame times, summary",
     RunCommand},
    {"record", "SCENE --out CSV: record a trajectory from the virtual device", RecordCommand},
    {"report", "SCENE --out DIR: error against run time sweeps", ReportCommand},
    {"bench", "SCENE: frame-time regression check against a baseline", BenchCommand},
    {"view", "SCENE: interactive window (--frames N --screenshot FILE for headless use)",
     ViewCommand},
    {"export", "SCENE --out DIR: the scene's volumes (NIfTI), probe (OBJ) and scene.json",
     ExportCommand},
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

int RunCli(int argc, char** argv) {
  CLI::App cli(kDescription, "superz");
  cli.footer(kFooter);
  cli.set_help_flag("-h,--help", "print this help and exit");
  cli.get_formatter()->label("Usage", "usage");
  cli.get_formatter()->label("SUBCOMMAND", "COMMAND [ARGS]");
  cli.get_formatter()->column_width(14);
  bool version = false;
  cli.add_flag("--version", version, "the release and how this binary was built");
  for (const Command& c : kCommands) {
    // The command parses what follows its name itself, --help included.
    CLI::App* command = cli.add_subcommand(c.name, c.summary)->prefix_command();
    command->set_help_flag();
    command->group("Commands");
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(cli.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ExtrasError&) {
    const std::string first = cli.remaining().front();
    std::fprintf(stderr, "superz: unknown %s '%s'\n", first[0] == '-' ? "option" : "command",
                 first.c_str());
    std::fputs(cli.help().c_str(), stderr);
    return 2;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "superz: %s\n%s", e.what(), cli.help().c_str());
    return 2;
  }
  if (version) {
    PrintVersion();
    return 0;
  }
  const std::vector<CLI::App*> chosen = cli.get_subcommands();
  if (chosen.empty()) {
    std::fputs(cli.help().c_str(), stderr);
    return 2;
  }
  // Each subcommand is one of kCommands.
  const std::string name = chosen[0]->get_name();
  const Command& command = *std::find_if(std::begin(kCommands), std::end(kCommands),
                                         [&](const Command& c) { return name == c.name; });
  try {
    return command.run(chosen[0]->remaining());
  } catch (const InputError& e) {
    std::fprintf(stderr, "superz %s: %s\n", name.c_str(), e.what());
    return 1;
  } catch (const NotCompiledError& e) {
    std::fprintf(stderr, "superz %s: %s\n", name.c_str(), e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "superz %s: error: %s\n", name.c_str(), e.what());
    return 1;
  }
}

}  // namespace superz
