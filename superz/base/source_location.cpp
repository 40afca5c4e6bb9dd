#include "superz/base/source_location.h"

namespace superz {

std::string SourceLocation::ToString() const {
  std::string s(file);
  if (line <= 0) return s;
  s += ':' + std::to_string(line);
  if (column > 0) s += ':' + std::to_string(column);
  return s;
}

std::string FileLocation(std::string_view file, int line, int column) {
  return SourceLocation{file, line, column}.ToString() + ": ";
}

}  // namespace superz
