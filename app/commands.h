#pragma once
// The `superz` subcommands (DESIGN.md §11). Each takes the arguments after its name, prints its
// own --help, and returns the exit status; bad input throws InputError.

#include <string>
#include <vector>

namespace superz {

using Args = std::vector<std::string>;

int InfoCommand(const Args& args);
int RenderCommand(const Args& args);
int RunCommand(const Args& args);
int RecordCommand(const Args& args);
int ReportCommand(const Args& args);
int BenchCommand(const Args& args);
int ViewCommand(const Args& args);
int ExportCommand(const Args& args);

/** True when args ask for help; prints `usage` to stdout then. */
bool WantsHelp(const Args& args, const char* usage);

}  // namespace superz
