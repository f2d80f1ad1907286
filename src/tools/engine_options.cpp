#include "wifi_map_merge/tools/engine_options.h"

namespace wifi_map_merge
{
namespace tools
{
EngineArguments::EngineArguments(CommandLine& cli)
    : arguments_(cli, "",
                 declaredOptions(engineOptionSchema(), EngineOptions(),
                                 EngineOptionValue(std::string("improved"))))
{
}

EngineOptionValues EngineArguments::given() const
{
  return arguments_.given();
}

EngineOptions EngineArguments::options() const
{
  return makeEngineOptions(given(),
                           [this](const EngineOptionSpec& spec) { return arguments_.label(spec); });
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
