// The one schema of the grid alignment's options and `wmm align --align-<name>` on it: the
// table in docs/merger.md is the generated one, the command line keeps its spellings and
// defaults, and every check names the option.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "wifi_map_merge/core/alignment_option_schema.h"
#include "wifi_map_merge/tools/grid_alignment_tool.h"

#include "doc_section.h"

using namespace wifi_map_merge;

namespace
{
const char* const kTableStart = "<!-- alignment options: `wmm options --alignment --markdown` -->";
const char* const kTableEnd = "<!-- end of alignment options -->";

std::string docTable()
{
  return test::docSection("docs/merger.md", kTableStart, kTableEnd);
}

std::string errorOf(const tools::CommandArgs& args)
{
  try
  {
    tools::alignmentOptionsFromArguments(args);
  }
  catch (const std::invalid_argument& error)
  {
    return error.what();
  }
  return "";
}
}  // namespace

TEST(AlignmentOptionSchema, TheDocsTableIsTheGeneratedOne)
{
  EXPECT_EQ(docTable(), alignmentOptionsMarkdown())
      << "docs/merger.md: replace the table between the markers with `wmm options --alignment "
         "--markdown`";
}

TEST(AlignmentOptionSchema, TheCommandLineKeepsItsSpellings)
{
  std::set<std::string> names;
  for (const AlignmentOptionSpec& spec : alignmentOptionSchema())
  {
    EXPECT_TRUE(names.insert("--align-" + spec.cliName()).second) << spec.name;
    EXPECT_FALSE(spec.help.empty()) << spec.name;
  }
  for (const char* name :
       {"--align-neighbours", "--align-inlier", "--align-inlier-scale", "--align-fit-scale",
        "--align-min-span", "--align-min-inliers", "--align-min-confidence",
        "--align-signal-matches", "--align-same-radius", "--align-same-quantile",
        "--align-iterations", "--align-min-grid-agreement", "--align-heading-candidates"})
    EXPECT_TRUE(names.count(name)) << name;
  tools::CommandLine cli("align", "test command");
  const tools::AlignmentArguments alignment(cli);
  for (const char* name : {"--root", "--no-grid-refine", "--seed"})
    EXPECT_TRUE(cli.declared(name)) << name;
}

TEST(AlignmentOptionSchema, EveryEntryReadsBackWhatItWrites)
{
  for (const AlignmentOptionSpec& spec : alignmentOptionSchema())
  {
    GridAlignmentOptions options;
    const OptionValue before = spec.get(options);
    OptionValue changed = before;
    if (spec.type == OptionType::kBool) changed = !std::get<bool>(before);
    if (spec.type == OptionType::kInt) changed = std::get<long>(before) + 1;
    if (spec.type == OptionType::kReal) changed = std::get<double>(before) / 2 + 0.3;
    spec.set(options, changed);
    EXPECT_EQ(spec.get(options), changed) << spec.name;
    EXPECT_NE(spec.get(GridAlignmentOptions()), changed) << spec.name;
  }
}

TEST(AlignmentOptionSchema, ArgumentsReachTheOptionsAndUnsetOnesKeepTheDefaults)
{
  const GridAlignmentOptions defaults = tools::alignmentOptionsFromArguments({});
  for (const AlignmentOptionSpec& spec : alignmentOptionSchema())
    EXPECT_EQ(spec.get(defaults), spec.get(GridAlignmentOptions())) << spec.name;
  EXPECT_EQ(defaults.seed, GridAlignmentOptions().seed);
  const GridAlignmentOptions o = tools::alignmentOptionsFromArguments(
      {"--align-neighbours", "5", "--align-signal-matches", "--align-min-inliers", "20",
       "--align-inlier", "4.5", "--align-min-confidence", "0", "--align-heading-candidates", "8",
       "--align-min-grid-agreement", "0.6", "--seed", "7"});
  EXPECT_EQ(o.neighbours, 5);
  EXPECT_FALSE(o.engine_correspondences);
  EXPECT_EQ(o.min_inliers, 20u);
  EXPECT_DOUBLE_EQ(o.inlier_distance, 4.5);
  EXPECT_DOUBLE_EQ(o.min_confidence, 0.0);
  EXPECT_EQ(o.heading_candidates, 8);
  EXPECT_DOUBLE_EQ(o.min_grid_agreement, 0.6);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.ransac_iterations, GridAlignmentOptions().ransac_iterations);
}

TEST(AlignmentOptionSchema, ChecksNameTheOption)
{
  EXPECT_EQ(errorOf({"--align-neighbours", "0"}), "option --align-neighbours must be >= 1, got 0");
  EXPECT_EQ(errorOf({"--align-inlier", "-1"}), "option --align-inlier must be >= 0, got -1");
  EXPECT_EQ(errorOf({"--align-inlier-scale", "0"}),
            "option --align-inlier-scale must be > 0, got 0");
  EXPECT_EQ(errorOf({"--align-fit-scale", "0"}), "option --align-fit-scale must be > 0, got 0");
  EXPECT_EQ(errorOf({"--align-min-span", "-0.5"}),
            "option --align-min-span must be >= 0, got -0.5");
  EXPECT_EQ(errorOf({"--align-min-inliers", "2"}),
            "option --align-min-inliers must be >= 3, got 2");
  EXPECT_EQ(errorOf({"--align-min-confidence", "1.5"}),
            "option --align-min-confidence must be [0, 1], got 1.5");
  EXPECT_EQ(errorOf({"--align-same-radius", "0"}), "option --align-same-radius must be > 0, got 0");
  EXPECT_EQ(errorOf({"--align-same-quantile", "0"}),
            "option --align-same-quantile must be (0, 1], got 0");
  EXPECT_EQ(errorOf({"--align-iterations", "0"}), "option --align-iterations must be >= 1, got 0");
  EXPECT_EQ(errorOf({"--align-heading-candidates", "-1"}),
            "option --align-heading-candidates must be >= 0, got -1");
  EXPECT_EQ(errorOf({"--align-min-grid-agreement", "2"}),
            "option --align-min-grid-agreement must be [0, 1], got 2");
  EXPECT_EQ(errorOf({"--seed", "-1"}), "option --seed must not be negative");
  EXPECT_EQ(errorOf({"--align-same-quantile", "1", "--align-min-confidence", "1"}), "");
  EXPECT_THROW(tools::alignmentOptionsFromArguments({"--align-signal-matches", "3"}),
               tools::UsageError);
}
