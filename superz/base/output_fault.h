#pragma once
// A seam for fault tests: makes OutputFile (base/output_file.h) fail as a full or broken disk
// would, without LD_PRELOAD, so that every writer's failure path can be run on any machine.

#include <cerrno>
#include <cstdint>
#include <optional>
#include <string>

namespace superz {

struct OutputFault {
  enum class Step { kWrite, kSync, kRename };
  /** The final file's name (no folder) it strikes, e.g. "summary.json"; empty: every file. */
  std::string file_name;
  Step step = Step::kWrite;
  /** kWrite: this many bytes of the file reach it, then the write fails (a short write first,
   * as a disk that fills up mid-write does). */
  std::uint64_t at_byte = 0;
  int error = ENOSPC;  // the errno the failing call reports
};

/** Every OutputFile opened from now on whose name matches fails as described; nullopt ends it.
 * For tests only; thread-safe. */
void SetOutputFaultForTesting(std::optional<OutputFault> fault);

/** The fault that strikes a file of this name, if any (read once, when the file is opened). */
std::optional<OutputFault> OutputFaultFor(const std::string& file_name);

}  // namespace superz
