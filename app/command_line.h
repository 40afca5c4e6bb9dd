#pragma once
// Arguments of one `superz` subcommand: positionals, `--flag VALUE` options, repeatable `--set`.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace superz {

class CommandLine {
 public:
  /** `value_flags` take a value, `switches` do not; anything else starting with "--" is an
   * error naming the flag. Throws InputError. */
  CommandLine(std::vector<std::string> args, const std::set<std::string>& value_flags,
              const std::set<std::string>& switches);

  const std::vector<std::string>& positionals() const { return positionals_; }
  std::optional<std::string> Value(const std::string& flag) const;
  std::vector<std::string> Values(const std::string& flag) const;
  bool Switch(const std::string& flag) const { return switches_.count(flag) > 0; }
  /** The flag's value as an integer or number, with the flag named in errors. */
  std::optional<long> Integer(const std::string& flag, long lo, long hi) const;
  std::optional<double> Number(const std::string& flag, double lo, double hi) const;

 private:
  std::vector<std::string> positionals_;
  std::multimap<std::string, std::string> values_;
  std::set<std::string> switches_;
};

}  // namespace superz
