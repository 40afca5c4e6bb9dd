#pragma once
// The whole of a file a test wrote or a run produced, as bytes.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace superz::testing {

/** The file's bytes; "" when it cannot be opened (the test's assertions then say what is
 * missing). */
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace superz::testing
