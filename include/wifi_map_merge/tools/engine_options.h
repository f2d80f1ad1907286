// The engine's options on the command line of every command that merges, declared from the
// one schema of core/engine_option_schema.h: `--<name>` for each (`--<name>` / `--no-<name>`
// for an on/off one), the same names, defaults and checks as the merger's ~engine/<name>.
#pragma once

#include <map>
#include <string>

#include "wifi_map_merge/core/engine_option_schema.h"
#include "wifi_map_merge/tools/command.h"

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
  CommandLine& cli_;
  // The values CLI11 writes into, one per option (a std::map never moves its values).
  std::map<std::string, bool> flags_;
  std::map<std::string, long> whole_;
  std::map<std::string, double> reals_;
  std::map<std::string, std::string> texts_;
};

/// `args` (engine options only) as `wmm merge` reads them; for tests and `wmm options`.
EngineOptions engineOptionsFromArguments(const CommandArgs& args);

}  // namespace tools
}  // namespace wifi_map_merge
