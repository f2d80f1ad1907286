// tools::CommandLine over CLI11: the only translation unit that includes it, so that the
// commands compile without its templates (build time on two cores).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>

#include "wifi_map_merge/core/nearest_name.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
std::map<std::string, Command>& commandRegistry()
{
  static std::map<std::string, Command> registry;
  return registry;
}

struct CommandLine::Impl
{
  CLI::App app;
  std::string command;
  Impl(const std::string& description, const std::string& name) : app(description, name) {}

  /// Every spelling of every declared option, with its dashes.
  std::vector<std::string> optionNames() const
  {
    std::vector<std::string> names;
    for (const CLI::Option* option : app.get_options())
    {
      for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
      for (const std::string& name : option->get_snames()) names.push_back("-" + name);
    }
    return names;
  }

  /// What CLI11 left over (allow_extras collects it) as a message: an unknown option first,
  /// with the declared name nearest to it, since CLI11 itself only lists what it did not
  /// expect and a misspelt option is the usual cause.
  std::string extrasMessage() const
  {
    const std::vector<std::string> extras = app.remaining();
    for (const std::string& extra : extras)
    {
      if (extra.size() < 2 || extra[0] != '-') continue;
      const std::string name = extra.substr(0, extra.find('='));
      const std::string nearest = nearestName(name, optionNames());
      return "unknown option " + name + (nearest.empty() ? "" : "; did you mean " + nearest + "?");
    }
    return extras.empty() ? "" : "unexpected argument '" + extras.front() + "'";
  }

  /// Refuses `--out ""` and `--out --times`: CLI11 hands a required value whatever follows,
  /// even a declared option, which would then silently be lost.
  CLI::Validator valueRequired() const
  {
    return CLI::Validator(
        [this](std::string& value) -> std::string
        {
          if (value.empty()) return "needs a value";
          const std::vector<std::string> names = optionNames();
          if (std::find(names.begin(), names.end(), value.substr(0, value.find('='))) !=
              names.end())
            return "needs a value, got the option " + value;
          return "";
        },
        "", "VALUE");
  }
};

CommandLine::CommandLine(const std::string& command, const std::string& description)
    : impl_(std::make_unique<Impl>(description, "wmm " + command))
{
  impl_->command = command;
  impl_->app.allow_extras();  // reported by parse(), with a suggestion
  impl_->app.get_formatter()->column_width(34);
}

CommandLine::~CommandLine() = default;

void CommandLine::option(const std::string& names, std::string& value, const std::string& help,
                         bool required)
{
  CLI::Option* option = impl_->app.add_option(names, value, help)->check(impl_->valueRequired());
  if (required)
    option->required();
  else if (!value.empty())
    option->capture_default_str();
}

void CommandLine::option(const std::string& names, double& value, const std::string& help)
{
  impl_->app.add_option(names, value, help)->capture_default_str();
}

void CommandLine::option(const std::string& names, long& value, const std::string& help)
{
  impl_->app.add_option(names, value, help)->capture_default_str();
}

void CommandLine::option(const std::string& names, int& value, const std::string& help)
{
  impl_->app.add_option(names, value, help)->capture_default_str();
}

void CommandLine::flag(const std::string& names, bool& value, const std::string& help,
                       const std::string& negation)
{
  impl_->app.add_flag(negation.empty() ? names : names + ",!" + negation, value, help);
}

void CommandLine::positional(const std::string& name, std::string& value, const std::string& help,
                             bool required)
{
  CLI::Option* option = impl_->app.add_option(name, value, help)->check(impl_->valueRequired());
  if (required) option->required();
}

void CommandLine::footer(const std::string& text)
{
  impl_->app.footer(text);
}

bool CommandLine::parse(const CommandArgs& args)
{
  std::vector<const char*> argv = {impl_->app.get_name().c_str()};
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  try
  {
    impl_->app.parse(static_cast<int>(argv.size()), argv.data());
  }
  catch (const CLI::CallForHelp&)
  {
    std::cout << impl_->app.help();
    return false;
  }
  catch (const CLI::ParseError& error)
  {
    // An unknown option explains a missing required one (`--ouut x`): say it first.
    const std::string extras = impl_->extrasMessage();
    throw UsageError(extras.empty() ? error.what() : extras);
  }
  const std::string extras = impl_->extrasMessage();
  if (!extras.empty()) throw UsageError(extras);
  return true;
}

bool CommandLine::given(const std::string& name) const
{
  return impl_->app.get_option_no_throw(name) && impl_->app.count(name) > 0;
}

bool CommandLine::declared(const std::string& name) const
{
  return impl_->app.get_option_no_throw(name) != nullptr;
}

std::string CommandLine::help() const
{
  return impl_->app.help();
}

}  // namespace tools
}  // namespace wifi_map_merge
