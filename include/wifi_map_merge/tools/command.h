// Sub-commands of the offline `wmm` tool. Each lives in its own src/tools/cmd_*.cpp and
// registers itself, so components add commands without touching a shared list.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace wifi_map_merge
{
namespace tools
{
using CommandArgs = std::vector<std::string>;  ///< arguments after the command's name
using CommandFunction = std::function<int(const CommandArgs&)>;

struct Command
{
  std::string summary;  ///< one line for `wmm --help`
  CommandFunction run;  ///< returns the process exit status
};

std::map<std::string, Command>& commandRegistry();

struct CommandRegistrar
{
  CommandRegistrar(const std::string& name, const std::string& summary, CommandFunction run)
  {
    commandRegistry()[name] = Command{summary, std::move(run)};
  }
};

/// Small option parser shared by the commands: `--name value` and `--flag`.
class OptionParser
{
public:
  explicit OptionParser(const CommandArgs& args);
  /// Positional arguments, in order.
  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const;
  std::string get(const std::string& name, const std::string& fallback) const;
  /// Throws std::invalid_argument naming the option when the value is not a number.
  double getDouble(const std::string& name, double fallback) const;
  long getInt(const std::string& name, long fallback) const;

private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> options_;
};

}  // namespace tools
}  // namespace wifi_map_merge

#define WMM_REGISTER_COMMAND(name, summary, function) \
  static ::wifi_map_merge::tools::CommandRegistrar wmm_command_registrar_##function(name, summary, function)
