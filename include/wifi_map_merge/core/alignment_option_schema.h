// The user-facing options of the grid-to-grid alignment (GridAlignmentOptions) declared once,
// as the engine's are (option_schema.h): `wmm align --align-<name>` (and `wmm merge
// --transforms`), the merger's `~alignment/<name>` ROS parameters and the table of
// docs/merger.md (`wmm options --alignment --markdown`) all come from this one list. The RANSAC
// seed, --root and --no-grid-refine are the command line's own (src/tools/cmd_align.cpp).
#pragma once

#include <string>
#include <vector>

#include "wifi_map_merge/core/grid_alignment.h"
#include "wifi_map_merge/core/option_schema.h"

namespace wifi_map_merge
{
using AlignmentOptionSpec = OptionSpec<GridAlignmentOptions>;
using AlignmentOptionLabel = OptionLabel<GridAlignmentOptions>;

/// The command line spells an option `--align-<cliName()>`.
constexpr const char* kAlignmentCliPrefix = "align-";

/// Every alignment option.
const std::vector<AlignmentOptionSpec>& alignmentOptionSchema();
/// The entry named `name`; throws std::out_of_range when there is none.
const AlignmentOptionSpec& alignmentOption(const std::string& name);

/// GridAlignmentOptions() with every given value checked and applied; a bad value throws
/// std::invalid_argument naming it with `label`. Every reader ends here.
GridAlignmentOptions makeAlignmentOptions(const OptionValues& given,
                                          const AlignmentOptionLabel& label);

/// The default of an option, as formatOptionValue writes it.
std::string alignmentOptionDefaultText(const AlignmentOptionSpec& spec);

/// The Markdown table of every option (docs/merger.md holds a copy; a test compares them).
std::string alignmentOptionsMarkdown();

}  // namespace wifi_map_merge
