// tools::CommandLine (CLI11 behind it) and the engine's options on it, as `wmm` commands use
// them: unknown options refused with the nearest declared one, flags that take no value,
// options that need one, --help from the declarations.
#include <gtest/gtest.h>

#include <sstream>

#include "wifi_map_merge/core/nearest_name.h"
#include "wifi_map_merge/tools/command.h"
#include "wifi_map_merge/tools/engine_options.h"

using namespace wifi_map_merge;
using tools::CommandLine;
using tools::UsageError;

namespace
{
/// A command like `wmm merge`: DATASET_DIR, --out FILE, --times, and the engine's options.
struct MergeLike
{
  CommandLine cli{"merge", "test command"};
  std::string dataset, out;
  bool times = false;
  tools::EngineArguments engine{cli};
  MergeLike()
  {
    cli.positional("DATASET_DIR", dataset, "the dataset");
    cli.option("--out", out, "the result", true);
    cli.flag("--times", times, "print times");
  }
};

std::string usageErrorOf(const tools::CommandArgs& args)
{
  MergeLike command;
  try
  {
    command.cli.parse(args);
  }
  catch (const UsageError& error)
  {
    return error.what();
  }
  return "";
}
}  // namespace

TEST(CommandLine, ParsesPositionalOptionsAndFlags)
{
  MergeLike command;
  ASSERT_TRUE(command.cli.parse({"data", "--out", "x.csv", "--times", "--trees", "30"}));
  EXPECT_EQ(command.dataset, "data");
  EXPECT_EQ(command.out, "x.csv");
  EXPECT_TRUE(command.times);
  EXPECT_TRUE(command.cli.given("--trees"));
  EXPECT_FALSE(command.cli.given("--k"));
  EXPECT_EQ(command.engine.options().forest.trees, 30);
}

TEST(CommandLine, RefusesAnUnknownOptionWithTheNearestOne)
{
  const std::string typo = usageErrorOf({"data", "--out", "x.csv", "--no-smothing"});
  EXPECT_NE(typo.find("unknown option --no-smothing"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean --no-smoothing?"), std::string::npos) << typo;
  // Far from every declared name: refused, no suggestion.
  const std::string bogus = usageErrorOf({"data", "--out", "x.csv", "--bogus-flag", "3"});
  EXPECT_NE(bogus.find("unknown option --bogus-flag"), std::string::npos) << bogus;
  EXPECT_EQ(bogus.find("did you mean"), std::string::npos) << bogus;
  // Said before the required option that it hides.
  const std::string hidden = usageErrorOf({"data", "--ouut", "x.csv"});
  EXPECT_NE(hidden.find("did you mean --out?"), std::string::npos) << hidden;
}

TEST(CommandLine, AFlagDoesNotTakeThePositional)
{
  MergeLike command;
  ASSERT_TRUE(command.cli.parse({"--no-refine", "data", "--out", "x"}));
  EXPECT_EQ(command.dataset, "data");
  EXPECT_FALSE(command.engine.options().refine);
}

TEST(CommandLine, RefusesAMissingOrEmptyValue)
{
  EXPECT_NE(usageErrorOf({"data", "--out"}).find("--out"), std::string::npos);
  EXPECT_NE(usageErrorOf({"data", "--out", "--times"}).find("--out"), std::string::npos);
  EXPECT_NE(usageErrorOf({"data", "--out", ""}).find("--out"), std::string::npos);
  EXPECT_NE(usageErrorOf({"data"}).find("--out"), std::string::npos);
  EXPECT_NE(usageErrorOf({"--out", "x"}).find("DATASET_DIR"), std::string::npos);
  EXPECT_NE(usageErrorOf({"data", "--out", "x", "--k", "zero"}).find("--k"), std::string::npos);
  EXPECT_NE(usageErrorOf({"data", "extra", "--out", "x"}).find("unexpected argument 'extra'"),
            std::string::npos);
}

TEST(CommandLine, HelpIsAskedForAndListsTheDeclarations)
{
  MergeLike command;
  std::ostringstream captured;
  std::streambuf* const saved = std::cout.rdbuf(captured.rdbuf());
  const bool run = command.cli.parse({"--help"});  // DATASET_DIR and --out are not needed
  std::cout.rdbuf(saved);
  EXPECT_FALSE(run);
  const std::string help = captured.str();
  EXPECT_NE(help.find("Usage: wmm merge"), std::string::npos) << help;
  for (const char* name : {"DATASET_DIR", "--out", "--times", "--occ-params", "--no-smoothing",
                           "--smoothing-strength", "--keep-new-aps"})
    EXPECT_NE(help.find(name), std::string::npos) << name << " not in\n" << help;
}

TEST(CommandLine, EngineValuesAreCheckedByTheSchema)
{
  MergeLike command;
  ASSERT_TRUE(command.cli.parse({"d", "--out", "x", "--boundary-quantile", "1.5"}));
  try
  {
    command.engine.options();
    FAIL() << "a quantile of 1.5 was accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_STREQ(error.what(), "option --boundary-quantile must be (0, 1), got 1.5");
  }
}

TEST(CommandLine, OldSpellingsKeepTheirMeaning)
{
  const EngineOptions old =
      tools::engineOptionsFromArguments({"--keep-new-aps", "--excess-averages"});
  EXPECT_FALSE(old.overlap.ignore_new_access_points);
  EXPECT_FALSE(old.overlap.excess_only_lowers);
  const EngineOptions now =
      tools::engineOptionsFromArguments({"--no-ignore-new-aps", "--no-excess-only-lowers"});
  EXPECT_EQ(now.overlap.ignore_new_access_points, old.overlap.ignore_new_access_points);
  EXPECT_EQ(now.overlap.excess_only_lowers, old.overlap.excess_only_lowers);
  // One meaning on both sides: --smoothing is the on/off switch, the strength has its own name.
  EXPECT_FALSE(tools::engineOptionsFromArguments({"--no-smoothing"}).overlap.graph_smoothing);
  EXPECT_DOUBLE_EQ(
      tools::engineOptionsFromArguments({"--smoothing-strength", "2.5"}).overlap.smoothing_strength,
      2.5);
  EXPECT_THROW(tools::engineOptionsFromArguments({"--smoothing", "2.5"}), UsageError);
}

TEST(CommandLine, AGivenParameterFileMustExist)
{
  try
  {
    tools::engineOptionsFromArguments({"--occ", "svm", "--occ-params", "/nonexistent/occ.yaml"});
    FAIL() << "a missing --occ-params file was accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_STREQ(error.what(), "option --occ-params: no such file '/nonexistent/occ.yaml'");
  }
  // Not given: the classifiers' built-in defaults, whatever lies in the build or source tree.
  EXPECT_EQ(tools::engineOptionsFromArguments({"--occ", "svm"}).overlap.parameters_file, "");
}

TEST(NearestName, SuggestsOnlyLikelyTypos)
{
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(editDistance("", "abc"), 3u);
  EXPECT_EQ(nearestName("--no-smothing", {"--no-smoothing", "--smoothing", "--out"}),
            "--no-smoothing");
  EXPECT_EQ(nearestName("--ouut", {"--out", "--times"}), "--out");
  EXPECT_EQ(nearestName("--bogus-flag", {"--out", "--times", "--no-refine"}), "");
}
