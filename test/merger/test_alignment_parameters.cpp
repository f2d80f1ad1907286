// The merger's ~alignment/<name> parameters against `wmm align --align-<name>`: the same values
// give identical GridAlignmentOptions for every option of the schema, unset ones are the
// command line's defaults, and a bad parameter is refused naming it, as MergerOptions::load
// does at start-up. The ROS side reads a fake parameter server with ros::NodeHandle's interface.
#include <gtest/gtest.h>

#include "option_parameters_support.h"
#include "wifi_map_merge/merger/engine_parameters.h"
#include "wifi_map_merge/tools/grid_alignment_tool.h"

using namespace wifi_map_merge;
using merger::test::FakeParameters;

namespace
{
std::string rosError(const FakeParameters& parameters)
{
  try
  {
    merger::readAlignmentParameters(parameters);
  }
  catch (const std::invalid_argument& error)
  {
    return error.what();
  }
  return "";
}

/// Every field of GridAlignmentOptions, in the schema or not, as text.
std::vector<std::string> fieldsOf(const GridAlignmentOptions& o)
{
  std::vector<std::string> fields;
  for (const AlignmentOptionSpec& spec : alignmentOptionSchema())
    fields.push_back(spec.name + "=" + formatOptionValue(spec.get(o)));
  for (double v :
       {o.min_inlier_distance, o.max_inlier_distance, o.confidence_bias, o.confidence_log_inliers,
        o.confidence_inlier_share, o.confidence_agreement, o.confidence_log_together, o.min_spread,
        o.heading_score_ratio, o.consistency_distance, o.min_agreement})
    fields.push_back(merger::test::exact(v));
  fields.push_back(std::to_string(o.seed));
  return fields;
}
}  // namespace

TEST(AlignmentParameters, CliAndRosGiveIdenticalOptionsForEveryOption)
{
  FakeParameters ros;
  std::vector<std::string> cli;
  std::map<std::string, OptionValue> wanted;
  for (const AlignmentOptionSpec& spec : alignmentOptionSchema())
  {
    const OptionValue value = merger::test::otherValue(spec, spec.get(GridAlignmentOptions()), "");
    wanted[spec.name] = value;
    ros.set("alignment/" + spec.name, merger::test::toXmlRpc(value));
    for (const std::string& arg : merger::test::toArguments(spec, value, kAlignmentCliPrefix))
      cli.push_back(arg);
  }
  const GridAlignmentOptions from_cli = tools::alignmentOptionsFromArguments(cli);
  const GridAlignmentOptions from_ros = merger::readAlignmentParameters(ros);
  for (const AlignmentOptionSpec& spec : alignmentOptionSchema())
  {
    EXPECT_EQ(spec.get(from_cli), wanted[spec.name]) << "--align-" << spec.cliName();
    EXPECT_EQ(spec.get(from_ros), wanted[spec.name]) << "~alignment/" << spec.name;
  }
  EXPECT_EQ(fieldsOf(from_cli), fieldsOf(from_ros));
  EXPECT_NE(fieldsOf(from_ros), fieldsOf(GridAlignmentOptions()));
}

TEST(AlignmentParameters, UnsetParametersAreTheCommandLinesDefaults)
{
  EXPECT_EQ(fieldsOf(merger::readAlignmentParameters(FakeParameters())),
            fieldsOf(tools::alignmentOptionsFromArguments({})));
  EXPECT_EQ(fieldsOf(merger::readAlignmentParameters(FakeParameters())),
            fieldsOf(GridAlignmentOptions()));
}

TEST(AlignmentParameters, ABadParameterIsRefusedNamingIt)
{
  FakeParameters out_of_range;
  out_of_range.set("alignment/min_confidence", XmlRpc::XmlRpcValue(1.5));
  EXPECT_EQ(rosError(out_of_range), "parameter ~alignment/min_confidence must be [0, 1], got 1.5");
  FakeParameters too_few;
  too_few.set("alignment/min_inliers", XmlRpc::XmlRpcValue(2));
  EXPECT_EQ(rosError(too_few), "parameter ~alignment/min_inliers must be >= 3, got 2");
  FakeParameters wrong_type;
  wrong_type.set("alignment/neighbours", XmlRpc::XmlRpcValue(2.5));
  EXPECT_EQ(rosError(wrong_type), "parameter ~alignment/neighbours must be an integer");
  FakeParameters switch_as_number;
  switch_as_number.set("alignment/signal_matches", XmlRpc::XmlRpcValue(1));
  EXPECT_EQ(rosError(switch_as_number),
            "parameter ~alignment/signal_matches must be true or false");
  FakeParameters misspelt;
  misspelt.set("alignment/neighbors", XmlRpc::XmlRpcValue(4));
  EXPECT_EQ(rosError(misspelt),
            "parameter ~alignment/neighbors is no alignment option; did you mean "
            "~alignment/neighbours? (docs/merger.md lists them)");
  FakeParameters not_a_dictionary;
  not_a_dictionary.set("alignment", XmlRpc::XmlRpcValue(3));
  EXPECT_EQ(rosError(not_a_dictionary),
            "parameter ~alignment must be a dictionary of alignment options");
  FakeParameters good;
  good.set("alignment/same_quantile", XmlRpc::XmlRpcValue(1.0));  // (0, 1]: 1 is allowed
  good.set("alignment/inlier", XmlRpc::XmlRpcValue(4));           // an integer is a number
  EXPECT_EQ(rosError(good), "");
  EXPECT_DOUBLE_EQ(merger::readAlignmentParameters(good).inlier_distance, 4.0);
}
