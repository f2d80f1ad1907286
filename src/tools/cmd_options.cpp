// `wmm options [--alignment] [--markdown]`: every engine option (core/engine_option_schema.h),
// or with --alignment every grid alignment option (core/alignment_option_schema.h), with its
// command-line and ROS names, type, default and range; --markdown prints the table that
// docs/merger.md holds (a test checks that they are equal).
#include <iostream>

#include "wifi_map_merge/core/alignment_option_schema.h"
#include "wifi_map_merge/core/engine_option_schema.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
template <typename Options, typename DefaultText>
void printOptions(const std::vector<OptionSpec<Options>>& schema, const std::string& cli_prefix,
                  const std::string& ros_prefix, DefaultText default_text)
{
  for (const OptionSpec<Options>& spec : schema)
  {
    std::cout << "--" << cli_prefix << spec.cliName() << " / " << ros_prefix << spec.name << " ("
              << spec.typeName() << ", default " << default_text(spec);
    if (!spec.allowedText().empty()) std::cout << "; " << spec.allowedText();
    std::cout << "): " << spec.help << "\n";
  }
}

int runOptions(const CommandArgs& args)
{
  CommandLine cli("options",
                  "The engine's options: `wmm merge --<name>` and the merger's "
                  "~engine/<name> ROS parameters, declared once; with --alignment the grid "
                  "alignment's: `wmm align --align-<name>` and ~alignment/<name>.");
  bool markdown = false, alignment = false;
  cli.flag("--markdown", markdown, "the Markdown table of docs/merger.md");
  cli.flag("--alignment", alignment, "the grid alignment's options instead of the engine's");
  if (!cli.parse(args)) return 0;
  if (markdown)
    std::cout << (alignment ? alignmentOptionsMarkdown() : engineOptionsMarkdown());
  else if (alignment)
    printOptions(alignmentOptionSchema(), kAlignmentCliPrefix, "~alignment/",
                 alignmentOptionDefaultText);
  else
    printOptions(engineOptionSchema(), "", "~engine/", engineOptionDefaultText);
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("options",
                     "the engine's (or --alignment: the grid alignment's) options, their ROS "
                     "parameters and defaults",
                     runOptions);

}  // namespace tools
}  // namespace wifi_map_merge
