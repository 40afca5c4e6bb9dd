#pragma once
// How a `superz` subcommand declares and parses its command line (CLI11): its help (usage line,
// description, options, footer), the options several commands share, integers and numbers with
// ranges, and the exit statuses of --help (0) and of a usage error (2).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"

namespace superz {

class CommandOptions {
 public:
  /** `superz NAME`: `description` is the help under the usage line, `footer` what follows the
   * option list. */
  CommandOptions(const std::string& name, const std::string& description,
                 const std::string& footer = "");

  CLI::App& app() { return app_; }

  /** The one SCENE positional (a scene file), required. */
  CLI::Option* AddScene(std::string& scene);
  /** --set KEY=VALUE, repeatable; `overrides` keeps them in the order given. */
  CLI::Option* AddOverrides(std::vector<std::string>& overrides);
  /** A value in [lo, hi]: anything else is a usage error naming `flag`, the value and the range. */
  CLI::Option* AddInteger(const std::string& flag, std::optional<long>& value, long lo, long hi,
                          const std::string& description);
  CLI::Option* AddNumber(const std::string& flag, std::optional<double>& value, double lo,
                         double hi, const std::string& description);

  /** Parses `args` into the options. Returns nothing when the command is to run, else its exit
   * status: 0 after --help (printed to stdout), 2 after a usage error (printed to stderr as
   * "superz NAME: ..." with the usage line). */
  std::optional<int> Parse(const Args& args);

 private:
  /** Prints "superz NAME: `message`" and the usage line to stderr; returns 2. */
  int UsageError(const std::string& message) const;

  std::string name_;
  CLI::App app_;
};

}  // namespace superz
