#pragma once
// Error tiers (STYLE.md §6): SUPERZ_DCHECK guards hot paths in debug builds, SUPERZ_CHECK guards
// invariants always, InputError reports bad user input with where it was found.

#include <stdexcept>
#include <string>

namespace superz {

/** Bad user input or I/O: the message names the file, line or field, the value and what was
 * expected. */
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/** A component that this build lacks (OSMesa, GLFW). */
class NotCompiledError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void CheckFailed(const char* condition, const char* file, int line,
                              const std::string& message);

}  // namespace superz

#define SUPERZ_CHECK(cond, ...)                                                              \
  do {                                                                                       \
    if (!(cond)) ::superz::CheckFailed(#cond, __FILE__, __LINE__, std::string{__VA_ARGS__}); \
  } while (false)

#ifdef NDEBUG
#define SUPERZ_DCHECK(cond, ...) \
  do {                           \
  } while (false)
#else
#define SUPERZ_DCHECK(cond, ...) SUPERZ_CHECK(cond, __VA_ARGS__)
#endif
