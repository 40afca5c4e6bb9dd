#pragma once
// In-place splices of CSR arrays: a band of rows laid out again on its own replaces the band's
// old entries, and the entries after it are moved once, so that an edit of a few rows of a large
// buffer neither copies it into new memory nor redoes the other rows.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace superz {

/** Makes room in `v` to have [first, last) replaced by n entries, growing by half at least, so
 * that a series of growing edits reallocates now and then, not every time. */
template <typename T>
void ReserveSplice(std::vector<T>& v, std::size_t first, std::size_t last, std::size_t n) {
  const std::size_t need = v.size() - (last - first) + n;
  if (need > v.capacity()) v.reserve(std::max(need, v.capacity() + v.capacity() / 2));
}

/** Replaces v[first, last) by `with`. Allocates only beyond the capacity (ReserveSplice). */
template <typename T>
void Splice(std::vector<T>& v, std::size_t first, std::size_t last, const std::vector<T>& with) {
  const std::size_t n_old = last - first, n = with.size(), common = std::min(n_old, n);
  std::copy(with.begin(), with.begin() + common, v.begin() + first);
  if (n > n_old) {
    v.insert(v.begin() + last, with.begin() + common, with.end());
  } else {
    v.erase(v.begin() + first + n, v.begin() + last);
  }
}

/** Replaces the ends offsets[first + 1 .. last] of CSR entries [first, last) by `ends`, the
 * offsets of the same entries laid out on their own (ends[0] = 0, last − first + 1 of them),
 * shifted to start at offsets[first], and shifts the ends after them by the change in size. The
 * totals must fit in 32 bits. The entries are the same pixels or blocks, so nothing moves. */
inline void SpliceOffsets(std::vector<std::uint32_t>& offsets, std::size_t first, std::size_t last,
                          const std::vector<std::uint32_t>& ends) {
  const std::uint32_t base = offsets[first], old_end = offsets[last], new_end = base + ends.back();
  for (std::size_t k = 1; k < ends.size(); ++k) offsets[first + k] = base + ends[k];
  for (std::size_t k = last + 1; k < offsets.size(); ++k)
    offsets[k] = offsets[k] - old_end + new_end;  // modulo 2^32: exact, since the totals fit
}

}  // namespace superz
