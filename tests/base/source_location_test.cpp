#include "superz/base/source_location.h"

#include <gtest/gtest.h>

namespace superz {
namespace {

TEST(SourceLocation, NamesFileLineAndColumn) {
  EXPECT_EQ((SourceLocation{"scene.toml", 12, 5}.ToString()), "scene.toml:12:5");
}

TEST(SourceLocation, DropsWhatIsUnknown) {
  EXPECT_EQ((SourceLocation{"scene.toml", 12, 0}.ToString()), "scene.toml:12");
  EXPECT_EQ((SourceLocation{"scene.toml", 0, 5}.ToString()), "scene.toml");
  EXPECT_EQ((SourceLocation{"scene.toml"}.ToString()), "scene.toml");
}

TEST(FileLocation, IsTheMessagePrefix) {
  EXPECT_EQ(FileLocation("t.csv", 3, 14), "t.csv:3:14: ");
  EXPECT_EQ(FileLocation("t.csv", 0, 0), "t.csv: ");
}

}  // namespace
}  // namespace superz
