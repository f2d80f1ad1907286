// The options of a schema (core/option_schema.h) on a command line: `--<prefix><name>` for
// each (`--<prefix><name>` / `--no-<prefix><name>` for an on/off one), with the schema's help,
// range and default in --help. Used by EngineArguments (engine_options.h) and
// AlignmentArguments (grid_alignment_tool.h).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "wifi_map_merge/core/option_schema.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
/// An option to declare and the value it has when not given.
struct DeclaredOption
{
  OptionRule rule;
  OptionValue initial;
};

/// Every entry of `schema` with its value in `defaults` (`without_get` for one with no field).
template <typename Options>
std::vector<DeclaredOption> declaredOptions(const std::vector<OptionSpec<Options>>& schema,
                                            const Options& defaults,
                                            const OptionValue& without_get = OptionValue())
{
  std::vector<DeclaredOption> declared;
  for (const OptionSpec<Options>& spec : schema)
    declared.push_back({spec, spec.get ? spec.get(defaults) : without_get});
  return declared;
}

class OptionArguments
{
 public:
  /// Declares every option on `cli`, which must outlive this.
  OptionArguments(CommandLine& cli, const std::string& prefix,
                  const std::vector<DeclaredOption>& options);
  /// After cli.parse(): the values given, by option name.
  OptionValues given() const;
  /// How the command line names an option in a message: "option --align-neighbours".
  std::string label(const OptionRule& rule) const;

 private:
  CommandLine& cli_;
  std::string prefix_;
  std::vector<OptionRule> rules_;
  // The values CLI11 writes into, one per option (a std::map never moves its values).
  std::map<std::string, bool> flags_;
  std::map<std::string, long> whole_;
  std::map<std::string, double> reals_;
  std::map<std::string, std::string> texts_;
};

}  // namespace tools
}  // namespace wifi_map_merge
