#include "wifi_map_merge/tools/engine_options.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
std::string helpOf(const EngineOptionSpec& spec)
{
  std::string help = spec.help;
  const std::string allowed = spec.allowedText();
  if (!allowed.empty()) help += "; " + allowed;
  if (spec.type == EngineOptionType::kBool)
    help += "; default " + std::string(std::get<bool>(spec.get(EngineOptions())) ? "on" : "off");
  if (!spec.cli_false_alias.empty()) help += "; --" + spec.cli_false_alias + ": off";
  return help;
}

std::string optionLabel(const EngineOptionSpec& spec)
{
  return "option --" + spec.cliName();
}
}  // namespace

EngineArguments::EngineArguments(CommandLine& cli) : cli_(cli)
{
  const EngineOptions defaults;
  for (const EngineOptionSpec& spec : engineOptionSchema())
  {
    const std::string name = "--" + spec.cliName();
    const EngineOptionValue initial =
        spec.get ? spec.get(defaults) : EngineOptionValue(std::string("improved"));
    switch (spec.type)
    {
      case EngineOptionType::kBool:
        flags_[spec.name] = std::get<bool>(initial);
        cli.flag(name + (spec.cli_false_alias.empty() ? "" : ",!--" + spec.cli_false_alias),
                 flags_[spec.name], helpOf(spec), "--no-" + spec.cliName());
        break;
      case EngineOptionType::kInt:
        whole_[spec.name] = std::get<long>(initial);
        cli.option(name, whole_[spec.name], helpOf(spec));
        break;
      case EngineOptionType::kReal:
        reals_[spec.name] = std::get<double>(initial);
        cli.option(name, reals_[spec.name], helpOf(spec));
        break;
      case EngineOptionType::kChoice:
      case EngineOptionType::kFile:
        texts_[spec.name] = std::get<std::string>(initial);
        cli.option(name, texts_[spec.name], helpOf(spec));
        break;
    }
  }
}

EngineOptionValues EngineArguments::given() const
{
  EngineOptionValues values;
  for (const EngineOptionSpec& spec : engineOptionSchema())
  {
    if (!cli_.given("--" + spec.cliName())) continue;
    if (flags_.count(spec.name)) values[spec.name] = flags_.at(spec.name);
    if (whole_.count(spec.name)) values[spec.name] = whole_.at(spec.name);
    if (reals_.count(spec.name)) values[spec.name] = reals_.at(spec.name);
    if (texts_.count(spec.name)) values[spec.name] = texts_.at(spec.name);
  }
  return values;
}

EngineOptions EngineArguments::options() const
{
  return makeEngineOptions(given(), optionLabel);
}

EngineOptions engineOptionsFromArguments(const CommandArgs& args)
{
  CommandLine cli("engine", "the engine's options");
  const EngineArguments engine(cli);
  cli.parse(args);
  return engine.options();
}

}  // namespace tools
}  // namespace wifi_map_merge
