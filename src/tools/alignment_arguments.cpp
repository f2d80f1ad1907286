// The alignment's options on a command line (grid_alignment_tool.h), from the one schema of
// core/alignment_option_schema.h.
#include <stdexcept>

#include "wifi_map_merge/tools/grid_alignment_tool.h"

namespace wifi_map_merge
{
namespace tools
{
AlignmentArguments::AlignmentArguments(CommandLine& cli)
    : arguments_(cli, kAlignmentCliPrefix,
                 declaredOptions(alignmentOptionSchema(), GridAlignmentOptions())),
      seed_(static_cast<long>(GridAlignmentOptions().seed))
{
  cli.option("--root", root_, "the map the others are put in (default: the best connected)");
  cli.flag("--no-grid-refine", no_grid_refine_, "keep the WiFi estimate (no ICP on the grids)");
  if (!cli.declared("--seed")) cli.option("--seed", seed_, "seed of the RANSAC");
}

GridAlignmentOptions AlignmentArguments::options() const
{
  GridAlignmentOptions o = makeAlignmentOptions(
      given(), [this](const AlignmentOptionSpec& spec) { return arguments_.label(spec); });
  if (seed_ < 0) throw std::invalid_argument("option --seed must not be negative");
  o.seed = static_cast<std::uint64_t>(seed_);
  return o;
}

GridAlignmentOptions alignmentOptionsFromArguments(const CommandArgs& args)
{
  CommandLine cli("align", "the alignment's options");
  const AlignmentArguments alignment(cli);
  cli.parse(args);
  return alignment.options();
}

}  // namespace tools
}  // namespace wifi_map_merge
