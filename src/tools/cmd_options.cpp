// `wmm options [--markdown]`: every engine option (core/engine_option_schema.h) with its
// command-line and ROS names, type, default and range; --markdown prints the table that
// docs/merger.md holds (a test checks that they are equal).
#include <iostream>

#include "wifi_map_merge/core/engine_option_schema.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
int runOptions(const CommandArgs& args)
{
  CommandLine cli("options",
                  "The engine's options: `wmm merge --<name>` and the merger's "
                  "~engine/<name> ROS parameters, declared once.");
  bool markdown = false;
  cli.flag("--markdown", markdown, "the Markdown table of docs/merger.md");
  if (!cli.parse(args)) return 0;
  if (markdown)
  {
    std::cout << engineOptionsMarkdown();
    return 0;
  }
  for (const EngineOptionSpec& spec : engineOptionSchema())
  {
    std::cout << "--" << spec.cliName() << " / ~engine/" << spec.name << " (" << spec.typeName()
              << ", default " << engineOptionDefaultText(spec);
    if (!spec.allowedText().empty()) std::cout << "; " << spec.allowedText();
    std::cout << "): " << spec.help << "\n";
  }
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("options", "the engine's options, their ROS parameters and defaults",
                     runOptions);

}  // namespace tools
}  // namespace wifi_map_merge
