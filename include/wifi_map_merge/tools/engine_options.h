// The engine's options on the command line of every command that merges, declared from the
// one schema of core/engine_option_schema.h: `--<name>` for each (`--<name>` / `--no-<name>`
// for an on/off one), the same names, defaults and checks as the merger's ~engine/<name>.
#pragma once

#include "wifi_map_merge/core/engine_option_schema.h"
#include "wifi_map_merge/tools/command.h"
#include "wifi_map_merge/tools/option_arguments.h"

namespace wifi_map_merge
{
namespace tools
{
class EngineArguments
{
 public:
  /// Declares every engine option on `cli`, which must outlive this.
  explicit EngineArguments(CommandLine& cli);
  /// After cli.parse(): the values given, by option name.
  EngineOptionValues given() const;
  /// After cli.parse(): the options of --mode with the values given. Throws
  /// std::invalid_argument naming the option (`option --k must be >= 1, got 0`).
  EngineOptions options() const;

 private:
  OptionArguments arguments_;
};

/// `args` (engine options only) as `wmm merge` reads them; for tests and `wmm options`.
EngineOptions engineOptionsFromArguments(const CommandArgs& args);

}  // namespace tools
}  // namespace wifi_map_merge
