#pragma once

namespace superz {

/** The `superz` command line (DESIGN.md §11). Returns the process exit status. */
int RunCli(int argc, char** argv);

}  // namespace superz
