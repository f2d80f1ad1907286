// The lines of a doc file between a start marker's line and an end marker: the generated
// tables the option-schema tests compare with their generators' output.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace wifi_map_merge
{
namespace test
{
/// The text after the line holding `start` up to `end`, in WMM_SOURCE_DIR/`doc`; "" when a
/// marker is missing.
inline std::string docSection(const std::string& doc, const std::string& start,
                              const std::string& end)
{
  std::ifstream file(std::string(WMM_SOURCE_DIR) + "/" + doc);
  std::stringstream text;
  text << file.rdbuf();
  const std::string all = text.str();
  const std::size_t from = all.find(start);
  const std::size_t to = all.find(end);
  if (from == std::string::npos || to == std::string::npos || to < from) return "";
  const std::size_t first = all.find('\n', from) + 1;
  return all.substr(first, to - first);
}
}  // namespace test
}  // namespace wifi_map_merge
