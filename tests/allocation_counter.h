#pragma once
// Replaces a test executable's global operator new and delete with ones that count allocations,
// so a test can assert that a hot path allocates nothing (STYLE.md §5). Include it in exactly one
// source file of the executable.

#include <atomic>
#include <cstdlib>
#include <new>

namespace superz::testing {

inline std::atomic<long> allocation_count{0};

/** Heap allocations made by this process so far. */
inline long Allocations() { return allocation_count.load(); }

}  // namespace superz::testing

// GCC 12 pairs the malloc inlined from these operators with the free in operator delete and warns
// of a mismatch that is not there.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++superz::testing::allocation_count;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
// The nothrow forms too (std::stable_sort's buffer): else the library's would allocate what ours
// frees, which AddressSanitizer reports as a mismatch.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++superz::testing::allocation_count;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& tag) noexcept {
  return operator new(n, tag);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
