// The merger's ~engine/<name> parameters against `wmm merge --<name>`: the same values give
// identical EngineOptions for every option of the schema, and a bad parameter is refused
// naming it. The ROS side reads a fake parameter server with ros::NodeHandle's interface.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "option_parameters_support.h"
#include "wifi_map_merge/merger/engine_parameters.h"
#include "wifi_map_merge/tools/engine_options.h"

using namespace wifi_map_merge;

namespace
{
using merger::test::FakeParameters;
using merger::test::toArguments;
using merger::test::toXmlRpc;

EngineOptionValue otherValue(const EngineOptionSpec& spec, const std::string& file)
{
  return merger::test::otherValue(spec, spec.get(EngineOptions()), file);
}

std::string rosError(const FakeParameters& parameters)
{
  try
  {
    merger::readEngineParameters(parameters);
  }
  catch (const std::invalid_argument& error)
  {
    return error.what();
  }
  return "";
}

class EngineParameters : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    file_ = (std::filesystem::temp_directory_path() /
             ("wmm_occ_" + std::to_string(::getpid()) + ".yaml"))
                .string();
    std::ofstream(file_) << "%YAML:1.0\nsvm:\n  nu: 0.1\n";
  }
  void TearDown() override { std::filesystem::remove(file_); }
  std::string file_;
};
}  // namespace

TEST_F(EngineParameters, CliAndRosGiveIdenticalOptionsForEveryOption)
{
  for (const std::string mode : {"improved", "paper"})
  {
    FakeParameters ros;
    std::vector<std::string> cli = {"--mode", mode};
    ros.set("engine/mode", XmlRpc::XmlRpcValue(std::string(mode)));
    std::map<std::string, EngineOptionValue> wanted;
    for (const EngineOptionSpec& spec : engineOptionSchema())
    {
      if (!spec.set) continue;  // mode
      // The SVM reads the parameter file; a choice of `occ` other than the file's needs none.
      const EngineOptionValue value =
          spec.name == "occ" ? EngineOptionValue(std::string("svm")) : otherValue(spec, file_);
      wanted[spec.name] = value;
      ros.set("engine/" + spec.name, toXmlRpc(value));
      for (const std::string& arg : toArguments(spec, value)) cli.push_back(arg);
    }
    const EngineOptions from_cli = tools::engineOptionsFromArguments(cli);
    const EngineOptions from_ros = merger::readEngineParameters(ros);
    for (const EngineOptionSpec& spec : engineOptionSchema())
    {
      if (!spec.get) continue;
      EXPECT_EQ(spec.get(from_cli), wanted[spec.name]) << mode << ": --" << spec.cliName();
      EXPECT_EQ(spec.get(from_ros), wanted[spec.name]) << mode << ": ~engine/" << spec.name;
    }
    // The fields outside the schema follow the mode alike.
    EXPECT_EQ(from_cli.overlap.confidence.gap_slope, from_ros.overlap.confidence.gap_slope);
  }
}

TEST_F(EngineParameters, UnsetParametersAreTheCommandLinesDefaults)
{
  const EngineOptions from_cli = tools::engineOptionsFromArguments({});
  const EngineOptions from_ros = merger::readEngineParameters(FakeParameters());
  for (const EngineOptionSpec& spec : engineOptionSchema())
  {
    if (!spec.get) continue;
    EXPECT_EQ(spec.get(from_cli), spec.get(from_ros)) << spec.name;
  }
  EXPECT_EQ(from_ros.overlap.parameters_file, "");  // nothing from the source or build tree
}

TEST_F(EngineParameters, ABadParameterIsRefusedNamingIt)
{
  FakeParameters wrong_type;
  wrong_type.set("engine/k", XmlRpc::XmlRpcValue(2.5));
  EXPECT_EQ(rosError(wrong_type), "parameter ~engine/k must be an integer");
  FakeParameters out_of_range;
  out_of_range.set("engine/boundary_quantile", XmlRpc::XmlRpcValue(1.5));
  EXPECT_EQ(rosError(out_of_range), "parameter ~engine/boundary_quantile must be (0, 1), got 1.5");
  FakeParameters opposite;
  opposite.set("engine/smoothing", XmlRpc::XmlRpcValue(0.5));  // a strength for the switch
  EXPECT_EQ(rosError(opposite), "parameter ~engine/smoothing must be true or false");
  FakeParameters misspelt;
  misspelt.set("engine/smothing", XmlRpc::XmlRpcValue(false));
  EXPECT_EQ(rosError(misspelt),
            "parameter ~engine/smothing is no engine option; did you mean ~engine/smoothing? "
            "(docs/merger.md lists them)");
  FakeParameters missing_file;
  missing_file.set("engine/occ_params", XmlRpc::XmlRpcValue(std::string("/nonexistent.yaml")));
  EXPECT_EQ(rosError(missing_file),
            "parameter ~engine/occ_params: no such file '/nonexistent.yaml'");
}
