#include "sim/cli.h"

#include <cstdio>

namespace superz {

int RunCli(int argc, char** argv) {
  std::fprintf(stderr, "superz: no command yet\n");
  return 2;
}

}  // namespace superz
