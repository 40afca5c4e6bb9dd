#include "superz/base/nesting_depth.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

namespace superz {
namespace {

std::size_t Json(const std::string& text) { return JsonNesting(text, 1000).depth; }
std::size_t Toml(const std::string& text) { return TomlNesting(text, 1000).depth; }

TEST(JsonNesting, CountsArraysAndObjectsNotStrings) {
  EXPECT_EQ(Json("1"), 0u);
  EXPECT_EQ(Json(R"({"a": [1, {"b": []}], "c": {}})"), 4u);    // {, [, {, []
  EXPECT_EQ(Json(R"({"a": "[[[[{{{{", "b": "\"[[[["})"), 1u);  // brackets and escapes in strings
  EXPECT_EQ(Json("[[]] [[[ ]]]"), 3u);
}

TEST(JsonNesting, StopsAtTheFirstPlaceDeeperThanTheLimit) {
  const std::string deep = "{\"x\":\n" + std::string(100000, '[') + std::string(100000, ']') + "}";
  const auto start = std::chrono::steady_clock::now();
  const NestingDepth n = JsonNesting(deep, 64);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_EQ(n.depth, 65u);
  EXPECT_EQ(n.line, 2);
  EXPECT_EQ(n.column, 64);  // the '{' is level 1 on line 1, so line 2's 64th '[' is level 65
  EXPECT_EQ(JsonNesting("[[]]", 2).line, 0);  // within the limit: no place
}

TEST(TomlNesting, DottedKeysAndHeadersCountOneLevelPerPart) {
  EXPECT_EQ(Toml("a = 1\n"), 1u);
  EXPECT_EQ(Toml("a.b.c = 1\n"), 3u);
  EXPECT_EQ(Toml("[volume]\nphantom = \"knee\"\n"), 2u);
  EXPECT_EQ(Toml("[a.b.c]\nd.e = 1\n[x]\ny = 1\n"), 5u);
  EXPECT_EQ(Toml("[[material]]\nname = \"bone\"\n"), 2u);
  EXPECT_EQ(Toml("\"a.b\".'c.d' = 1\n"), 2u);  // quoted parts
}

TEST(TomlNesting, ValuesCountArraysAndInlineTablesNotTheirDots) {
  EXPECT_EQ(Toml("x = 1.5\ny = [1.0, 2.5, 3.25]\n"), 2u);
  EXPECT_EQ(Toml("t = [[0.0, 0.1], [1.5, 2.0]]\n"), 3u);
  EXPECT_EQ(Toml("s = { a = 0.2, b.c = { d = 1 } }\n"), 4u);  // s, b, c, d: tables as toml++
  EXPECT_EQ(Toml("[[m]]\nh = { k = 1 }\n"), 3u);
  EXPECT_EQ(Toml("s = \"[[[{{{ a.b.c.d = 1\" # [[[[ a.b.c\n"), 1u);
  EXPECT_EQ(Toml("m = '''\n[[[[\n'''\nx = \"\"\"\n{{{{\"\"\"\n"), 1u);
  EXPECT_EQ(Toml("a = [\n  1,\n  [2, [3]],\n]\nb = 1\n"), 4u);  // a, then three arrays deep
}

TEST(TomlNesting, ASixtyThousandPartKeyIsFoundQuickly) {
  std::string key = "a";
  for (int i = 1; i < 60000; ++i) key += ".a";
  const std::string text = "[volume]\nphantom = \"sphere\"\n" + key + " = 1\n";
  const auto start = std::chrono::steady_clock::now();
  const NestingDepth n = TomlNesting(text, 64);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_EQ(n.depth, 65u);
  EXPECT_EQ(n.line, 3);
  EXPECT_EQ(n.column, 2 * 63 + 1);  // the 64th part after [volume]'s level
}

}  // namespace
}  // namespace superz
