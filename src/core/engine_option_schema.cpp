// The engine's options, declared once (engine_option_schema.h).
#include "wifi_map_merge/core/engine_option_schema.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace wifi_map_merge
{
namespace
{
using Type = EngineOptionType;

EngineOptionValue toValue(bool v)
{
  return v;
}
EngineOptionValue toValue(int v)
{
  return static_cast<long>(v);
}
EngineOptionValue toValue(std::size_t v)
{
  return static_cast<long>(v);
}
EngineOptionValue toValue(double v)
{
  return v;
}
EngineOptionValue toValue(const std::string& v)
{
  return v;
}

void fromValue(const EngineOptionValue& v, bool& field)
{
  field = std::get<bool>(v);
}
void fromValue(const EngineOptionValue& v, int& field)
{
  field = static_cast<int>(std::get<long>(v));
}
void fromValue(const EngineOptionValue& v, std::size_t& field)
{
  field = static_cast<std::size_t>(std::get<long>(v));
}
void fromValue(const EngineOptionValue& v, double& field)
{
  field = std::holds_alternative<long>(v) ? static_cast<double>(std::get<long>(v))
                                          : std::get<double>(v);
}
void fromValue(const EngineOptionValue& v, std::string& field)
{
  field = std::get<std::string>(v);
}

/// An entry reading and writing one field of EngineOptions through `access`.
template <typename Access>
EngineOptionSpec field(const std::string& name, Type type, const std::string& help, Access access)
{
  EngineOptionSpec spec;
  spec.name = name;
  spec.type = type;
  spec.help = help;
  spec.get = [access](const EngineOptions& e)
  { return toValue(access(const_cast<EngineOptions&>(e))); };
  spec.set = [access](EngineOptions& e, const EngineOptionValue& v) { fromValue(v, access(e)); };
  return spec;
}

EngineOptionSpec range(EngineOptionSpec spec, double min, bool min_open, double max = 1e300,
                       bool max_open = false)
{
  spec.min = min;
  spec.min_open = min_open;
  spec.max = max;
  spec.max_open = max_open;
  return spec;
}

EngineOptionSpec choices(EngineOptionSpec spec, std::vector<std::string> values)
{
  spec.choices = std::move(values);
  return spec;
}

EngineOptionSpec modeOption()
{
  EngineOptionSpec mode;
  mode.name = kEngineModeOption;
  mode.type = Type::kChoice;
  mode.choices = {"paper", "improved"};
  mode.help =
      "the defaults of every other option: improved (this package's pipeline) or paper (dBm "
      "features, one-class SVM, no card offset, no new-access-point rule, deficit, dispersion "
      "or smoothing, distance_power 0, refine_method mixture, dbm_neighbours off)";
  return mode;
}

EngineOptionSpec seedOption()
{
  EngineOptionSpec seed = range(field("seed", Type::kInt, "seed of the forest and the clustering",
                                      [](EngineOptions& e) -> int& { return e.forest.seed; }),
                                0.0, false);
  const auto set_forest = seed.set;
  seed.set = [set_forest](EngineOptions& e, const EngineOptionValue& v)
  {
    set_forest(e, v);
    e.clustering.seed = static_cast<unsigned>(std::get<long>(v));
  };
  return seed;
}

/// The feature representation, an enum, by its name.
EngineOptionSpec reprOption()
{
  EngineOptionSpec repr;
  repr.name = "repr";
  repr.type = Type::kChoice;
  repr.choices = {"dbm", "powed"};
  repr.help = "features: dbm (the paper's) or powed (weak, unstable readings weigh less)";
  repr.get = [](const EngineOptions& e) -> EngineOptionValue
  { return std::string(e.features.representation == Representation::kDbm ? "dbm" : "powed"); };
  repr.set = [](EngineOptions& e, const EngineOptionValue& v)
  { e.features.representation = parseRepresentation(std::get<std::string>(v)); };
  return repr;
}

std::vector<EngineOptionSpec> modelOptions()
{
  std::vector<std::string> occ = {"calibrated"};
  for (const std::string& name : oneClassClassifierNames()) occ.push_back(name);
  return {
      modeOption(),
      choices(field("occ", Type::kChoice,
                    "the overlap decision: calibrated (distance and excess scores calibrated on "
                    "the grid map) or a one-class classifier of the paper",
                    [](EngineOptions& e) -> std::string& { return e.overlap.method; }),
              occ),
      field("occ_params", Type::kFile,
            "the one-class classifiers' parameters (`wmm tune --out FILE`); empty: built-in "
            "defaults that follow the data's scale",
            [](EngineOptions& e) -> std::string& { return e.overlap.parameters_file; }),
      seedOption(),
      range(field("trees", Type::kInt, "trees of the random forest",
                  [](EngineOptions& e) -> int& { return e.forest.trees; }),
            1.0, false),
      range(field("d_max", Type::kReal, "metres: largest diameter of a position cluster",
                  [](EngineOptions& e) -> double& { return e.clustering.max_diameter; }),
            0.0, true),
      range(field("s_min", Type::kInt, "scans: smallest position cluster",
                  [](EngineOptions& e) -> std::size_t& { return e.clustering.min_size; }),
            1.0, false),
      reprOption(),
  };
}

std::vector<EngineOptionSpec> placementOptions()
{
  return {
      range(
          field("sigma", Type::kReal, "metres: the mixture's spread; 0: from the clusters' spacing",
                [](EngineOptions& e) -> double& { return e.gmm_sigma; }),
          0.0, false),
      range(field("k", Type::kInt, "scans of the k-NN regression (Algorithm 2)",
                  [](EngineOptions& e) -> int& { return e.regression_neighbours; }),
            1.0, false),
      range(field("distance_power", Type::kReal,
                  "the regression's scans also weighed by (signal distance)^-power; 0: the paper",
                  [](EngineOptions& e) -> double& { return e.regression_distance_power; }),
            0.0, false),
      field("dbm_neighbours", Type::kBool,
            "a robot whose readings do not match the grid robot's: also the k nearest in dBm",
            [](EngineOptions& e) -> bool& { return e.dbm_neighbours_on_mismatch; }),
      choices(field("place", Type::kChoice,
                    "placement: gmm (forest, mixture, regression) or knn (plain k-NN baseline)",
                    [](EngineOptions& e) -> std::string& { return e.placement; }),
              {"gmm", "knn"}),
      field("refine", Type::kBool, "use the appearance graph's edges in placement",
            [](EngineOptions& e) -> bool& { return e.refine; }),
      choices(field("refine_method", Type::kChoice,
                    "fusion (with direct neighbours), graph (robust least squares of all) or "
                    "mixture (the paper's Algorithms 2 and 3)",
                    [](EngineOptions& e) -> std::string& { return e.refine_method; }),
              {"fusion", "graph", "mixture"}),
      range(field("neighbour_weight", Type::kReal, "scale of an edge's weight in the mixture",
                  [](EngineOptions& e) -> double& { return e.neighbour_weight; }),
            0.0, false),
  };
}

std::vector<EngineOptionSpec> overlapFlagOptions()
{
  EngineOptionSpec new_aps = field(
      "ignore_new_aps", Type::kBool,
      "ignore access points the grid robot never heard that the robot hears where it overlaps",
      [](EngineOptions& e) -> bool& { return e.overlap.ignore_new_access_points; });
  new_aps.cli_false_alias = "keep-new-aps";
  EngineOptionSpec only_lowers =
      field("excess_only_lowers", Type::kBool,
            "combined score: the excess only lowers the distance margin (off: their mean)",
            [](EngineOptions& e) -> bool& { return e.overlap.excess_only_lowers; });
  only_lowers.cli_false_alias = "excess-averages";
  return {
      field("card_offset", Type::kBool, "estimate the card offset between each pair of robots",
            [](EngineOptions& e) -> bool& { return e.overlap.estimate_card_offset; }),
      new_aps,
      field("deficit", Type::kBool, "score strong access points of the nearest scans heard weaker",
            [](EngineOptions& e) -> bool& { return e.overlap.deficit; }),
      field("dispersion", Type::kBool,
            "veto a vertex whose nearest scans in signal space lie scattered over the map",
            [](EngineOptions& e) -> bool& { return e.overlap.dispersion; }),
      only_lowers,
      field("distance_weight", Type::kBool,
            "weigh the signal distance down where it contradicts the excess score",
            [](EngineOptions& e) -> bool& { return e.overlap.adapt_distance_weight; }),
      field("smoothing", Type::kBool, "smooth the overlap labels over the appearance graph",
            [](EngineOptions& e) -> bool& { return e.overlap.graph_smoothing; }),
  };
}

std::vector<EngineOptionSpec> overlapValueOptions()
{
  return {
      range(field("smoothing_strength", Type::kReal,
                  "cost of disagreeing with all of a vertex's neighbours",
                  [](EngineOptions& e) -> double& { return e.overlap.smoothing_strength; }),
            0.0, false),
      range(field("boundary_radius", Type::kReal,
                  "metres from the grid robot's log that still count as inside",
                  [](EngineOptions& e) -> double& { return e.overlap.boundary_radius; }),
            0.0, true),
      range(field("boundary_quantile", Type::kReal, "quantile of the calibration's boundary scores",
                  [](EngineOptions& e) -> double& { return e.overlap.boundary_quantile; }),
            0.0, true, 1.0, true),
      choices(field("score", Type::kChoice, "what the calibrated margin looks at",
                    [](EngineOptions& e) -> std::string& { return e.overlap.score; }),
              {"distance", "excess", "combined"}),
      range(field("excess_tolerance", Type::kReal, "dB of excess forgiven per access point",
                  [](EngineOptions& e) -> double& { return e.overlap.excess_tolerance_db; }),
            0.0, false),
      range(field("excess_cap", Type::kReal,
                  "dB of excess counted at most per access point; 0: no cap",
                  [](EngineOptions& e) -> double& { return e.overlap.excess_cap_db; }),
            0.0, false),
      range(field("excess_quantile", Type::kReal,
                  "quantile of the boundary scans' excess: the threshold",
                  [](EngineOptions& e) -> double& { return e.overlap.excess_quantile; }),
            0.0, true, 1.0, true),
  };
}

std::vector<EngineOptionSpec> makeSchema()
{
  std::vector<EngineOptionSpec> all;
  for (auto group :
       {modelOptions(), placementOptions(), overlapFlagOptions(), overlapValueOptions()})
    all.insert(all.end(), group.begin(), group.end());
  return all;
}

std::string number(double value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}

bool isNumber(const EngineOptionValue& value)
{
  return std::holds_alternative<long>(value) || std::holds_alternative<double>(value);
}

double asNumber(const EngineOptionValue& value)
{
  return std::holds_alternative<long>(value) ? static_cast<double>(std::get<long>(value))
                                             : std::get<double>(value);
}

bool inRange(const EngineOptionSpec& spec, double v)
{
  const bool above = spec.min_open ? v > spec.min : v >= spec.min;
  const bool below = spec.max_open ? v < spec.max : v <= spec.max;
  return std::isfinite(v) && above && below;
}

std::string joined(const std::vector<std::string>& words, const std::string& separator)
{
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : separator) + word;
  return text;
}
}  // namespace

std::string EngineOptionSpec::cliName() const
{
  std::string cli = name;
  std::replace(cli.begin(), cli.end(), '_', '-');
  return cli;
}

std::string EngineOptionSpec::typeName() const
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

std::string EngineOptionSpec::allowedText() const
{
  if (type == Type::kChoice) return joined(choices, ", ");
  if (type != Type::kInt && type != Type::kReal) return "";
  const bool has_max = max < 1e300;
  if (!has_max) return std::string(min_open ? "> " : ">= ") + number(min);
  return (min_open ? "(" : "[") + number(min) + ", " + number(max) + (max_open ? ")" : "]");
}

const std::vector<EngineOptionSpec>& engineOptionSchema()
{
  static const std::vector<EngineOptionSpec> schema = makeSchema();
  return schema;
}

const EngineOptionSpec& engineOption(const std::string& name)
{
  for (const EngineOptionSpec& spec : engineOptionSchema())
    if (spec.name == name) return spec;
  throw std::out_of_range("no engine option '" + name + "'");
}

void checkEngineOptionValue(const EngineOptionSpec& spec, const EngineOptionValue& value,
                            const std::string& label)
{
  const std::string got = ", got " + formatEngineOptionValue(value);
  switch (spec.type)
  {
    case Type::kBool:
      if (!std::holds_alternative<bool>(value))
        throw std::invalid_argument(label + " must be true or false" + got);
      return;
    case Type::kInt:
    case Type::kReal:
      if (!isNumber(value) || (spec.type == Type::kInt && !std::holds_alternative<long>(value)))
        throw std::invalid_argument(
            label + " must be " + (spec.type == Type::kInt ? "a whole number" : "a number") + got);
      if (!inRange(spec, asNumber(value)))
        throw std::invalid_argument(label + " must be " + spec.allowedText() + got);
      return;
    case Type::kChoice:
    case Type::kFile:
      break;
  }
  if (!std::holds_alternative<std::string>(value))
    throw std::invalid_argument(label + " must be a string" + got);
  const std::string& text = std::get<std::string>(value);
  if (spec.type == Type::kChoice &&
      std::find(spec.choices.begin(), spec.choices.end(), text) == spec.choices.end())
    throw std::invalid_argument(label + " must be one of " + spec.allowedText() + got);
  // A given file that is not there is an error here, not a silent fallback to the defaults.
  if (spec.type == Type::kFile && !text.empty() && !std::filesystem::is_regular_file(text))
    throw std::invalid_argument(label + ": no such file '" + text + "'");
}

EngineOptions makeEngineOptions(const EngineOptionValues& given, const EngineOptionLabel& label)
{
  for (const auto& [name, value] : given) engineOption(name);  // throws for a name not declared
  std::string mode = "improved";
  const auto mode_value = given.find(kEngineModeOption);
  if (mode_value != given.end())
  {
    checkEngineOptionValue(engineOption(kEngineModeOption), mode_value->second,
                           label(engineOption(kEngineModeOption)));
    mode = std::get<std::string>(mode_value->second);
  }
  EngineOptions options = mode == "paper" ? EngineOptions::paper() : EngineOptions();
  for (const EngineOptionSpec& spec : engineOptionSchema())
  {
    const auto value = given.find(spec.name);
    if (value == given.end() || !spec.set) continue;
    checkEngineOptionValue(spec, value->second, label(spec));
    spec.set(options, value->second);
  }
  options.validate();
  return options;
}

std::string formatEngineOptionValue(const EngineOptionValue& value)
{
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const long* l = std::get_if<long>(&value)) return std::to_string(*l);
  if (const double* d = std::get_if<double>(&value)) return number(*d);
  const std::string& text = std::get<std::string>(value);
  return text.empty() ? "\"\"" : text;
}

std::string engineOptionDefaultText(const EngineOptionSpec& spec)
{
  if (!spec.get) return "improved";  // mode
  return formatEngineOptionValue(spec.get(EngineOptions()));
}

std::string engineOptionsMarkdown()
{
  std::string table =
      "| `wmm merge` | ROS parameter | type | default | allowed | meaning |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  for (const EngineOptionSpec& spec : engineOptionSchema())
  {
    std::string cli = "`--" + spec.cliName() + "`";
    if (spec.type == Type::kBool) cli += ", `--no-" + spec.cliName() + "`";
    if (!spec.cli_false_alias.empty()) cli += " (`--" + spec.cli_false_alias + "`: off)";
    table += "| " + cli + " | `~engine/" + spec.name + "` | " + spec.typeName() + " | " +
             engineOptionDefaultText(spec) + " | " + spec.allowedText() + " | " + spec.help +
             " |\n";
  }
  return table;
}

}  // namespace wifi_map_merge
