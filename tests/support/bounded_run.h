#pragma once
// Runs a piece of a test in a forked child with a time limit and, optionally, a cap on its
// address space, so that a regression to a hang (a FIFO opened for reading) or to allocating
// what a hostile header claims fails the test instead of hanging the suite or the machine.

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>

namespace superz::testing {

struct BoundedResult {
  bool finished = false;  // false: killed at the time limit
  bool threw = false;     // the child's function threw (message holds what())
  std::string message;
  double seconds = 0;  // wall time until the child finished or was killed
};

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

/** Runs `body` in a child process for at most `timeout_s`; with `max_address_space` > 0 the
 * child's address space is capped there. AddressSanitizer reserves terabytes of address space, so
 * under it the cap cannot be applied: the test says so in its output and as a test property
 * (address_space_cap), and checks only the time limit and the outcome. */
inline BoundedResult RunBounded(const std::function<void()>& body, double timeout_s,
                                std::size_t max_address_space = 0) {
  if (max_address_space > 0 && kAddressSanitizer) {
    const std::string note = "not applied under AddressSanitizer (" +
                             std::to_string(max_address_space) + " bytes asked for)";
    ::testing::Test::RecordProperty("address_space_cap", note);
    std::printf("RunBounded: the address-space cap is %s\n", note.c_str());
  }
  int channel[2];
  if (::pipe(channel) != 0) ADD_FAILURE() << "pipe failed";
  const auto start = std::chrono::steady_clock::now();
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(channel[0]);
    if (max_address_space > 0 && !kAddressSanitizer) {
      const rlimit cap{max_address_space, max_address_space};
      ::setrlimit(RLIMIT_AS, &cap);
    }
    std::string report = "R";
    try {
      body();
    } catch (const std::exception& e) {
      report = std::string("T") + e.what();
    }
    for (std::size_t done = 0; done < report.size();) {
      const ssize_t n = ::write(channel[1], report.data() + done, report.size() - done);
      if (n <= 0) break;
      done += std::size_t(n);
    }
    ::_exit(0);
  }
  ::close(channel[1]);
  BoundedResult result;
  std::string report;
  for (;;) {
    const double left =
        timeout_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0) break;
    pollfd p{channel[0], POLLIN, 0};
    if (::poll(&p, 1, int(left * 1000) + 1) <= 0) continue;
    char buffer[4096];
    const ssize_t n = ::read(channel[0], buffer, sizeof buffer);
    if (n <= 0) {  // the child is done (with no report if it crashed)
      result.finished = true;
      break;
    }
    report.append(buffer, std::size_t(n));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!result.finished) ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(channel[0]);
  if (result.finished && report.empty()) result.message = "the child crashed (no report)";
  if (!report.empty()) {
    result.threw = report[0] == 'T';
    result.message = report.substr(1);
  }
  return result;
}

}  // namespace superz::testing
