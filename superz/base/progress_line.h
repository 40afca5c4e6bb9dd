#pragma once
// Progress of a long task (a cast, a surface extraction, a run, a report) for the person waiting
// on it. On a terminal it is one line that redraws itself:
//
//   casting   [##########..........]  52%  310 rows/s  ETA 1.2 s  bone
//
// and is left showing the task's time when it ends; elsewhere (a log, a pipe, CI) plain lines,
// one per tenth done. A task that ends within its first second prints nothing, so quick commands
// and tests stay quiet. Where it goes is the process's choice (SetProgressOutput); a library that
// reports progress never decides it.

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <string_view>

namespace superz {

/** Where ProgressLine writes and how: `file` null is silence; `terminal` redraws one line (else
 * plain lines). */
struct ProgressOutput {
  std::FILE* file = nullptr;
  bool terminal = false;
  int width = 80;  // columns of the terminal line
};

/** The process's progress output: stderr at first, a terminal when stderr is one. */
ProgressOutput CurrentProgressOutput();
/** Replaces it (e.g. silence: {}); returns the previous one. */
ProgressOutput SetProgressOutput(const ProgressOutput& output);

class ProgressLine {
 public:
  using Clock = std::function<double()>;  // seconds, monotonic

  /** A task named `what` ("casting") of `total` `unit`s ("rows"), to CurrentProgressOutput(). */
  ProgressLine(std::string what, double total, std::string unit);
  /** The same to `output`, timed by `clock` (a steady clock when empty), shown once it has run
   * `delay_s`, redrawn at most every `redraw_s` on a terminal. */
  ProgressLine(std::string what, double total, std::string unit, ProgressOutput output,
               Clock clock = {}, double delay_s = 1.0, double redraw_s = 0.1);
  /** Finish() unless it was called. */
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /** `done` of the total so far (clamped to [0, total]); `detail` says what is in hand ("t = 0.5,
   * exact"). Cheap between redraws: call it as often as convenient. */
  void Update(double done, std::string_view detail = {});
  /** Ends the task: once shown, the line's last state says its time ("casting 100% in 3.2 s,
   * 310 rows/s"). Nothing when it never showed. */
  void Finish();
  /** Ends the task short of its total: once shown, "run  42% stopped after 3.1 s: SIGINT". */
  void Stop(std::string_view why);

  double seconds() const;  // since the task began
  bool shown() const { return shown_; }

 private:
  void Draw(double done, std::string_view detail, bool final);
  void End(double done, std::string_view why);

  std::string what_, unit_;
  double total_;
  ProgressOutput out_;
  Clock clock_;
  double delay_s_, redraw_s_;
  double start_ = 0, last_draw_ = -1e300;
  int last_tenth_ = -1;
  double done_ = 0;
  bool shown_ = false, finished_ = false;
};

}  // namespace superz
