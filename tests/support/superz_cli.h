#pragma once
// The superz program's command line run in the test's own process (app/cli.h), for the tests of
// the commands: its exit status; what it prints goes to this process's stdout and stderr.

#include <string>
#include <vector>

#include "app/cli.h"

namespace superz::testing {

inline int Superz(std::vector<std::string> args) {
  args.insert(args.begin(), "superz");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return RunCli(int(argv.size()), argv.data());
}

}  // namespace superz::testing
