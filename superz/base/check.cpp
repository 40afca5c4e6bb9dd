#include "superz/base/check.h"

#include <cstdio>
#include <cstdlib>

namespace superz {

void CheckFailed(const char* condition, const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "superz: internal check failed at %s:%d: %s %s\n", file, line, condition,
               message.c_str());
  std::abort();
}

}  // namespace superz
