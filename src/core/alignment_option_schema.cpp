// The grid alignment's options, declared once (alignment_option_schema.h).
#include "wifi_map_merge/core/alignment_option_schema.h"

namespace wifi_map_merge
{
namespace
{
using Type = OptionType;
using O = GridAlignmentOptions;
using option_fields::range;

template <typename Access>
AlignmentOptionSpec field(const std::string& name, Type type, const std::string& help,
                          Access access)
{
  return option_fields::field<O>(name, type, help, access);
}

/// `--align-signal-matches`: the plain signal matches, i.e. not the engine's correspondences.
AlignmentOptionSpec signalMatchesOption()
{
  AlignmentOptionSpec spec;
  spec.name = "signal_matches";
  spec.type = Type::kBool;
  spec.help = "plain signal matches instead of the engine's correspondences";
  spec.get = [](const O& o) -> OptionValue { return !o.engine_correspondences; };
  spec.set = [](O& o, const OptionValue& v) { o.engine_correspondences = !std::get<bool>(v); };
  return spec;
}

std::vector<AlignmentOptionSpec> matchOptions()
{
  return {
      signalMatchesOption(),
      range(field("neighbours", Type::kInt, "signal-space nearest scans per scan",
                  [](O& o) -> int& { return o.neighbours; }),
            1.0, false),
      range(field("same_radius", Type::kReal,
                  "metres: the parent's own scans this close are one place, whose signal "
                  "distances set how close a match must be",
                  [](O& o) -> double& { return o.same_place_radius; }),
            0.0, true),
      range(field("same_quantile", Type::kReal,
                  "quantile of those one-place signal distances: the farthest a match may be",
                  [](O& o) -> double& { return o.same_place_quantile; }),
            0.0, true, 1.0, false),
      range(field("max_scans", Type::kInt,
                  "a map of more scans is aligned on every k-th of them, at most this many; "
                  "0: all",
                  [](O& o) -> std::size_t& { return o.max_scans; }),
            0.0, false),
  };
}

std::vector<AlignmentOptionSpec> fitOptions()
{
  return {
      range(field("iterations", Type::kInt, "RANSAC iterations",
                  [](O& o) -> int& { return o.ransac_iterations; }),
            1.0, false),
      range(field("inlier", Type::kReal, "metres: inlier distance; 0: from the data",
                  [](O& o) -> double& { return o.inlier_distance; }),
            0.0, false),
      range(field("inlier_scale", Type::kReal,
                  "inlier distance from the data: this times the WiFi positioning error",
                  [](O& o) -> double& { return o.inlier_scale; }),
            0.0, true),
      range(field("fit_scale", Type::kReal, "Cauchy loss scale, share of the inlier distance",
                  [](O& o) -> double& { return o.fit_scale; }),
            0.0, true),
      range(field("fine_inlier", Type::kReal,
                  "metres: after the fit, the inlier distance halved down to this while "
                  "min_inliers matches stay within it, the pose refit each time; 0: no narrowing",
                  [](O& o) -> double& { return o.fine_inlier_distance; }),
            0.0, false),
      range(field("min_span", Type::kReal, "metres between a RANSAC sample's two scans",
                  [](O& o) -> double& { return o.min_sample_span; }),
            0.0, false),
      range(field("min_inliers", Type::kInt, "fewer consistent matches: no common ground",
                  [](O& o) -> std::size_t& { return o.min_inliers; }),
            3.0, false),
      range(field("min_confidence", Type::kReal, "least confidence to align",
                  [](O& o) -> double& { return o.min_confidence; }),
            0.0, false, 1.0, false),
  };
}

std::vector<AlignmentOptionSpec> gridOptions()
{
  return {
      range(field("heading_candidates", Type::kInt,
                  "headings tried on the grids where the shared ground is too small for one; "
                  "0: none",
                  [](O& o) -> int& { return o.heading_candidates; }),
            0.0, false),
      range(field("min_place_matches", Type::kInt,
                  "matches at the one small place two maps share needed to try headings there "
                  "on the grids",
                  [](O& o) -> std::size_t& { return o.min_place_matches; }),
            1.0, false),
      range(field("min_grid_agreement", Type::kReal,
                  "share of a map's occupied cells the grids must match to confirm a pose",
                  [](O& o) -> double& { return o.min_grid_agreement; }),
            0.0, false, 1.0, false),
  };
}

std::vector<AlignmentOptionSpec> makeSchema()
{
  std::vector<AlignmentOptionSpec> all;
  for (auto group : {matchOptions(), fitOptions(), gridOptions()})
    all.insert(all.end(), group.begin(), group.end());
  return all;
}
}  // namespace

const std::vector<AlignmentOptionSpec>& alignmentOptionSchema()
{
  static const std::vector<AlignmentOptionSpec> schema = makeSchema();
  return schema;
}

const AlignmentOptionSpec& alignmentOption(const std::string& name)
{
  return findOption(alignmentOptionSchema(), name, "alignment");
}

GridAlignmentOptions makeAlignmentOptions(const OptionValues& given,
                                          const AlignmentOptionLabel& label)
{
  GridAlignmentOptions options;
  applyOptionValues(alignmentOptionSchema(), given, label, "alignment", options);
  return options;
}

std::string alignmentOptionDefaultText(const AlignmentOptionSpec& spec)
{
  return formatOptionValue(spec.get(GridAlignmentOptions()));
}

std::string alignmentOptionsMarkdown()
{
  std::string table =
      "| `wmm align` | ROS parameter | type | default | allowed | meaning |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  for (const AlignmentOptionSpec& spec : alignmentOptionSchema())
    table += optionMarkdownRow(spec, kAlignmentCliPrefix, "~alignment/",
                               alignmentOptionDefaultText(spec));
  return table;
}

}  // namespace wifi_map_merge
