// The machinery of an options schema: each user-facing option of a set of options (a struct
// such as EngineOptions or GridAlignmentOptions) declared once with its name, type, range,
// help and how to read and write it. The engine's (engine_option_schema.h) and the grid
// alignment's (alignment_option_schema.h) schemas are lists of OptionSpec; the command line
// (tools/option_arguments.h), the merger's ROS parameters (merger/engine_parameters.h) and the
// docs tables read those lists, so that the front ends cannot drift apart.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace wifi_map_merge
{
enum class OptionType
{
  kBool,    ///< on/off: `--<name>` / `--no-<name>`, a ROS bool
  kInt,     ///< a whole number
  kReal,    ///< a number
  kChoice,  ///< one of `choices`
  kFile,    ///< a file path; empty: none (a path given must exist)
};

using OptionValue = std::variant<bool, long, double, std::string>;
/// Values by option name, as a reader got them; options not given keep their defaults.
using OptionValues = std::map<std::string, OptionValue>;

/// What an option is, without the options struct it belongs to.
struct OptionRule
{
  std::string name;  ///< snake_case; the CLI spells it with '-' instead of '_'
  OptionType type = OptionType::kReal;
  std::string help;
  std::vector<std::string> choices;  ///< kChoice: the allowed values
  double min = -1e300;               ///< kInt, kReal: the smallest value allowed...
  double max = 1e300;                ///< ... and the largest
  bool min_open = false;             ///< min itself excluded
  bool max_open = false;             ///< max itself excluded
  /// kBool: an older command-line flag that sets it false, kept because scripts use it.
  std::string cli_false_alias;

  std::string cliName() const;      ///< "occ-params" for occ_params
  std::string typeName() const;     ///< "bool", "int", "real", "choice", "file"
  std::string allowedText() const;  ///< "> 0", "[0, 1)", "gmm, knn", ... ("" when any)
};

/// An option of the options struct `Options`, with its value in a set of options.
template <typename Options>
struct OptionSpec : OptionRule
{
  /// Empty for an option that is no field (the engine's `mode`, which picks the defaults).
  std::function<OptionValue(const Options&)> get;
  std::function<void(Options&, const OptionValue&)> set;
};

/// How a reader names an option in its messages: "option --occ-params", "parameter ~engine/k".
template <typename Options>
using OptionLabel = std::function<std::string(const OptionSpec<Options>&)>;

/// Throws std::invalid_argument "<label> must be ..., got ..." for a value of the wrong type,
/// outside the range, not among the choices, or a file that does not exist.
void checkOptionValue(const OptionRule& rule, const OptionValue& value, const std::string& label);

/// A value as a user writes it: true, 3, 0.5, svm, "" for an empty string.
std::string formatOptionValue(const OptionValue& value);

/// One row of a docs table: | cli | `ros_prefix/name` | type | default | allowed | help |.
std::string optionMarkdownRow(const OptionRule& rule, const std::string& cli_prefix,
                              const std::string& ros_prefix, const std::string& default_text);

/// The entry named `name`; throws std::out_of_range "no <kind> option '<name>'".
template <typename Options>
const OptionSpec<Options>& findOption(const std::vector<OptionSpec<Options>>& schema,
                                      const std::string& name, const std::string& kind)
{
  for (const OptionSpec<Options>& spec : schema)
    if (spec.name == name) return spec;
  throw std::out_of_range("no " + kind + " option '" + name + "'");
}

/// Every given value of `schema` checked and written into `options`; a bad value throws
/// std::invalid_argument naming it with `label`, a name not declared std::out_of_range.
template <typename Options>
void applyOptionValues(const std::vector<OptionSpec<Options>>& schema, const OptionValues& given,
                       const OptionLabel<Options>& label, const std::string& kind, Options& options)
{
  for (const auto& entry : given) findOption(schema, entry.first, kind);
  for (const OptionSpec<Options>& spec : schema)
  {
    const auto value = given.find(spec.name);
    if (value == given.end() || !spec.set) continue;
    checkOptionValue(spec, value->second, label(spec));
    spec.set(options, value->second);
  }
}

/// Helpers to declare the entries of a schema (engine_option_schema.cpp,
/// alignment_option_schema.cpp): an entry reading and writing one field through `access`.
namespace option_fields
{
inline OptionValue toValue(bool v)
{
  return v;
}
inline OptionValue toValue(int v)
{
  return static_cast<long>(v);
}
inline OptionValue toValue(std::size_t v)
{
  return static_cast<long>(v);
}
inline OptionValue toValue(double v)
{
  return v;
}
inline OptionValue toValue(const std::string& v)
{
  return v;
}

inline void fromValue(const OptionValue& v, bool& field)
{
  field = std::get<bool>(v);
}
inline void fromValue(const OptionValue& v, int& field)
{
  field = static_cast<int>(std::get<long>(v));
}
inline void fromValue(const OptionValue& v, std::size_t& field)
{
  field = static_cast<std::size_t>(std::get<long>(v));
}
inline void fromValue(const OptionValue& v, double& field)
{
  field = std::holds_alternative<long>(v) ? static_cast<double>(std::get<long>(v))
                                          : std::get<double>(v);
}
inline void fromValue(const OptionValue& v, std::string& field)
{
  field = std::get<std::string>(v);
}

/// `access(options)` returns a reference to the field.
template <typename Options, typename Access>
OptionSpec<Options> field(const std::string& name, OptionType type, const std::string& help,
                          Access access)
{
  OptionSpec<Options> spec;
  spec.name = name;
  spec.type = type;
  spec.help = help;
  spec.get = [access](const Options& o) { return toValue(access(const_cast<Options&>(o))); };
  spec.set = [access](Options& o, const OptionValue& v) { fromValue(v, access(o)); };
  return spec;
}

template <typename Options>
OptionSpec<Options> range(OptionSpec<Options> spec, double min, bool min_open, double max = 1e300,
                          bool max_open = false)
{
  spec.min = min;
  spec.min_open = min_open;
  spec.max = max;
  spec.max_open = max_open;
  return spec;
}

template <typename Options>
OptionSpec<Options> choices(OptionSpec<Options> spec, std::vector<std::string> values)
{
  spec.choices = std::move(values);
  return spec;
}
}  // namespace option_fields

}  // namespace wifi_map_merge
