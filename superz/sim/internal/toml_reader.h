#pragma once
// Reads a TOML table key by key, remembering which keys were used, so that unknown keys, wrong
// types and bad values are reported with the file, line, column and dotted key.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace superz {

class TomlReader {
 public:
  /** `prefix` is the dotted name of the table ("render", "material.bone"), "" at the root. Errors
   * about a dotted key in `overridden` (set on the command line) name "--set KEY" instead of a
   * place in the file. */
  TomlReader(const toml::table& table, std::string file, std::string prefix,
             std::shared_ptr<const std::set<std::string>> overridden = {});

  bool Has(const std::string& key) const { return table_->contains(key); }
  std::vector<std::string> Keys() const;
  double Number(const std::string& key, double fallback);
  std::optional<double> OptionalNumber(const std::string& key);
  /** A number in [lo, hi]; NaN and values outside are rejected. */
  double NumberIn(const std::string& key, double fallback, double lo, double hi);
  long Integer(const std::string& key, long fallback, long lo, long hi);
  std::optional<long> OptionalInteger(const std::string& key, long lo, long hi);
  std::string String(const std::string& key, const std::string& fallback);
  std::optional<std::string> OptionalString(const std::string& key);
  bool Bool(const std::string& key, bool fallback);
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& fallback);
  Eigen::Vector3i Integer3(const std::string& key, const Eigen::Vector3i& fallback, int lo, int hi);
  /** [[a, b], ...] of numbers. */
  std::vector<std::pair<double, double>> Pairs(const std::string& key);
  std::optional<TomlReader> Table(const std::string& key);
  std::vector<TomlReader> TableArray(const std::string& key);

  /** Throws InputError for the first key of this table that was never read. */
  void RejectUnknownKeys() const;
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  std::string Where(const std::string& key) const;  // "file:line:col: prefix.key"
  const std::string& file() const { return file_; }

 private:
  const toml::node& Node(const std::string& key);
  std::string Dotted(const std::string& key) const;

  const toml::table* table_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> used_;
  std::shared_ptr<const std::set<std::string>> overridden_;
};

/** Applies `--set KEY=VALUE` to a parsed scene: KEY is dotted ("render.delta"), with
 * "material.NAME.KEY" addressing the [[material]] entry of that name (any array of tables alike);
 * VALUE is TOML ("0.3", "\"paper\"", "[1, 2, 3]", or a bare word taken as a string). Throws
 * InputError naming the key, and on a missing name the names there are. Returns the dotted key. */
std::string ApplyOverride(toml::table& root, const std::string& assignment);

}  // namespace superz
