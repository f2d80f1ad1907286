// The engine's options, declared once (engine_option_schema.h).
#include "wifi_map_merge/core/engine_option_schema.h"

#include <string>
#include <vector>

namespace wifi_map_merge
{
namespace
{
using Type = EngineOptionType;

/// An entry reading and writing one field of EngineOptions through `access`.
template <typename Access>
EngineOptionSpec field(const std::string& name, Type type, const std::string& help, Access access)
{
  return option_fields::field<EngineOptions>(name, type, help, access);
}

using option_fields::choices;
using option_fields::range;

EngineOptionSpec modeOption()
{
  EngineOptionSpec mode;
  mode.name = kEngineModeOption;
  mode.type = Type::kChoice;
  mode.choices = {"paper", "improved"};
  mode.help =
      "the defaults of every other option: improved (this package's pipeline) or paper (dBm "
      "features, 250 trees, one-class SVM, no card offset, no new-access-point or unheard rule, "
      "deficit, dispersion or smoothing, distance_power 0, refine_method mixture, dbm_neighbours "
      "off)";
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
      field("unheard_rule", Type::kBool,
            "where the robot often hears access points no grid map heard: a vertex hearing "
            "ones the map never heard is outside it, one that does not is judged heard_shift "
            "lower",
            [](EngineOptions& e) -> bool& { return e.overlap.unheard_rule; }),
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
      range(field("unheard_share", Type::kReal,
                  "unheard rule: share of a vertex's readings from access points the grid map "
                  "never heard above which it is outside",
                  [](EngineOptions& e) -> double& { return e.overlap.unheard_share; }),
            0.0, false, 1.0, true),
      range(field("unheard_vertices", Type::kReal,
                  "unheard rule: share of the robot's vertices hearing more than unheard_share "
                  "from access points no grid map heard that applies it",
                  [](EngineOptions& e) -> double& { return e.overlap.unheard_vertices; }),
            0.0, false, 1.0, false),
      range(field("heard_shift", Type::kReal,
                  "unheard rule: margin added to a vertex that hears (nearly) only the map's "
                  "access points",
                  [](EngineOptions& e) -> double& { return e.overlap.heard_shift; }),
            0.0, false),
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

}  // namespace

const std::vector<EngineOptionSpec>& engineOptionSchema()
{
  static const std::vector<EngineOptionSpec> schema = makeSchema();
  return schema;
}

const EngineOptionSpec& engineOption(const std::string& name)
{
  return findOption(engineOptionSchema(), name, "engine");
}

EngineOptions makeEngineOptions(const EngineOptionValues& given, const EngineOptionLabel& label)
{
  std::string mode = "improved";
  const auto mode_value = given.find(kEngineModeOption);
  if (mode_value != given.end())
  {
    checkOptionValue(engineOption(kEngineModeOption), mode_value->second,
                     label(engineOption(kEngineModeOption)));
    mode = std::get<std::string>(mode_value->second);
  }
  EngineOptions options = mode == "paper" ? EngineOptions::paper() : EngineOptions();
  applyOptionValues(engineOptionSchema(), given, label, "engine", options);
  options.validate();
  return options;
}

std::string engineOptionDefaultText(const EngineOptionSpec& spec)
{
  if (!spec.get) return "improved";  // mode
  return formatOptionValue(spec.get(EngineOptions()));
}

std::string engineOptionsMarkdown()
{
  std::string table =
      "| `wmm merge` | ROS parameter | type | default | allowed | meaning |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  for (const EngineOptionSpec& spec : engineOptionSchema())
    table += optionMarkdownRow(spec, "", "~engine/", engineOptionDefaultText(spec));
  return table;
}

}  // namespace wifi_map_merge
