#pragma once
// Line and field splitting for line-based text formats (trajectory CSV, DeviceLog, waypoint
// scripts); their errors carry file:line:column locations (source_location.h).

#include <string>
#include <string_view>
#include <vector>

namespace superz {

struct TextLine {
  std::string_view text;  // without the newline (and a '\r' before it)
  int number = 0;         // 1-based
};

struct TextField {
  std::string_view text;
  int column = 1;  // 1-based character column of its first character
};

/** Reads a whole regular file of at most DefaultInputLimits().max_text_bytes; throws InputError
 * "PATH: file: found no such file (or a FIFO, ...), expected WHAT" (input_file.h). */
std::string ReadTextFile(const std::string& path, const std::string& what);

std::vector<TextLine> SplitLines(std::string_view text);
bool IsBlank(std::string_view text);
/** Comma separated fields, each trimmed of spaces and tabs. */
std::vector<TextField> SplitCommaFields(std::string_view line);
/** Runs of non-blank characters. */
std::vector<TextField> SplitBlankFields(std::string_view line);
TextField TrimField(TextField field);

/** The field as a finite double, locale-independent; otherwise InputError at its location
 * naming what (e.g. "column 'x'"), the text found and what was expected. */
double ParseFiniteNumber(const TextField& field, const std::string& what, const std::string& name,
                         int line);

/** %.9g, locale-independent. */
std::string FormatNumber9(double value);

}  // namespace superz
