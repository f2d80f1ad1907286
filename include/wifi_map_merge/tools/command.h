// Sub-commands of the offline `wmm` tool. Each lives in its own src/tools/cmd_*.cpp and
// registers itself, so components add commands without touching a shared list.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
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

/// A command line that does not fit the command's declarations: `wmm` prints it with a
/// pointer to `wmm COMMAND --help` and exits with status 2.
struct UsageError : std::invalid_argument
{
  using std::invalid_argument::invalid_argument;
};

/// One command's options, declared once: the parser and the `--help` text both come from the
/// declarations. CLI11 behind it (src/tools/command_line.cpp; kept out of this header, which
/// every command includes): an unknown option is refused with the nearest declared one, a flag
/// takes no value, an option that needs a value refuses a missing or empty one.
class CommandLine
{
 public:
  /// `command`: "merge" (the usage line reads `wmm merge`); `description` heads --help.
  CommandLine(const std::string& command, const std::string& description);
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  /// Names: "--out" or "--out,-o". Values keep what they hold when the option is not given,
  /// and --help shows that as the default. `required`: the command cannot run without it.
  void option(const std::string& names, std::string& value, const std::string& help,
              bool required = false);
  void option(const std::string& names, double& value, const std::string& help);
  void option(const std::string& names, long& value, const std::string& help);
  void option(const std::string& names, int& value, const std::string& help);
  /// `--name` sets true; `negation` ("--no-name", may be empty) sets false. No value follows.
  void flag(const std::string& names, bool& value, const std::string& help,
            const std::string& negation = "");
  /// A positional argument, by its name in the usage line (DATASET_DIR).
  void positional(const std::string& name, std::string& value, const std::string& help,
                  bool required = true);
  /// Text after the options in --help.
  void footer(const std::string& text);

  /// Parses `args`. Returns false when --help was asked for (printed on stdout: exit 0);
  /// throws UsageError for anything the declarations do not allow.
  bool parse(const CommandArgs& args);
  /// Whether the option or positional (by any of its names) was on the command line.
  bool given(const std::string& name) const;
  /// Whether an option of that name is declared.
  bool declared(const std::string& name) const;
  std::string help() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tools
}  // namespace wifi_map_merge

#define WMM_REGISTER_COMMAND(name, summary, function)                                              \
  static ::wifi_map_merge::tools::CommandRegistrar wmm_command_registrar_##function(name, summary, \
                                                                                    function)
