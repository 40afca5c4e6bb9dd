#include "app/command_line.h"

#include <charconv>
#include <cmath>

#include "superz/base/check.h"

namespace superz {

CommandLine::CommandLine(std::vector<std::string> args, const std::set<std::string>& value_flags,
                         const std::set<std::string>& switches) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      positionals_.push_back(a);
      continue;
    }
    std::string flag = a, value;
    bool inline_value = false;
    if (const auto eq = a.find('='); eq != std::string::npos) {
      flag = a.substr(0, eq), value = a.substr(eq + 1), inline_value = true;
    }
    if (value_flags.count(flag)) {
      if (!inline_value) {
        if (i + 1 >= args.size()) throw InputError(flag + ": expected a value after it");
        value = args[++i];
      }
      values_.emplace(flag, value);
    } else if (switches.count(flag) && !inline_value) {
      switches_.insert(flag);
    } else {
      throw InputError("unknown option '" + a + "' (see --help)");
    }
  }
}

std::optional<std::string> CommandLine::Value(const std::string& flag) const {
  auto range = values_.equal_range(flag);
  if (range.first == range.second) return std::nullopt;
  return std::prev(range.second)->second;  // the last one wins
}

std::vector<std::string> CommandLine::Values(const std::string& flag) const {
  std::vector<std::string> result;
  for (auto [it, end] = values_.equal_range(flag); it != end; ++it) result.push_back(it->second);
  return result;
}

std::optional<long> CommandLine::Integer(const std::string& flag, long lo, long hi) const {
  const auto v = Value(flag);
  if (!v) return std::nullopt;
  long x = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || end != v->data() + v->size() || x < lo || x > hi)
    throw InputError(flag + ": expected an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + *v + "'");
  return x;
}

std::optional<double> CommandLine::Number(const std::string& flag, double lo, double hi) const {
  const auto v = Value(flag);
  if (!v) return std::nullopt;
  char* end = nullptr;
  const double x = std::strtod(v->c_str(), &end);
  if (end != v->c_str() + v->size() || !std::isfinite(x) || x < lo || x > hi)
    throw InputError(flag + ": expected a number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + *v + "'");
  return x;
}

}  // namespace superz
