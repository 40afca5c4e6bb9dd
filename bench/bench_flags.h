#pragma once
// superz's own benchmark flags (--superz_NAME), taken out of argv before Google Benchmark parses
// the rest.

#include <benchmark/benchmark.h>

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

/** Takes --superz_smoke into *smoke and hands the rest to Google Benchmark; false for an argument
 * neither knows (reported). */
inline bool InitializeBenchmarks(int argc, char** argv, bool* smoke) {
  std::vector<char*> args = TakeSuperzFlags(argc, argv, {{"--superz_smoke", smoke}});
  int n = int(args.size());
  benchmark::Initialize(&n, args.data());
  return !benchmark::ReportUnrecognizedArguments(n, args.data());
}

}  // namespace superz
