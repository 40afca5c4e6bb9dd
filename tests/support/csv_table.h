#pragma once
// A CSV file as rows of named fields (haptics.csv, frames.csv), for tests that check a run's
// outputs column by column.

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace superz::testing {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  /** The index of a column; a test fails when there is none. */
  std::size_t Column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "no column " << name;
    return std::size_t(it - header.begin());
  }
};

inline CsvTable ParseCsv(const std::string& text) {
  CsvTable csv;
  std::stringstream in(text);
  std::string line;
  for (bool header = true; std::getline(in, line); header = false) {
    std::vector<std::string> fields;
    std::stringstream f(line);
    std::string field;
    while (std::getline(f, field, ',')) fields.push_back(field);
    if (line.ends_with(",")) fields.emplace_back();
    (header ? csv.header : csv.rows.emplace_back()) = fields;
  }
  return csv;
}

}  // namespace superz::testing
