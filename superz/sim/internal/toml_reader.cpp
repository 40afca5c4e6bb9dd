#include "superz/sim/internal/toml_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "superz/base/check.h"
#include "superz/base/input_limits.h"
#include "superz/base/nesting_depth.h"
#include "superz/base/source_location.h"

namespace superz {
namespace {

// A name that can stand in a dotted key: letters, digits, '_' and '-'.
bool IsPlainName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-';
  });
}

std::string TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

std::string Render(const toml::node& node) {
  std::ostringstream s;
  node.visit([&](const auto& v) { s << v; });
  return s.str();
}

std::optional<double> AsNumber(const toml::node& node) {
  if (auto d = node.value_exact<double>()) return *d;
  if (auto i = node.value_exact<int64_t>()) return double(*i);
  return std::nullopt;
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

TomlReader::TomlReader(const toml::table& table, std::string file, std::string prefix,
                       std::shared_ptr<const std::set<std::string>> overridden)
    : table_(&table),
      file_(std::move(file)),
      prefix_(std::move(prefix)),
      overridden_(std::move(overridden)) {}

std::vector<std::string> TomlReader::Keys() const {
  std::vector<std::string> keys;
  for (const auto& [key, node] : *table_) keys.emplace_back(key.str());
  return keys;
}

std::string TomlReader::Dotted(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

std::string TomlReader::Where(const std::string& key) const {
  const toml::node* node = table_->get(key);
  const toml::source_region& src = node ? node->source() : table_->source();
  if (overridden_ && overridden_->count(Dotted(key))) return "--set " + Dotted(key);
  return SourceLocation{file_, int(src.begin.line), int(src.begin.column)}.ToString() + ": " +
         Dotted(key);
}

void TomlReader::Fail(const std::string& key, const std::string& message) const {
  throw InputError(Where(key) + ": " + message);
}

const toml::node& TomlReader::Node(const std::string& key) {
  used_.insert(key);
  return *table_->get(key);
}

std::optional<double> TomlReader::OptionalNumber(const std::string& key) {
  if (!Has(key)) return std::nullopt;
  const toml::node& node = Node(key);
  const auto v = AsNumber(node);
  if (!v) Fail(key, "expected a number, got " + TypeName(node) + " " + Render(node));
  if (!std::isfinite(*v)) Fail(key, "expected a finite number, got " + Render(node));
  return v;
}

double TomlReader::Number(const std::string& key, double fallback) {
  return OptionalNumber(key).value_or(fallback);
}

double TomlReader::NumberIn(const std::string& key, double fallback, double lo, double hi) {
  const auto v = OptionalNumber(key);
  if (v && !(*v >= lo && *v <= hi))
    Fail(key, "expected a number in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "], got " +
                  FormatNumber(*v));
  return v.value_or(fallback);
}

std::optional<long> TomlReader::OptionalInteger(const std::string& key, long lo, long hi) {
  if (!Has(key)) return std::nullopt;
  const toml::node& node = Node(key);
  const auto v = node.value_exact<int64_t>();
  if (!v) Fail(key, "expected an integer, got " + TypeName(node) + " " + Render(node));
  if (*v < lo || *v > hi)
    Fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got " + std::to_string(*v));
  return long(*v);
}

long TomlReader::Integer(const std::string& key, long fallback, long lo, long hi) {
  return OptionalInteger(key, lo, hi).value_or(fallback);
}

std::optional<std::string> TomlReader::OptionalString(const std::string& key) {
  if (!Has(key)) return std::nullopt;
  const toml::node& node = Node(key);
  const auto v = node.value_exact<std::string>();
  if (!v) Fail(key, "expected a string, got " + TypeName(node) + " " + Render(node));
  return *v;
}

std::string TomlReader::String(const std::string& key, const std::string& fallback) {
  return OptionalString(key).value_or(fallback);
}

bool TomlReader::Bool(const std::string& key, bool fallback) {
  if (!Has(key)) return fallback;
  const toml::node& node = Node(key);
  const auto v = node.value_exact<bool>();
  if (!v) Fail(key, "expected true or false, got " + TypeName(node) + " " + Render(node));
  return *v;
}

Eigen::Vector3d TomlReader::Vector3(const std::string& key, const Eigen::Vector3d& fallback) {
  if (!Has(key)) return fallback;
  const toml::node& node = Node(key);
  const toml::array* a = node.as_array();
  if (!a || a->size() != 3)
    Fail(key, "expected an array of 3 numbers, got " + TypeName(node) + " " + Render(node));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const auto x = AsNumber(*a->get(i));
    if (!x || !std::isfinite(*x))
      Fail(key, "expected an array of 3 finite numbers, got " + Render(node));
    v[i] = *x;
  }
  return v;
}

Eigen::Vector3i TomlReader::Integer3(const std::string& key, const Eigen::Vector3i& fallback,
                                     int lo, int hi) {
  if (!Has(key)) return fallback;
  const toml::node& node = Node(key);
  const toml::array* a = node.as_array();
  if (!a || a->size() != 3)
    Fail(key, "expected an array of 3 integers, got " + TypeName(node) + " " + Render(node));
  Eigen::Vector3i v;
  for (int i = 0; i < 3; ++i) {
    const auto x = a->get(i)->value_exact<int64_t>();
    if (!x || *x < lo || *x > hi)
      Fail(key, "expected 3 integers in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                    "], got " + Render(node));
    v[i] = int(*x);
  }
  return v;
}

std::vector<std::pair<double, double>> TomlReader::Pairs(const std::string& key) {
  std::vector<std::pair<double, double>> result;
  if (!Has(key)) return result;
  const toml::node& node = Node(key);
  const toml::array* a = node.as_array();
  if (!a) Fail(key, "expected an array of [x, y] pairs, got " + TypeName(node));
  for (const toml::node& item : *a) {
    const toml::array* p = item.as_array();
    std::optional<double> x, y;
    if (p && p->size() == 2) x = AsNumber(*p->get(0)), y = AsNumber(*p->get(1));
    if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y))
      Fail(key, "expected [x, y] pairs of finite numbers, got " + Render(item));
    result.emplace_back(*x, *y);
  }
  return result;
}

std::optional<TomlReader> TomlReader::Table(const std::string& key) {
  if (!Has(key)) return std::nullopt;
  const toml::node& node = Node(key);
  if (!node.is_table()) Fail(key, "expected a table, got " + TypeName(node));
  return TomlReader(*node.as_table(), file_, Dotted(key), overridden_);
}

std::vector<TomlReader> TomlReader::TableArray(const std::string& key) {
  std::vector<TomlReader> result;
  if (!Has(key)) return result;
  const toml::node& node = Node(key);
  const toml::array* a = node.as_array();
  if (!a || !a->is_array_of_tables())
    Fail(key, "expected an array of tables ([[" + Dotted(key) + "]]), got " + TypeName(node));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table& table = *a->get(i)->as_table();
    // Named as --set addresses it ("material.skin"), or by position when it has no usable name.
    const auto name = table.get_as<std::string>("name");
    const bool by_name = name && IsPlainName(name->get());
    result.emplace_back(table, file_,
                        Dotted(key) + (by_name ? "." + name->get() : "[" + std::to_string(i) + "]"),
                        overridden_);
  }
  return result;
}

void TomlReader::RejectUnknownKeys() const {
  for (const auto& [key, node] : *table_) {
    const std::string k(key.str());
    if (!used_.count(k)) {
      // The key's own position, where a person would look for the typo.
      const toml::source_region& src = key.source().begin.line > 0 ? key.source() : node.source();
      std::ostringstream s;
      s << file_;
      if (src.begin.line > 0) s << ":" << src.begin.line << ":" << src.begin.column;
      s << ": unknown key '" << Dotted(k) << "'";
      throw InputError(s.str());
    }
  }
}

std::string ApplyOverride(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  // Each part of KEY is a nested table, the value may nest too: bounded as in a scene file.
  const std::size_t max_depth = DefaultInputLimits().max_nesting_depth;
  const std::size_t key_parts = std::size_t(std::count(key.begin(), key.end(), '.')) + 1;
  // Scanned as the document it is parsed as ("v = VALUE", v one level): a bare "[[" would read
  // as a table header.
  const std::size_t value_depth =
      std::max<std::size_t>(TomlNesting("v = " + text, max_depth + 1).depth, 1) - 1;
  if (key_parts > max_depth || value_depth > max_depth)
    throw InputError("--set " + assignment.substr(0, 60) + (assignment.size() > 60 ? "..." : "") +
                     ": found " +
                     (key_parts > max_depth
                          ? "a key of " + std::to_string(key_parts) + " parts"
                          : "a value nested deeper than " + std::to_string(max_depth) + " levels") +
                     ", expected at most " + CapText("SUPERZ_MAX_NESTING_DEPTH", max_depth));
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {  // a bare word is a string
    std::string quoted = "\"";
    for (const char c : text) {
      if (c == '"' || c == '\\') quoted += '\\';
      quoted += c;
    }
    try {
      parsed = toml::parse("v = " + quoted + "\"");
    } catch (const toml::parse_error&) {
      throw InputError("--set " + assignment + ": the value is neither TOML nor a plain word");
    }
  }
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  toml::table* table = &root;
  std::size_t i = 0;
  if (toml::array* entries = root[parts[0]].as_array();
      parts.size() >= 3 && entries && entries->is_array_of_tables()) {
    // [[material]] and the other arrays of tables are addressed by their entries' names.
    table = nullptr;
    std::string names;
    for (toml::node& e : *entries)
      if (const auto name = e.as_table()->get_as<std::string>("name")) {
        if (name->get() == parts[1]) table = e.as_table();
        names += (names.empty() ? "" : ", ") + name->get();
      }
    if (!table)
      throw InputError(
          "--set " + key + ": no " + parts[0] + " named '" + parts[1] + "'" +
          (names.empty() ? "; the scene has none with a name" : "; the scene's are: " + names));
    i = 2;
  }
  for (; i + 1 < parts.size(); ++i) {
    toml::node* next = table->get(parts[i]);
    if (!next) next = &table->insert_or_assign(parts[i], toml::table{}).first->second;
    if (!next->is_table()) throw InputError("--set " + key + ": '" + parts[i] + "' is not a table");
    table = next->as_table();
  }
  table->insert_or_assign(parts.back(), *parsed.get("v"));
  return key;
}

}  // namespace superz
