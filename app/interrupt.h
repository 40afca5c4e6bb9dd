#pragma once
// SIGINT and SIGTERM during a long command (issue 16): the first one sets a flag that the loop
// checks between frames, so the command finishes the frame in progress, writes what it has
// (marked incomplete) and exits 128 + the signal (130, 143). A second one ends the process at
// once, as if nothing were installed.

#include <csignal>

namespace superz {

/** While alive, SIGINT and SIGTERM set flag() instead of ending the process; the previous
 * handlers come back when it goes. One at a time (the flag is the process's). */
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  /** Non-zero once a signal came: its number. */
  const volatile std::sig_atomic_t* flag() const;
  int signal() const { return int(*flag()); }
  /** The exit status a command stopped by signal() returns: 128 + its number. */
  int exit_status() const { return 128 + signal(); }

 private:
  struct sigaction previous_int_, previous_term_;
};

/** "SIGINT", "SIGTERM", else "a signal". */
const char* SignalName(int signal);

}  // namespace superz
