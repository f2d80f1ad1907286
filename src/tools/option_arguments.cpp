#include "wifi_map_merge/tools/option_arguments.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
std::string helpOf(const DeclaredOption& option)
{
  const OptionRule& rule = option.rule;
  std::string help = rule.help;
  const std::string allowed = rule.allowedText();
  if (!allowed.empty()) help += "; " + allowed;
  if (rule.type == OptionType::kBool)
    help += "; default " + std::string(std::get<bool>(option.initial) ? "on" : "off");
  if (!rule.cli_false_alias.empty()) help += "; --" + rule.cli_false_alias + ": off";
  return help;
}
}  // namespace

OptionArguments::OptionArguments(CommandLine& cli, const std::string& prefix,
                                 const std::vector<DeclaredOption>& options)
    : cli_(cli), prefix_(prefix)
{
  for (const DeclaredOption& option : options)
  {
    const OptionRule& rule = option.rule;
    const std::string name = "--" + prefix_ + rule.cliName();
    rules_.push_back(rule);
    switch (rule.type)
    {
      case OptionType::kBool:
        flags_[rule.name] = std::get<bool>(option.initial);
        cli.flag(name + (rule.cli_false_alias.empty() ? "" : ",!--" + rule.cli_false_alias),
                 flags_[rule.name], helpOf(option), "--no-" + prefix_ + rule.cliName());
        break;
      case OptionType::kInt:
        whole_[rule.name] = std::get<long>(option.initial);
        cli.option(name, whole_[rule.name], helpOf(option));
        break;
      case OptionType::kReal:
        reals_[rule.name] = std::get<double>(option.initial);
        cli.option(name, reals_[rule.name], helpOf(option));
        break;
      case OptionType::kChoice:
      case OptionType::kFile:
        texts_[rule.name] = std::get<std::string>(option.initial);
        cli.option(name, texts_[rule.name], helpOf(option));
        break;
    }
  }
}

OptionValues OptionArguments::given() const
{
  OptionValues values;
  for (const OptionRule& rule : rules_)
  {
    if (!cli_.given("--" + prefix_ + rule.cliName())) continue;
    const std::string& name = rule.name;
    if (flags_.count(name)) values[name] = flags_.at(name);
    if (whole_.count(name)) values[name] = whole_.at(name);
    if (reals_.count(name)) values[name] = reals_.at(name);
    if (texts_.count(name)) values[name] = texts_.at(name);
  }
  return values;
}

std::string OptionArguments::label(const OptionRule& rule) const
{
  return "option --" + prefix_ + rule.cliName();
}

}  // namespace tools
}  // namespace wifi_map_merge
