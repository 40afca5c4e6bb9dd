#include "app/command_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

namespace superz {
namespace {

using ::testing::HasSubstr;

// A command with every kind of option superz's commands use.
struct Demo {
  CommandOptions cli{"demo", "Demonstrates every kind of option.", "A closing note."};
  std::string scene, out;
  std::vector<std::string> overrides;
  std::optional<double> duration;
  std::optional<long> frames;
  std::optional<std::string> stats, reference;
  bool force = false;

  Demo() {
    cli.AddScene(scene);
    cli.AddRequiredValue("--out", out, "DIR", "the folder to write");
    cli.AddOverrides(overrides);
    cli.AddNumber("--duration", duration, 0, 1e6, "S", "seconds to run");
    cli.AddInteger("--frames", frames, 2, 1000000, "N", "frames to render");
    cli.AddSwitch("--force", force, "replace what is there");
    cli.AddValue("--stats", stats, "FILE.json", "statistics to write");
    cli.AddOptionalValue("--reference", reference, "FILE", "also the reference");
  }
};

// Parses `args` with a fresh Demo; the exit status (-1: go on) and what went to stderr.
struct Parsed {
  int status;
  std::string err;
};
Parsed Parse(Demo& demo, const Args& args) {
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const std::optional<int> status = demo.cli.Parse(args);
  ::testing::internal::GetCapturedStdout();
  return {status.value_or(-1), ::testing::internal::GetCapturedStderr()};
}

TEST(CommandOptions, ReadsEveryKindOfOption) {
  Demo demo;
  EXPECT_EQ(
      Parse(demo, {"s.toml", "--out", "dir", "--duration", "2.5", "--frames", "12", "--force"})
          .status,
      -1);
  EXPECT_EQ(demo.scene, "s.toml");
  EXPECT_EQ(demo.out, "dir");
  EXPECT_EQ(demo.duration, 2.5);
  EXPECT_EQ(demo.frames, 12);
  EXPECT_TRUE(demo.force);
  EXPECT_TRUE(demo.overrides.empty());
  EXPECT_FALSE(demo.stats);
  EXPECT_FALSE(demo.reference);
}

TEST(CommandOptions, AnOptionalValueIsEmptyAloneAndTheNextArgumentOtherwise) {
  Demo alone;
  EXPECT_EQ(Parse(alone, {"s.toml", "--out", "d", "--reference", "--stats", "a.json"}).status, -1);
  EXPECT_EQ(alone.reference, "");
  EXPECT_EQ(alone.stats, "a.json");
  Demo last;
  EXPECT_EQ(Parse(last, {"s.toml", "--out", "d", "--reference"}).status, -1);
  EXPECT_EQ(last.reference, "");
  Demo with_file;
  EXPECT_EQ(Parse(with_file, {"s.toml", "--reference", "ref.png", "--out", "d"}).status, -1);
  EXPECT_EQ(with_file.reference, "ref.png");
  EXPECT_EQ(with_file.scene, "s.toml");
  // The SCENE still missing at the end is not taken as the file.
  Demo scene_last;
  EXPECT_EQ(Parse(scene_last, {"--out", "d", "--reference", "s.toml"}).status, -1);
  EXPECT_EQ(scene_last.reference, "");
  EXPECT_EQ(scene_last.scene, "s.toml");
}

TEST(CommandOptions, EqualsFormGivesTheValue) {
  Demo demo;
  EXPECT_EQ(
      Parse(demo, {"--out=dir", "--duration=0.25", "--set=render.delta=0.3", "s.toml"}).status, -1);
  EXPECT_EQ(demo.out, "dir");
  EXPECT_EQ(demo.duration, 0.25);
  EXPECT_EQ(demo.overrides, std::vector<std::string>{"render.delta=0.3"});
  EXPECT_EQ(demo.scene, "s.toml");
}

TEST(CommandOptions, SetGivenTwiceKeepsBothInOrder) {
  Demo demo;
  // Each --set takes one value: the scene after the first stays the positional.
  EXPECT_EQ(Parse(demo, {"--set", "b=2", "s.toml", "--out", "d", "--set", "a=1"}).status, -1);
  EXPECT_EQ(demo.overrides, (std::vector<std::string>{"b=2", "a=1"}));
  EXPECT_EQ(demo.scene, "s.toml");
}

TEST(CommandOptions, TheLastOfARepeatedOptionWins) {
  Demo demo;
  EXPECT_EQ(
      Parse(demo, {"s.toml", "--out", "a", "--out", "b", "--frames", "3", "--frames", "4"}).status,
      -1);
  EXPECT_EQ(demo.out, "b");
  EXPECT_EQ(demo.frames, 4);
}

TEST(CommandOptions, UnknownOptionIsNamedAndExits2) {
  Demo demo;
  const Parsed p = Parse(demo, {"s.toml", "--out", "d", "--colour", "red"});
  EXPECT_EQ(p.status, 2);
  EXPECT_THAT(p.err, HasSubstr("superz demo: unknown option '--colour' (see --help)"));
  EXPECT_THAT(p.err, HasSubstr("usage: superz demo SCENE --out DIR [--set KEY=VALUE]..."));
}

TEST(CommandOptions, ValueOutOfRangeNamesTheOptionTheValueAndTheRange) {
  for (const char* value : {"-1", "1e7", "x", "", "nan", "inf", "2s"}) {
    Demo demo;
    const Parsed p = Parse(demo, {"s.toml", "--out", "d", "--duration", value});
    EXPECT_EQ(p.status, 2) << value;
    EXPECT_THAT(p.err, HasSubstr("superz demo: --duration: expected a number in [0, 1e6], got '" +
                                 std::string(value) + "'"));
  }
  for (const char* value : {"1", "1000001", "3.5", "0x10", "12 "}) {
    Demo demo;
    const Parsed p = Parse(demo, {"s.toml", "--out", "d", "--frames", value});
    EXPECT_EQ(p.status, 2) << value;
    EXPECT_THAT(p.err, HasSubstr("--frames: expected an integer in [2, 1000000], got '" +
                                 std::string(value) + "'"));
  }
  // The ends are inside; a leading zero is decimal, not octal.
  Demo demo;
  EXPECT_EQ(Parse(demo, {"s.toml", "--out", "d", "--duration", "1e6", "--frames", "010"}).status,
            -1);
  EXPECT_EQ(demo.duration, 1e6);
  EXPECT_EQ(demo.frames, 10);
}

TEST(CommandOptions, MissingValuesAndArgumentsExit2NamingThem) {
  const std::vector<std::pair<Args, std::string>> cases = {
      {{"s.toml", "--out"}, "superz demo: --out: "},
      {{"s.toml"}, "superz demo: --out is required"},
      {{"--out", "d"}, "superz demo: SCENE is required"},
      {{"a.toml", "b.toml", "--out", "d"}, "superz demo: unexpected argument 'b.toml'"},
  };
  for (const auto& [args, expected] : cases) {
    Demo demo;
    const Parsed p = Parse(demo, args);
    EXPECT_EQ(p.status, 2) << expected;
    EXPECT_THAT(p.err, HasSubstr(expected));
  }
}

TEST(CommandOptions, HelpHasTheUsageDescriptionEachOptionAndTheFooter) {
  for (const char* flag : {"--help", "-h"}) {
    Demo demo;
    ::testing::internal::CaptureStdout();
    EXPECT_EQ(demo.cli.Parse({"--out", "d", flag}), 0);  // help before the missing SCENE
    const std::string help = ::testing::internal::GetCapturedStdout();
    EXPECT_THAT(help, HasSubstr("usage: superz demo SCENE --out DIR [--set KEY=VALUE]... "
                                "[--duration S] [--frames N] [--force]\n"
                                "                   [--stats FILE.json] [--reference [FILE]]\n\n"
                                "Demonstrates every kind of option.\n"));
    // Each option on its line with its description.
    for (const char* line :
         {"SCENE REQUIRED +the scene file", "--out DIR REQUIRED +the folder to write",
          "--duration S +seconds to run", "--frames N +frames to render",
          "--force +replace what is there", "--reference \\[FILE\\] +also the reference",
          "--set KEY=VALUE \\.\\.\\. +override a scene key"})
      EXPECT_THAT(help, ::testing::ContainsRegex(line));
    EXPECT_THAT(help, ::testing::EndsWith("A closing note.\n"));
  }
}

}  // namespace
}  // namespace superz
