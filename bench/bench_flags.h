#pragma once
// superz's own benchmark flags (--superz_NAME), taken out of argv before Google Benchmark parses
// the rest.

#include <cstring>
#include <initializer_list>
#include <utility>
#include <vector>

namespace superz {

/** Sets *flag for each of `flags` present; returns the other arguments, argv[0] first. */
inline std::vector<char*> TakeSuperzFlags(
    int argc, char** argv, std::initializer_list<std::pair<const char*, bool*>> flags) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    bool taken = false;
    for (const auto& [name, flag] : flags)
      if (std::strcmp(argv[i], name) == 0) *flag = taken = true;
    if (!taken) rest.push_back(argv[i]);
  }
  return rest;
}

}  // namespace superz
