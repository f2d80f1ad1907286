// `wmm COMMAND ...`: the offline tool. Commands register themselves (tools/command.h).
#include <exception>
#include <iostream>
#include <stdexcept>

#include "wifi_map_merge/core/nearest_name.h"
#include "wifi_map_merge/tools/command.h"

namespace
{
void printUsage(std::ostream& out)
{
  out << "usage: wmm COMMAND [ARGS...]   (wmm COMMAND --help: the command's options)\n\n"
         "commands:\n";
  for (const auto& [name, command] : wifi_map_merge::tools::commandRegistry())
    out << "  " << name << std::string(name.size() < 12 ? 12 - name.size() : 1, ' ')
        << command.summary << "\n";
}

void refuseCommand(const std::string& name)
{
  std::vector<std::string> names;
  for (const auto& entry : wifi_map_merge::tools::commandRegistry()) names.push_back(entry.first);
  const std::string nearest = wifi_map_merge::nearestName(name, names);
  std::cerr << "wmm: unknown command '" << name << "'"
            << (nearest.empty() ? "" : "; did you mean '" + nearest + "'?") << "\n";
  printUsage(std::cerr);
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
    refuseCommand(argv[1]);
    return 2;
  }
  try
  {
    return it->second.run(wifi_map_merge::tools::CommandArgs(argv + 2, argv + argc));
  }
  catch (const wifi_map_merge::tools::UsageError& error)
  {
    std::cerr << "wmm " << argv[1] << ": " << error.what() << "\n(wmm " << argv[1]
              << " --help lists the options)\n";
    return 2;
  }
  catch (const std::exception& error)
  {
    std::cerr << "wmm " << argv[1] << ": " << error.what() << "\n";
    return 1;
  }
}
