#pragma once
// What every fuzz target shares: superz's readers take paths, so each input is written to a file
// in this process's scratch folder under /dev/shm and the real public reader is called on it.
// InputError is the expected outcome of a bad input; any other exception escapes the target,
// ends in std::terminate and is reported by libFuzzer as a crash, as are sanitizer reports.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

#include "superz/base/check.h"

namespace superz::fuzz {

/** /dev/shm/superz-fuzz-PID (or the temp folder where /dev/shm is missing), created on first use,
 * removed at exit. */
const std::filesystem::path& ScratchFolder();

/** Writes `bytes` to ScratchFolder()/name, replacing what was there; returns the path. */
std::filesystem::path WriteScratchFile(const std::string& name, std::string_view bytes);

/** `bytes` as one gzip member (what gzip(1) writes), so that a target can feed a reader's gzip
 * path with content the fuzzer shapes. */
std::string Gzip(std::string_view bytes);

/** Fuzz inputs that feed two files (a detached NRRD header and its data, a raw file and its
 * sidecar) hold both, the first before this line, the second after it. */
inline constexpr std::string_view kNextFileMarker = "\n--superz-fuzz-next-file--\n";
/** The parts before and after the first kNextFileMarker (the second empty without one). */
std::pair<std::string_view, std::string_view> SplitAtNextFile(std::string_view bytes);

/** Lowers superz's input caps (through their environment variables, before the first read) so
 * that what a cap allows stays far below libFuzzer's -malloc_limit_mb: an allocation above it
 * is then one no cap stopped. */
void LowerInputCaps();

/** Calls `read`; an InputError is swallowed, anything else escapes. */
template <class Read>
void ReadExpectingInputErrors(Read&& read) {
  try {
    std::forward<Read>(read)();
  } catch (const InputError&) {
  }
}

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace superz::fuzz
