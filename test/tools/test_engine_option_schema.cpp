// The one schema of the engine's options: its table in docs/merger.md is the generated one,
// every entry reads back what it writes, and its checks name the option as the reader does.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "wifi_map_merge/core/engine_option_schema.h"

#include "doc_section.h"

using namespace wifi_map_merge;

namespace
{
const char* const kTableStart = "<!-- engine options: `wmm options --markdown` -->";
const char* const kTableEnd = "<!-- end of engine options -->";

std::string docTable()
{
  return test::docSection("docs/merger.md", kTableStart, kTableEnd);
}
}  // namespace

TEST(EngineOptionSchema, TheDocsTableIsTheGeneratedOne)
{
  EXPECT_EQ(docTable(), engineOptionsMarkdown())
      << "docs/merger.md: replace the table between the markers with `wmm options --markdown`";
}

TEST(EngineOptionSchema, NamesAreUniqueAndModeComesFirst)
{
  std::set<std::string> names;
  for (const EngineOptionSpec& spec : engineOptionSchema())
  {
    EXPECT_TRUE(names.insert(spec.name).second) << spec.name;
    EXPECT_TRUE(names.insert(spec.cliName()).second || spec.cliName() == spec.name) << spec.name;
    EXPECT_FALSE(spec.help.empty()) << spec.name;
  }
  EXPECT_EQ(engineOptionSchema().front().name, kEngineModeOption);
}

TEST(EngineOptionSchema, EveryEntryReadsBackWhatItWrites)
{
  for (const EngineOptionSpec& spec : engineOptionSchema())
  {
    if (!spec.set) continue;  // mode
    EngineOptions options;
    const EngineOptionValue before = spec.get(options);
    EngineOptionValue changed = before;
    if (spec.type == EngineOptionType::kBool) changed = !std::get<bool>(before);
    if (spec.type == EngineOptionType::kInt) changed = std::get<long>(before) + 1;
    if (spec.type == EngineOptionType::kReal) changed = std::get<double>(before) / 2 + 0.25;
    if (spec.type == EngineOptionType::kChoice)
      for (const std::string& choice : spec.choices)
        if (EngineOptionValue(choice) != before) changed = choice;
    if (spec.type == EngineOptionType::kFile) changed = std::string("params.yaml");
    spec.set(options, changed);
    EXPECT_EQ(spec.get(options), changed) << spec.name;
    EXPECT_NE(spec.get(EngineOptions()), changed) << spec.name;
  }
}

TEST(EngineOptionSchema, ModePicksTheDefaultsAndGivenValuesWin)
{
  const auto label = [](const EngineOptionSpec& spec) { return "option " + spec.name; };
  const EngineOptions paper = makeEngineOptions({{"mode", std::string("paper")}}, label);
  EXPECT_EQ(paper.overlap.method, "svm");
  EXPECT_FALSE(paper.overlap.graph_smoothing);
  const EngineOptions mixed =
      makeEngineOptions({{"mode", std::string("paper")}, {"smoothing", true}}, label);
  EXPECT_TRUE(mixed.overlap.graph_smoothing);
  EXPECT_EQ(mixed.overlap.method, "svm");
  EXPECT_EQ(makeEngineOptions({}, label).overlap.method, "calibrated");
}

TEST(EngineOptionSchema, ChecksNameTheOptionAsTheReaderDoes)
{
  const auto label = [](const EngineOptionSpec& spec) { return "parameter ~engine/" + spec.name; };
  const auto message = [&](const EngineOptionValues& given)
  {
    try
    {
      makeEngineOptions(given, label);
    }
    catch (const std::invalid_argument& error)
    {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({{"k", 0L}}), "parameter ~engine/k must be >= 1, got 0");
  EXPECT_EQ(message({{"k", 2.5}}), "parameter ~engine/k must be a whole number, got 2.5");
  EXPECT_EQ(message({{"boundary_radius", 0.0}}),
            "parameter ~engine/boundary_radius must be > 0, got 0");
  EXPECT_EQ(message({{"occ", std::string("forest")}}),
            "parameter ~engine/occ must be one of calibrated, svm, pca, kmeans, nnratio, gaussian, "
            "got forest");
  EXPECT_EQ(message({{"smoothing", 1L}}),
            "parameter ~engine/smoothing must be true or false, got 1");
  EXPECT_EQ(message({{"sigma", 0.5}, {"distance_power", 1L}}), "");  // an integer is a number
}
