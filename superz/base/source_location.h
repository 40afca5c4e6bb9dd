#pragma once
// Where in a text file something was found: the one formatter of "file:line:column" that every
// reader's errors and warnings use (pbrt-v4's FileLoc).

#include <string>
#include <string_view>

namespace superz {

/** A place in a named text: line and column 1-based; 0 where unknown. */
struct SourceLocation {
  std::string_view file;
  int line = 0;
  int column = 0;

  /** "file:line:column", "file:line" without a column, "file" without a line. */
  std::string ToString() const;
};

/** The prefix of a message about that place: "file:line:column: ". */
std::string FileLocation(std::string_view file, int line, int column);

}  // namespace superz
