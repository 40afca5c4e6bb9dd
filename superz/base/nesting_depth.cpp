#include "superz/base/nesting_depth.h"

#include <string>

namespace superz {
namespace {

/** Walks text keeping line and column; `at` is the current character. */
struct Cursor {
  std::string_view text;
  std::size_t at = 0;
  int line = 1;
  int column = 1;

  bool done() const { return at >= text.size(); }
  char peek(std::size_t ahead = 0) const {
    return at + ahead < text.size() ? text[at + ahead] : '\0';
  }
  bool starts(std::string_view s) const { return text.substr(at, s.size()) == s; }
  void advance(std::size_t n = 1) {
    for (; n > 0 && at < text.size(); --n, ++at) {
      if (text[at] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
  }
};

/** Past a string opened by `quote` at the cursor ("...", '...', """...""" or '''...''');
 * backslash escapes only in the basic (double-quoted) ones. */
void SkipString(Cursor& c, char quote) {
  const std::string triple(3, quote);
  const bool multi = c.starts(triple);
  c.advance(multi ? 3 : 1);
  while (!c.done()) {
    if (quote == '"' && c.peek() == '\\') {
      c.advance(2);
      continue;
    }
    if (multi ? c.starts(triple) : c.peek() == quote) {
      c.advance(multi ? 3 : 1);
      // A multi-line string may end in up to two more quotes of its own.
      while (multi && c.peek() == quote) c.advance();
      return;
    }
    if (!multi && c.peek() == '\n') return;  // unterminated: the parser reports it
    c.advance();
  }
}

class DepthTracker {
 public:
  explicit DepthTracker(std::size_t limit) : limit_(limit) {}
  /** Sets the level; false once it passes the limit (the place is recorded). */
  bool Set(std::size_t level, const Cursor& c) {
    level_ = level;
    if (level_ > result_.depth) result_.depth = level_;
    if (level_ > limit_) {
      result_.line = c.line;
      result_.column = c.column;
      return false;
    }
    return true;
  }
  std::size_t level() const { return level_; }
  const NestingDepth& result() const { return result_; }

 private:
  std::size_t limit_;
  std::size_t level_ = 0;
  NestingDepth result_;
};

}  // namespace

NestingDepth JsonNesting(std::string_view text, std::size_t limit) {
  Cursor c{text};
  DepthTracker depth(limit);
  while (!c.done()) {
    const char ch = c.peek();
    if (ch == '"') {
      SkipString(c, '"');
      continue;
    }
    if ((ch == '[' || ch == '{') && !depth.Set(depth.level() + 1, c)) break;
    if ((ch == ']' || ch == '}') && depth.level() > 0) depth.Set(depth.level() - 1, c);
    c.advance();
  }
  return depth.result();
}

NestingDepth TomlNesting(std::string_view text, std::size_t limit) {
  Cursor c{text};
  DepthTracker depth(limit);
  std::string containers;  // '[' and '{' open around the current value
  std::basic_string<std::size_t> opened_at;
  std::size_t header_level = 0;  // parts of the last [table] header
  bool in_key = true, expect_part = true, in_header = false;
  auto start_key = [&](std::size_t level) {
    in_key = true;
    expect_part = true;
    return depth.Set(level, c);
  };
  while (!c.done()) {
    const char ch = c.peek();
    if (ch == '#') {
      while (!c.done() && c.peek() != '\n') c.advance();
      continue;
    }
    if (ch == '\n') {
      c.advance();
      if (containers.empty() && !in_header && !start_key(header_level)) break;
      continue;
    }
    if (ch == ' ' || ch == '\t' || ch == '\r') {
      c.advance();
      continue;
    }
    if (in_key) {
      if (ch == '[' && containers.empty() && !in_header && expect_part &&
          depth.level() == header_level) {  // a [table] or [[array]] header
        in_header = true;
        c.advance(c.starts("[[") ? 2 : 1);
        if (!depth.Set(0, c)) break;
        continue;
      }
      if (ch == '.') {
        expect_part = true;
        c.advance();
        continue;
      }
      if (ch == ']' && in_header) {
        header_level = depth.level();
        in_header = false;
        in_key = false;
        c.advance(c.starts("]]") ? 2 : 1);
        continue;
      }
      if (ch == '=') {
        in_key = false;
        c.advance();
        continue;
      }
      if (expect_part) {
        expect_part = false;
        if (!depth.Set(depth.level() + 1, c)) break;
      }
      if (ch == '"' || ch == '\'')
        SkipString(c, ch);
      else
        c.advance();
      continue;
    }
    // A value.
    if (ch == '"' || ch == '\'') {
      SkipString(c, ch);
      continue;
    }
    // An array is a level; an inline table is one through its keys, as a [table] is.
    if (ch == '[' || ch == '{') {
      containers.push_back(ch);
      opened_at.push_back(depth.level());
      c.advance();
      if (ch == '[' && !depth.Set(depth.level() + 1, c)) break;
      if (ch == '{' && !start_key(depth.level())) break;
      continue;
    }
    if ((ch == ']' || ch == '}') && !containers.empty()) {
      depth.Set(opened_at.back(), c);
      containers.pop_back();
      opened_at.pop_back();
      c.advance();
      continue;
    }
    if (ch == ',' && !containers.empty()) {
      c.advance();
      if (containers.back() == '{') {
        if (!start_key(opened_at.back())) break;
      } else {
        depth.Set(opened_at.back() + 1, c);
      }
      continue;
    }
    c.advance();
  }
  return depth.result();
}

}  // namespace superz
