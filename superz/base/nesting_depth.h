#pragma once
// How deeply a JSON or TOML text nests, found by a linear scan before any parser sees it: the
// parsers (and printing what they parsed) recurse once per level, so 100,000 levels overflow the
// stack. Strings and comments are skipped.

#include <cstddef>
#include <string_view>

namespace superz {

struct NestingDepth {
  std::size_t depth = 0;  // the deepest level found
  int line = 0;           // 1-based line where the scan first passed the limit it was given
  int column = 0;         // 1-based column there (0 when the limit was not passed)
};

/** Arrays and objects of JSON text; stops at the first place deeper than `limit`. */
NestingDepth JsonNesting(std::string_view text, std::size_t limit);

/** TOML: the tables toml++ will nest, one per part of a [table.header], of a dotted key and of
 * each key inside an inline table, plus one per array around a value; stops at the first place
 * deeper than `limit`. */
NestingDepth TomlNesting(std::string_view text, std::size_t limit);

}  // namespace superz
