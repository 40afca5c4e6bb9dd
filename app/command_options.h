#pragma once
// How a `superz` subcommand declares and parses its command line, through CLI11: its help (usage
// line, description, each option with its description, footer), its options by kind (a value, a
// switch, --set, integers and numbers with ranges), and the exit statuses of --help (0) and of a
// usage error (2). CLI11 stays behind this file: a command's file does not compile its header.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"

namespace CLI {
class App;
}

namespace superz {

class CommandOptions {
 public:
  /** `superz NAME`: `description` is the help under the usage line, `footer` what follows the
   * option list. */
  CommandOptions(const std::string& name, const std::string& description,
                 const std::string& footer = "");
  ~CommandOptions();
  CommandOptions(const CommandOptions&) = delete;
  CommandOptions& operator=(const CommandOptions&) = delete;

  // Each Add* binds an option to a variable that Parse fills; `type` names its value in the help
  // (DIR, FILE.png). An option given twice keeps its last value, except --set.

  /** A required positional (`name` as the help shows it, FILE). */
  void AddPositional(const std::string& name, std::string& value, const std::string& description);
  /** The one SCENE positional (a scene file), required. */
  void AddScene(std::string& scene);
  /** `--flag VALUE` or `--flag=VALUE`, required. */
  void AddRequiredValue(const std::string& flag, std::string& value, const std::string& type,
                        const std::string& description);
  /** `--flag VALUE`, left empty when not given. */
  void AddValue(const std::string& flag, std::optional<std::string>& value, const std::string& type,
                const std::string& description);
  /** `--flag [VALUE]`: "" when given alone; takes the next argument unless it is an option. */
  void AddOptionalValue(const std::string& flag, std::optional<std::string>& value,
                        const std::string& type, const std::string& description);
  /** `--flag` alone: true when given. */
  void AddSwitch(const std::string& flag, bool& value, const std::string& description);
  /** --set KEY=VALUE, repeatable; `overrides` keeps them in the order given. */
  void AddOverrides(std::vector<std::string>& overrides);
  /** A value in [lo, hi]: anything else is a usage error naming `flag`, the value and the range. */
  void AddInteger(const std::string& flag, std::optional<long>& value, long lo, long hi,
                  const std::string& type, const std::string& description);
  void AddNumber(const std::string& flag, std::optional<double>& value, double lo, double hi,
                 const std::string& type, const std::string& description);

  /** Parses `args` into the options. Returns nothing when the command is to run, else its exit
   * status: 0 after --help (printed to stdout), 2 after a usage error (printed to stderr as
   * "superz NAME: ..." with the usage line). */
  std::optional<int> Parse(const Args& args);

 private:
  /** Prints "superz NAME: `message`" and the usage line to stderr; returns 2. */
  int UsageError(const std::string& message) const;

  std::string name_;
  std::unique_ptr<CLI::App> app_;
};

}  // namespace superz
