// The merger's ~engine/<name> parameters, read from the one schema of the engine's options
// (core/engine_option_schema.h): the same names, types, defaults and checks as `wmm merge
// --<name>`. A template over the parameter handle (ros::NodeHandle in the node) so that a test
// can give it a fake parameter server.
#pragma once

#include <XmlRpcValue.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "wifi_map_merge/core/engine_option_schema.h"
#include "wifi_map_merge/core/nearest_name.h"
#include "wifi_map_merge/ros_parameter.h"

namespace wifi_map_merge::merger
{
/// A key under ~engine that is no engine option is refused (a misspelt one would be ignored).
template <typename Handle>
void refuseUnknownEngineParameters(const Handle& pnh)
{
  XmlRpc::XmlRpcValue engine;
  if (!pnh.hasParam("engine") || !pnh.getParam("engine", engine)) return;
  if (engine.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw std::invalid_argument("parameter ~engine must be a dictionary of engine options");
  std::vector<std::string> names;
  for (const EngineOptionSpec& spec : engineOptionSchema()) names.push_back(spec.name);
  for (const auto& entry : engine)
  {
    bool known = false;
    for (const std::string& name : names) known = known || name == entry.first;
    if (known) continue;
    const std::string nearest = nearestName(entry.first, names);
    throw std::invalid_argument("parameter ~engine/" + entry.first + " is no engine option" +
                                (nearest.empty() ? "" : "; did you mean ~engine/" + nearest + "?") +
                                " (docs/merger.md lists them)");
  }
}

/// Every ~engine/<name> that is set, checked by the schema; the others keep the defaults of
/// ~engine/mode. Throws std::invalid_argument naming the parameter.
template <typename Handle>
EngineOptions readEngineParameters(const Handle& pnh)
{
  refuseUnknownEngineParameters(pnh);
  EngineOptionValues given;
  for (const EngineOptionSpec& spec : engineOptionSchema())
  {
    const std::string name = "engine/" + spec.name;
    if (!pnh.hasParam(name)) continue;
    switch (spec.type)
    {
      case EngineOptionType::kBool:
        given[spec.name] = readParameter<bool>(pnh, name, false);
        break;
      case EngineOptionType::kInt:
        given[spec.name] = static_cast<long>(readParameter<int>(pnh, name, 0));
        break;
      case EngineOptionType::kReal:
        given[spec.name] = readParameter<double>(pnh, name, 0.0);
        break;
      case EngineOptionType::kChoice:
      case EngineOptionType::kFile:
        given[spec.name] = readParameter<std::string>(pnh, name, "");
        break;
    }
  }
  return makeEngineOptions(
      given, [](const EngineOptionSpec& spec) { return "parameter ~engine/" + spec.name; });
}

}  // namespace wifi_map_merge::merger
