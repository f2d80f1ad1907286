// Shared by the tests of the merger's ~engine and ~alignment parameters: a fake parameter
// server with ros::NodeHandle's interface, and for each option of a schema a value that is not
// its default, written as a ROS parameter and as command-line arguments.
#pragma once

#include <XmlRpcValue.h>

#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "wifi_map_merge/core/option_schema.h"

namespace wifi_map_merge::merger::test
{
/// Parameters by their names relative to the node ("engine/k"), as a private NodeHandle
/// sees them; a name that is a prefix ("engine") reads as the dictionary of its children.
class FakeParameters
{
 public:
  void set(const std::string& name, XmlRpc::XmlRpcValue value) { values_[name] = value; }

  bool hasParam(const std::string& name) const
  {
    for (const auto& [key, value] : values_)
      if (key == name || key.rfind(name + "/", 0) == 0) return true;
    return false;
  }

  bool getParam(const std::string& name, XmlRpc::XmlRpcValue& out) const
  {
    const auto exact = values_.find(name);
    if (exact != values_.end())
    {
      out = exact->second;
      return true;
    }
    XmlRpc::XmlRpcValue children;
    for (const auto& [key, value] : values_)
      if (key.rfind(name + "/", 0) == 0) children[key.substr(name.size() + 1)] = value;
    out = children;
    return children.valid();
  }

 private:
  std::map<std::string, XmlRpc::XmlRpcValue> values_;
};

/// A value of `spec` that is not `fallback`, its default: the other boolean, the next integer,
/// a number between the default and the top of the range, another choice, `file`.
inline OptionValue otherValue(const OptionRule& spec, const OptionValue& fallback,
                              const std::string& file)
{
  switch (spec.type)
  {
    case OptionType::kBool:
      return !std::get<bool>(fallback);
    case OptionType::kInt:
      return std::get<long>(fallback) + 1;
    case OptionType::kReal:
    {
      const double d = std::get<double>(fallback);
      return spec.max < 1e300 ? (d + spec.max) / 2 : d + 0.75;
    }
    case OptionType::kChoice:
      for (const std::string& choice : spec.choices)
        if (OptionValue(choice) != fallback) return choice;
      break;
    case OptionType::kFile:
      return file;
  }
  return fallback;
}

inline std::string exact(double value)
{
  std::ostringstream text;
  text << std::setprecision(17) << value;
  return text.str();
}

inline XmlRpc::XmlRpcValue toXmlRpc(const OptionValue& value)
{
  if (const bool* b = std::get_if<bool>(&value)) return XmlRpc::XmlRpcValue(*b);
  if (const long* l = std::get_if<long>(&value)) return XmlRpc::XmlRpcValue(static_cast<int>(*l));
  if (const double* d = std::get_if<double>(&value)) return XmlRpc::XmlRpcValue(*d);
  return XmlRpc::XmlRpcValue(std::get<std::string>(value));
}

/// The value on a command line that spells the option `--<prefix><cli name>`.
inline std::vector<std::string> toArguments(const OptionRule& spec, const OptionValue& value,
                                            const std::string& prefix = "")
{
  const std::string name = "--" + prefix + spec.cliName();
  if (const bool* b = std::get_if<bool>(&value))
    return {*b ? name : "--no-" + prefix + spec.cliName()};
  if (const long* l = std::get_if<long>(&value)) return {name, std::to_string(*l)};
  if (const double* d = std::get_if<double>(&value)) return {name, exact(*d)};
  return {name, std::get<std::string>(value)};
}

}  // namespace wifi_map_merge::merger::test
