// The machinery shared by the options schemas (option_schema.h).
#include "wifi_map_merge/core/option_schema.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace wifi_map_merge
{
namespace
{
using Type = OptionType;

std::string number(double value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}

bool isNumber(const OptionValue& value)
{
  return std::holds_alternative<long>(value) || std::holds_alternative<double>(value);
}

double asNumber(const OptionValue& value)
{
  return std::holds_alternative<long>(value) ? static_cast<double>(std::get<long>(value))
                                             : std::get<double>(value);
}

bool inRange(const OptionRule& rule, double v)
{
  const bool above = rule.min_open ? v > rule.min : v >= rule.min;
  const bool below = rule.max_open ? v < rule.max : v <= rule.max;
  return std::isfinite(v) && above && below;
}

std::string joined(const std::vector<std::string>& words, const std::string& separator)
{
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : separator) + word;
  return text;
}
}  // namespace

std::string OptionRule::cliName() const
{
  std::string cli = name;
  std::replace(cli.begin(), cli.end(), '_', '-');
  return cli;
}

std::string OptionRule::typeName() const
{
  switch (type)
  {
    case Type::kBool:
      return "bool";
    case Type::kInt:
      return "int";
    case Type::kReal:
      return "real";
    case Type::kChoice:
      return "choice";
    case Type::kFile:
      return "file";
  }
  return "";
}

std::string OptionRule::allowedText() const
{
  if (type == Type::kChoice) return joined(choices, ", ");
  if (type != Type::kInt && type != Type::kReal) return "";
  const bool has_max = max < 1e300;
  if (!has_max) return std::string(min_open ? "> " : ">= ") + number(min);
  return (min_open ? "(" : "[") + number(min) + ", " + number(max) + (max_open ? ")" : "]");
}

void checkOptionValue(const OptionRule& rule, const OptionValue& value, const std::string& label)
{
  const std::string got = ", got " + formatOptionValue(value);
  switch (rule.type)
  {
    case Type::kBool:
      if (!std::holds_alternative<bool>(value))
        throw std::invalid_argument(label + " must be true or false" + got);
      return;
    case Type::kInt:
    case Type::kReal:
      if (!isNumber(value) || (rule.type == Type::kInt && !std::holds_alternative<long>(value)))
        throw std::invalid_argument(
            label + " must be " + (rule.type == Type::kInt ? "a whole number" : "a number") + got);
      if (!inRange(rule, asNumber(value)))
        throw std::invalid_argument(label + " must be " + rule.allowedText() + got);
      return;
    case Type::kChoice:
    case Type::kFile:
      break;
  }
  if (!std::holds_alternative<std::string>(value))
    throw std::invalid_argument(label + " must be a string" + got);
  const std::string& text = std::get<std::string>(value);
  if (rule.type == Type::kChoice &&
      std::find(rule.choices.begin(), rule.choices.end(), text) == rule.choices.end())
    throw std::invalid_argument(label + " must be one of " + rule.allowedText() + got);
  // A given file that is not there is an error here, not a silent fallback to the defaults.
  if (rule.type == Type::kFile && !text.empty() && !std::filesystem::is_regular_file(text))
    throw std::invalid_argument(label + ": no such file '" + text + "'");
}

std::string formatOptionValue(const OptionValue& value)
{
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const long* l = std::get_if<long>(&value)) return std::to_string(*l);
  if (const double* d = std::get_if<double>(&value)) return number(*d);
  const std::string& text = std::get<std::string>(value);
  return text.empty() ? "\"\"" : text;
}

std::string optionMarkdownRow(const OptionRule& rule, const std::string& cli_prefix,
                              const std::string& ros_prefix, const std::string& default_text)
{
  std::string cli = "`--" + cli_prefix + rule.cliName() + "`";
  if (rule.type == Type::kBool) cli += ", `--no-" + cli_prefix + rule.cliName() + "`";
  if (!rule.cli_false_alias.empty()) cli += " (`--" + rule.cli_false_alias + "`: off)";
  return "| " + cli + " | `" + ros_prefix + rule.name + "` | " + rule.typeName() + " | " +
         default_text + " | " + rule.allowedText() + " | " + rule.help + " |\n";
}

}  // namespace wifi_map_merge
