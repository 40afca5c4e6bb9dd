#pragma once
// The `superz` subcommands (DESIGN.md §11). Each takes the arguments after its name, declares and
// parses its own options (app/command_options.h: --help, usage errors with exit status 2), and
// returns the exit status; bad input throws InputError.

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

}  // namespace superz
