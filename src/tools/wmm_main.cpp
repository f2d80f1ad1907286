// `wmm COMMAND ...`: the offline tool. Commands register themselves (tools/command.h).
#include <exception>
#include <iostream>
#include <stdexcept>

#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
std::map<std::string, Command>& commandRegistry()
{
  static std::map<std::string, Command> registry;
  return registry;
}

OptionParser::OptionParser(const CommandArgs& args)
{
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& arg = args[i];
    if (arg.rfind("--", 0) != 0 || arg.size() == 2)
    {
      positional_.push_back(arg);
      continue;
    }
    const std::string name = arg.substr(2);
    const bool has_value = i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0;
    options_[name] = has_value ? args[++i] : "";
  }
}

bool OptionParser::has(const std::string& name) const { return options_.count(name) > 0; }

std::string OptionParser::get(const std::string& name, const std::string& fallback) const
{
  const auto it = options_.find(name);
  return it == options_.end() ? fallback : it->second;
}

double OptionParser::getDouble(const std::string& name, double fallback) const
{
  const auto it = options_.find(name);
  if (it == options_.end()) return fallback;
  try
  {
    std::size_t used = 0;
    const double value = std::stod(it->second, &used);
    if (used == it->second.size()) return value;
  }
  catch (const std::exception&)
  {
  }
  throw std::invalid_argument("option --" + name + " needs a number, got '" + it->second + "'");
}

long OptionParser::getInt(const std::string& name, long fallback) const
{
  const double value = getDouble(name, static_cast<double>(fallback));
  if (value != static_cast<double>(static_cast<long>(value)))
    throw std::invalid_argument("option --" + name + " needs a whole number");
  return static_cast<long>(value);
}

}  // namespace tools
}  // namespace wifi_map_merge

namespace
{
void printUsage(std::ostream& out)
{
  out << "usage: wmm COMMAND [ARGS...]\n\ncommands:\n";
  for (const auto& [name, command] : wifi_map_merge::tools::commandRegistry())
    out << "  " << name << std::string(name.size() < 12 ? 12 - name.size() : 1, ' ')
        << command.summary << "\n";
}
}  // namespace

int main(int argc, char** argv)
{
  using wifi_map_merge::tools::commandRegistry;
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")
  {
    printUsage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  const auto it = commandRegistry().find(argv[1]);
  if (it == commandRegistry().end())
  {
    std::cerr << "wmm: unknown command '" << argv[1] << "'\n";
    printUsage(std::cerr);
    return 2;
  }
  try
  {
    return it->second.run(wifi_map_merge::tools::CommandArgs(argv + 2, argv + argc));
  }
  catch (const std::exception& error)
  {
    std::cerr << "wmm " << argv[1] << ": " << error.what() << "\n";
    return 1;
  }
}
