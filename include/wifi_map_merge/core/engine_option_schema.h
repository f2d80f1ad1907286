// Every option of the engine (EngineOptions) declared once: name, type, default, range, help.
// The command line (`wmm merge --<name>`, src/tools/engine_options.cpp), the merger's ROS
// parameters (`~engine/<name>`, src/merger/engine_parameters.h) and the table of
// docs/merger.md (`wmm options --markdown`) are all derived from this one list, so that they
// cannot drift apart: same names, same polarity, same defaults, same checks.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "wifi_map_merge/core/grid_model.h"

namespace wifi_map_merge
{
enum class EngineOptionType
{
  kBool,    ///< on/off: `--<name>` / `--no-<name>`, a ROS bool
  kInt,     ///< a whole number
  kReal,    ///< a number
  kChoice,  ///< one of `choices`
  kFile,    ///< a file path; empty: none (a path given must exist)
};

using EngineOptionValue = std::variant<bool, long, double, std::string>;

struct EngineOptionSpec
{
  std::string name;  ///< snake_case; the CLI spells it with '-' instead of '_'
  EngineOptionType type = EngineOptionType::kReal;
  std::string help;
  std::vector<std::string> choices;  ///< kChoice: the allowed values
  double min = -1e300;               ///< kInt, kReal: the smallest value allowed...
  double max = 1e300;                ///< ... and the largest
  bool min_open = false;             ///< min itself excluded
  bool max_open = false;             ///< max itself excluded
  /// kBool: an older command-line flag that sets it false, kept because scripts use it.
  std::string cli_false_alias;
  /// The option's value in a set of options; empty for `mode`, which picks the defaults.
  std::function<EngineOptionValue(const EngineOptions&)> get;
  std::function<void(EngineOptions&, const EngineOptionValue&)> set;

  std::string cliName() const;      ///< "occ-params" for occ_params
  std::string typeName() const;     ///< "bool", "int", "real", "choice", "file"
  std::string allowedText() const;  ///< "> 0", "[0, 1)", "gmm, knn", ... ("" when any)
};

/// The name of the option that picks the defaults of the others ("paper" or "improved").
constexpr const char* kEngineModeOption = "mode";

/// Every engine option, `mode` first.
const std::vector<EngineOptionSpec>& engineOptionSchema();
/// The entry named `name`; throws std::out_of_range when there is none.
const EngineOptionSpec& engineOption(const std::string& name);

/// Values by option name, as a reader got them; options not given keep their defaults.
using EngineOptionValues = std::map<std::string, EngineOptionValue>;
/// How a reader names an option in its messages: "option --occ-params", "parameter ~engine/k".
using EngineOptionLabel = std::function<std::string(const EngineOptionSpec&)>;

/// Throws std::invalid_argument "<label> must be ..., got ..." for a value of the wrong type,
/// outside the range, not among the choices, or a file that does not exist.
void checkEngineOptionValue(const EngineOptionSpec& spec, const EngineOptionValue& value,
                            const std::string& label);

/// The defaults of the given mode (improved when not given) with every given value checked and
/// applied, then EngineOptions::validate(); a bad value throws std::invalid_argument naming it
/// with `label`. Both readers end here, so the same values give the same options.
EngineOptions makeEngineOptions(const EngineOptionValues& given, const EngineOptionLabel& label);

/// A value as a user writes it: true, 3, 0.5, svm, "" for an empty string.
std::string formatEngineOptionValue(const EngineOptionValue& value);
/// The default of each option (improved mode), as formatEngineOptionValue writes it.
std::string engineOptionDefaultText(const EngineOptionSpec& spec);

/// The Markdown table of every option (docs/merger.md holds a copy; a test compares them).
std::string engineOptionsMarkdown();

}  // namespace wifi_map_merge
