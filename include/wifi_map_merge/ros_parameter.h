// The strict reader of ~parameters shared by the nodes: an unset parameter takes its default,
// a value of the wrong type is an error naming the parameter (ros::NodeHandle::param would
// silently fall back to the default).
#pragma once

#include <ros/node_handle.h>

#include <stdexcept>
#include <string>

namespace wifi_map_merge
{
inline std::string typeName(const std::string&)
{
  return "a string";
}
inline std::string typeName(double)
{
  return "a number";
}
inline std::string typeName(int)
{
  return "an integer";
}
inline std::string typeName(bool)
{
  return "true or false";
}

/// A ~parameter, or `fallback` when unset; a value of the wrong type is an error, not ignored.
template <typename T>
T readParameter(const ros::NodeHandle& nh, const std::string& name, const T& fallback)
{
  if (!nh.hasParam(name)) return fallback;
  T value;
  if (!nh.getParam(name, value))
    throw std::invalid_argument("parameter ~" + name + " must be " + typeName(fallback));
  return value;
}

}  // namespace wifi_map_merge
