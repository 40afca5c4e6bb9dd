#pragma once
// The warn-once-and-count channel (MuJoCo's mju_warning counters): library code reports a
// warning under a key naming its kind; the first report of a key is delivered to the sink, later
// ones are only counted, and the counts are there for a run's summary. Thread-safe. Library code
// writes warnings nowhere else.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace superz {

/** What the sink receives: the key and the message of a key's first report. */
using WarningSink = std::function<void(std::string_view key, std::string_view message)>;

/** Reports a warning. The first report of `key` (since the process started, or the last
 * ResetWarnings) goes to the sink; every report counts. Returns whether it was delivered. */
bool Warn(std::string_view key, std::string_view message);

/** Sets where first reports go and returns the sink it replaces; an empty sink restores the
 * default, which writes "superz: warning: MESSAGE\n" to stderr. The sink is called outside the
 * channel's lock, so it may itself report. */
WarningSink SetWarningSink(WarningSink sink);

struct WarningCount {
  std::string key;
  std::string first_message;  // the message delivered
  long count = 0;             // reports of this key, the delivered one included
};

/** Every key reported so far, in order of first report. */
std::vector<WarningCount> WarningCounts();
/** Reports of `key` so far; 0 if none. */
long WarningCountOf(std::string_view key);
/** Forgets every key and count (a new run, or a test). */
void ResetWarnings();

/** Sets a sink for its lifetime and restores the one before (tests, a run's capture). */
class ScopedWarningSink {
 public:
  explicit ScopedWarningSink(WarningSink sink) : previous_(SetWarningSink(std::move(sink))) {}
  ~ScopedWarningSink() { SetWarningSink(std::move(previous_)); }
  ScopedWarningSink(const ScopedWarningSink&) = delete;
  ScopedWarningSink& operator=(const ScopedWarningSink&) = delete;

 private:
  WarningSink previous_;
};

}  // namespace superz
