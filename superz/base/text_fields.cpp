#include "superz/base/text_fields.h"

#include <array>
#include <charconv>
#include <cmath>

#include "superz/base/check.h"
#include "superz/base/input_file.h"
#include "superz/base/input_limits.h"
#include "superz/base/source_location.h"

namespace superz {

std::string ReadTextFile(const std::string& path, const std::string& what) {
  return ReadRegularFile(path, what, DefaultInputLimits().max_text_bytes);
}

std::vector<TextLine> SplitLines(std::string_view text) {
  std::vector<TextLine> lines;
  int number = 1;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({line, number++});
    if (end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

bool IsBlank(std::string_view text) {
  return text.find_first_not_of(" \t") == std::string_view::npos;
}

TextField TrimField(TextField f) {
  while (!f.text.empty() && (f.text.front() == ' ' || f.text.front() == '\t')) {
    f.text.remove_prefix(1);
    ++f.column;
  }
  while (!f.text.empty() && (f.text.back() == ' ' || f.text.back() == '\t')) {
    f.text.remove_suffix(1);
  }
  return f;
}

std::vector<TextField> SplitCommaFields(std::string_view line) {
  std::vector<TextField> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    fields.push_back(TrimField({line.substr(start, end - start), int(start) + 1}));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::vector<TextField> SplitBlankFields(std::string_view line) {
  std::vector<TextField> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    if (line[i] == ' ' || line[i] == '\t') {
      ++i;
      continue;
    }
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    fields.push_back({line.substr(start, i - start), int(start) + 1});
  }
  return fields;
}

double ParseFiniteNumber(const TextField& f, const std::string& what, const std::string& name,
                         int line) {
  double v = 0;
  const char* first = f.text.data();
  const char* last = first + f.text.size();
  if (!f.text.empty() && *first == '+') ++first;  // from_chars refuses a leading '+'
  const auto result = std::from_chars(first, last, v);
  if (f.text.empty() || result.ec == std::errc::invalid_argument || result.ptr != last) {
    throw InputError(FileLocation(name, line, f.column) + what + ": expected a number, found '" +
                     std::string(f.text) + "'");
  }
  if (result.ec == std::errc::result_out_of_range || !std::isfinite(v)) {
    throw InputError(FileLocation(name, line, f.column) + what + ": found '" + std::string(f.text) +
                     "', expected a finite number");
  }
  return v;
}

std::string FormatNumber9(double value) {
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::general, 9);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace superz
