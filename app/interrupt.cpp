#include "app/interrupt.h"

#include "superz/base/check.h"

namespace superz {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void RecordSignal(int signal) { g_signal = signal; }

void Install(int signal, struct sigaction* previous) {
  struct sigaction action = {};
  action.sa_handler = RecordSignal;
  sigemptyset(&action.sa_mask);
  // Once: a second Ctrl-C finds the default action and ends the process, for a user who will
  // not wait for the frame to finish.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  SUPERZ_CHECK(::sigaction(signal, &action, previous) == 0, "sigaction failed");
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_signal = 0;
  Install(SIGINT, &previous_int_);
  Install(SIGTERM, &previous_term_);
}

InterruptGuard::~InterruptGuard() {
  ::sigaction(SIGINT, &previous_int_, nullptr);
  ::sigaction(SIGTERM, &previous_term_, nullptr);
}

const volatile std::sig_atomic_t* InterruptGuard::flag() const { return &g_signal; }

const char* SignalName(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

}  // namespace superz
