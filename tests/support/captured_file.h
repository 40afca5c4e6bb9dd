#pragma once
// A temporary C stream a test hands to code that writes to a FILE* (progress lines), and what
// was written to it.

#include <cstdio>
#include <stdexcept>
#include <string>

namespace superz::testing {

class CapturedFile {
 public:
  CapturedFile() : file_(std::tmpfile()) {
    if (!file_) throw std::runtime_error("CapturedFile: no temporary file");
  }
  ~CapturedFile() { std::fclose(file_); }
  CapturedFile(const CapturedFile&) = delete;
  CapturedFile& operator=(const CapturedFile&) = delete;

  std::FILE* file() const { return file_; }
  /** Everything written so far. */
  std::string Written() const {
    std::fflush(file_);
    std::rewind(file_);
    std::string text;
    for (int c; (c = std::fgetc(file_)) != EOF;) text += char(c);
    return text;
  }

 private:
  std::FILE* file_;
};

}  // namespace superz::testing
