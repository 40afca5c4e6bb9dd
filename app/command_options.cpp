#include "app/command_options.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace superz {
namespace {

constexpr std::size_t kHelpColumns = 100;

// A bound as a person writes it: 1e6, not 1e+06 or 1000000.000000.
std::string Shortest(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  std::string s = text;
  for (const char* exponent : {"e+0", "e+", "e-0"})
    if (const auto at = s.find(exponent); at != std::string::npos)
      return s.replace(at, std::strlen(exponent), exponent[1] == '-' ? "e-" : "e");
  return s;
}

// The usage line's word for an option: "SCENE", "--out DIR", "[--set KEY=VALUE]...".
std::string UsageWord(const CLI::Option& option) {
  std::string word = option.get_name();
  if (!option.get_positional() && !option.get_type_name().empty())
    word += " " + option.get_type_name();
  if (!option.get_required()) word = "[" + word + "]";
  if (option.get_expected_max() == CLI::detail::expected_max_vector_size) word += "...";
  return word;
}

// The help as superz's commands always printed it: the usage line first (each option in the
// order declared, wrapped), then the description, the options, the footer.
class CommandHelp : public CLI::Formatter {
 public:
  std::string make_usage(const CLI::App* app, std::string name) const override {
    std::string usage = "usage: " + name;
    const std::string indent(usage.size(), ' ');  // a wrapped line starts under the first word
    std::size_t line_start = 0;
    for (const CLI::Option* option : app->get_options()) {
      if (option == app->get_help_ptr()) continue;
      const std::string word = UsageWord(*option);
      if (usage.size() - line_start + 1 + word.size() > kHelpColumns) {
        usage += "\n";
        line_start = usage.size();
        usage += indent;
      }
      usage += " " + word;
    }
    return usage + "\n";
  }
  std::string make_help(const CLI::App* app, std::string name,
                        CLI::AppFormatMode mode) const override {
    return make_usage(app, name) + "\n" + make_description(app) + make_positionals(app) +
           make_groups(app, mode) + "\n" + make_footer(app);
  }
};

// CLI11 lists leftover arguments together; superz names the first unknown option, as it did.
std::string ExtrasMessage(const std::vector<std::string>& extras) {
  const auto option =
      std::find_if(extras.begin(), extras.end(), [](const std::string& a) { return a[0] == '-'; });
  if (option != extras.end()) return "unknown option '" + *option + "' (see --help)";
  return "unexpected argument '" + extras.front() + "' (see --help)";
}

}  // namespace

CommandOptions::CommandOptions(const std::string& name, const std::string& description,
                               const std::string& footer)
    : name_(name), app_(std::make_unique<CLI::App>(description, "superz " + name)) {
  app_->formatter(std::make_shared<CommandHelp>());
  app_->get_formatter()->column_width(24);  // "--out IMAGE REQUIRED" and its description
  app_->footer(footer);
  app_->set_help_flag("-h,--help", "print this help and exit");
  app_->option_defaults()->take_last();  // an option given twice: the last one wins
}

CommandOptions::~CommandOptions() = default;

void CommandOptions::AddPositional(const std::string& name, std::string& value,
                                   const std::string& description) {
  app_->add_option(name, value, description)->type_name("")->required();
}

void CommandOptions::AddScene(std::string& scene) {
  AddPositional("SCENE", scene, "the scene file (.toml)");
}

void CommandOptions::AddRequiredValue(const std::string& flag, std::string& value,
                                      const std::string& type, const std::string& description) {
  app_->add_option(flag, value, description)->type_name(type)->required();
}

void CommandOptions::AddValue(const std::string& flag, std::optional<std::string>& value,
                              const std::string& type, const std::string& description) {
  const auto keep = [&value](const std::string& text) { value = text; };
  app_->add_option_function<std::string>(flag, keep, description)->type_name(type);
}

void CommandOptions::AddOptionalValue(const std::string& flag, std::optional<std::string>& value,
                                      const std::string& type, const std::string& description) {
  const auto keep = [&value](const std::string& text) { value = text; };
  app_->add_option_function<std::string>(flag, keep, description)
      ->expected(0, 1)
      ->type_name("[" + type + "]");
}

void CommandOptions::AddSwitch(const std::string& flag, bool& value,
                               const std::string& description) {
  app_->add_flag(flag, value, description);
}

void CommandOptions::AddOverrides(std::vector<std::string>& overrides) {
  app_->add_option("--set", overrides,
                   "override a scene key first (render.delta=0.3,\n"
                   "material.skin.transparency=0.5); repeatable, applied in order")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false)  // one value each time: `--set a=1 SCENE` keeps the scene
      ->take_all();
}

void CommandOptions::AddInteger(const std::string& flag, std::optional<long>& value, long lo,
                                long hi, const std::string& type, const std::string& description) {
  const auto parse = [&value, flag, lo, hi](const std::string& text) {
    long x = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || x < lo || x > hi)
      throw CLI::ValidationError(flag, "expected an integer in [" + std::to_string(lo) + ", " +
                                           std::to_string(hi) + "], got '" + text + "'");
    value = x;
  };
  app_->add_option_function<std::string>(flag, parse, description)->type_name(type);
}

void CommandOptions::AddNumber(const std::string& flag, std::optional<double>& value, double lo,
                               double hi, const std::string& type, const std::string& description) {
  const auto parse = [&value, flag, lo, hi](const std::string& text) {
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x) || x < lo || x > hi)
      throw CLI::ValidationError(flag, "expected a number in [" + Shortest(lo) + ", " +
                                           Shortest(hi) + "], got '" + text + "'");
    value = x;
  };
  app_->add_option_function<std::string>(flag, parse, description)->type_name(type);
}

std::optional<int> CommandOptions::Parse(const Args& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // as CLI11 consumes them
  try {
    app_->parse(reversed);
    return std::nullopt;
  } catch (const CLI::CallForHelp&) {
    std::fputs(app_->help().c_str(), stdout);
    return 0;
  } catch (const CLI::ExtrasError&) {
    return UsageError(ExtrasMessage(app_->remaining()));
  } catch (const CLI::ParseError& e) {
    return UsageError(e.what());
  }
}

int CommandOptions::UsageError(const std::string& message) const {
  std::fprintf(stderr, "superz %s: %s\n%s", name_.c_str(), message.c_str(),
               CommandHelp().make_usage(app_.get(), app_->get_name()).c_str());
  return 2;
}

}  // namespace superz
