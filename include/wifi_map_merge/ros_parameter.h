// The strict reader of ~parameters shared by the nodes: an unset parameter takes its default,
// a value of the wrong type is an error naming the parameter (ros::NodeHandle::param would
// silently fall back to the default), and the range-checked variants name it too.
// The handle is a template parameter so that the readers can be tested on a fake parameter
// server (anything with hasParam and getParam(name, XmlRpc::XmlRpcValue&), like
// ros::NodeHandle).
#pragma once

#include <ros/node_handle.h>

#include <cmath>
#include <sstream>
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

namespace detail
{
// The value as T when it has T's type: stricter than ros::NodeHandle::getParam, which rounds a
// double given for an integer. An integer is a fine number, though.
inline bool fromXmlRpc(XmlRpc::XmlRpcValue& v, std::string& out)
{
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString) return false;
  out = static_cast<std::string>(v);
  return true;
}
inline bool fromXmlRpc(XmlRpc::XmlRpcValue& v, double& out)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    out = static_cast<int>(v);
  else if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    out = static_cast<double>(v);
  else
    return false;
  return true;
}
inline bool fromXmlRpc(XmlRpc::XmlRpcValue& v, int& out)
{
  if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) return false;
  out = static_cast<int>(v);
  return true;
}
inline bool fromXmlRpc(XmlRpc::XmlRpcValue& v, bool& out)
{
  if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) return false;
  out = static_cast<bool>(v);
  return true;
}
}  // namespace detail

/// A ~parameter, or `fallback` when unset; a value of the wrong type is an error, not ignored.
template <typename T, typename Handle = ros::NodeHandle>
T readParameter(const Handle& nh, const std::string& name, const T& fallback)
{
  if (!nh.hasParam(name)) return fallback;
  XmlRpc::XmlRpcValue raw;
  T value;
  if (!nh.getParam(name, raw) || !detail::fromXmlRpc(raw, value))
    throw std::invalid_argument("parameter ~" + name + " must be " + typeName(fallback));
  return value;
}

/// The error for a ~parameter out of its range: "parameter ~name: must be a number > 0, got -1".
template <typename T>
std::invalid_argument parameterOutOfRange(const std::string& name, const std::string& range,
                                          const T& value)
{
  std::ostringstream text;
  text << "parameter ~" << name << ": must be " << typeName(value) << " " << range << ", got "
       << value;
  return std::invalid_argument(text.str());
}

/// A number ~parameter (int or double) of at least `min` (above it when `min_excluded`);
/// a double must also be finite.
template <typename T, typename Handle = ros::NodeHandle>
T readParameterAtLeast(const Handle& nh, const std::string& name, const T& fallback, const T& min,
                       bool min_excluded = false)
{
  const T value = readParameter<T>(nh, name, fallback);
  const bool ok =
      std::isfinite(static_cast<double>(value)) && (min_excluded ? value > min : value >= min);
  if (!ok)
  {
    std::ostringstream range;
    range << (min_excluded ? "> " : ">= ") << min;
    throw parameterOutOfRange(name, range.str(), value);
  }
  return value;
}

/// A number ~parameter in [min, max].
template <typename T, typename Handle = ros::NodeHandle>
T readParameterInRange(const Handle& nh, const std::string& name, const T& fallback, const T& min,
                       const T& max)
{
  const T value = readParameter<T>(nh, name, fallback);
  if (!(std::isfinite(static_cast<double>(value)) && value >= min && value <= max))
  {
    std::ostringstream range;
    range << "in [" << min << ", " << max << "]";
    throw parameterOutOfRange(name, range.str(), value);
  }
  return value;
}

/// A string ~parameter that must not be empty.
template <typename Handle = ros::NodeHandle>
std::string readNonEmptyParameter(const Handle& nh, const std::string& name,
                                  const std::string& fallback)
{
  const std::string value = readParameter<std::string>(nh, name, fallback);
  if (value.empty()) throw std::invalid_argument("parameter ~" + name + " must not be empty");
  return value;
}

}  // namespace wifi_map_merge
