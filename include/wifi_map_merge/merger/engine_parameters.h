// The merger's ~engine/<name> and ~alignment/<name> parameters, read from the one schema of
// each (core/engine_option_schema.h, core/alignment_option_schema.h): the same names, types,
// defaults and checks as `wmm merge --<name>` and `wmm align --align-<name>`. Templates over
// the parameter handle (ros::NodeHandle in the node) so that a test can give them a fake
// parameter server.
#pragma once

#include <XmlRpcValue.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "wifi_map_merge/core/alignment_option_schema.h"
#include "wifi_map_merge/core/engine_option_schema.h"
#include "wifi_map_merge/core/nearest_name.h"
#include "wifi_map_merge/ros_parameter.h"

namespace wifi_map_merge::merger
{
/// A key under ~<group> that is no option of `schema` is refused (a misspelt one would be
/// ignored); `kind` names the options in the message ("engine", "alignment").
template <typename Handle, typename Options>
void refuseUnknownParameters(const Handle& pnh, const std::string& group,
                             const std::vector<OptionSpec<Options>>& schema,
                             const std::string& kind)
{
  XmlRpc::XmlRpcValue values;
  if (!pnh.hasParam(group) || !pnh.getParam(group, values)) return;
  if (values.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw std::invalid_argument("parameter ~" + group + " must be a dictionary of " + kind +
                                " options");
  std::vector<std::string> names;
  for (const OptionSpec<Options>& spec : schema) names.push_back(spec.name);
  for (const auto& entry : values)
  {
    bool known = false;
    for (const std::string& name : names) known = known || name == entry.first;
    if (known) continue;
    const std::string nearest = nearestName(entry.first, names);
    throw std::invalid_argument(
        "parameter ~" + group + "/" + entry.first + " is no " + kind + " option" +
        (nearest.empty() ? "" : "; did you mean ~" + group + "/" + nearest + "?") +
        " (docs/merger.md lists them)");
  }
}

/// Every ~<group>/<name> of `schema` that is set, read with the type the schema gives it
/// (readParameter of ros_parameter.h: a value of another type is refused naming it).
template <typename Handle, typename Options>
OptionValues readOptionParameters(const Handle& pnh, const std::string& group,
                                  const std::vector<OptionSpec<Options>>& schema,
                                  const std::string& kind)
{
  refuseUnknownParameters(pnh, group, schema, kind);
  OptionValues given;
  for (const OptionSpec<Options>& spec : schema)
  {
    const std::string name = group + "/" + spec.name;
    if (!pnh.hasParam(name)) continue;
    switch (spec.type)
    {
      case OptionType::kBool:
        given[spec.name] = readParameter<bool>(pnh, name, false);
        break;
      case OptionType::kInt:
        given[spec.name] = static_cast<long>(readParameter<int>(pnh, name, 0));
        break;
      case OptionType::kReal:
        given[spec.name] = readParameter<double>(pnh, name, 0.0);
        break;
      case OptionType::kChoice:
      case OptionType::kFile:
        given[spec.name] = readParameter<std::string>(pnh, name, "");
        break;
    }
  }
  return given;
}

/// Every ~engine/<name> that is set, checked by the schema; the others keep the defaults of
/// ~engine/mode. Throws std::invalid_argument naming the parameter.
template <typename Handle>
EngineOptions readEngineParameters(const Handle& pnh)
{
  return makeEngineOptions(readOptionParameters(pnh, "engine", engineOptionSchema(), "engine"),
                           [](const EngineOptionSpec& spec)
                           { return "parameter ~engine/" + spec.name; });
}

/// Every ~alignment/<name> that is set, checked by the schema; the others keep
/// GridAlignmentOptions' defaults. Throws std::invalid_argument naming the parameter.
template <typename Handle>
GridAlignmentOptions readAlignmentParameters(const Handle& pnh)
{
  return makeAlignmentOptions(
      readOptionParameters(pnh, "alignment", alignmentOptionSchema(), "alignment"),
      [](const AlignmentOptionSpec& spec) { return "parameter ~alignment/" + spec.name; });
}

}  // namespace wifi_map_merge::merger
