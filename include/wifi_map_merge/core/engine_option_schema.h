// Every option of the engine (EngineOptions) declared once: name, type, default, range, help.
// The command line (`wmm merge --<name>`, src/tools/engine_options.cpp), the merger's ROS
// parameters (`~engine/<name>`, src/merger/engine_parameters.h) and the table of
// docs/merger.md (`wmm options --markdown`) are all derived from this one list, so that they
// cannot drift apart: same names, same polarity, same defaults, same checks.
#pragma once

#include <string>
#include <vector>

#include "wifi_map_merge/core/grid_model.h"
#include "wifi_map_merge/core/option_schema.h"

namespace wifi_map_merge
{
using EngineOptionType = OptionType;
using EngineOptionValue = OptionValue;
using EngineOptionValues = OptionValues;
/// An engine option (option_schema.h); `get` and `set` are empty for `mode`, which picks the
/// defaults.
using EngineOptionSpec = OptionSpec<EngineOptions>;
using EngineOptionLabel = OptionLabel<EngineOptions>;

/// The name of the option that picks the defaults of the others ("paper" or "improved").
constexpr const char* kEngineModeOption = "mode";

/// Every engine option, `mode` first.
const std::vector<EngineOptionSpec>& engineOptionSchema();
/// The entry named `name`; throws std::out_of_range when there is none.
const EngineOptionSpec& engineOption(const std::string& name);

/// The defaults of the given mode (improved when not given) with every given value checked and
/// applied, then EngineOptions::validate(); a bad value throws std::invalid_argument naming it
/// with `label`. Both readers end here, so the same values give the same options.
EngineOptions makeEngineOptions(const EngineOptionValues& given, const EngineOptionLabel& label);

/// The default of each option (improved mode), as formatOptionValue writes it.
std::string engineOptionDefaultText(const EngineOptionSpec& spec);

/// The Markdown table of every option (docs/merger.md holds a copy; a test compares them).
std::string engineOptionsMarkdown();

}  // namespace wifi_map_merge
