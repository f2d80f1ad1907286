// `wmm tune DATASET_DIR --out params.yaml`: the paper's brute-force parameter search of the
// one-class classifiers, by cross-validation on a dataset with positives and negatives.
#include <iostream>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/one_class.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
int runTune(const CommandArgs& args)
{
  const OptionParser options(args);
  if (options.positional().size() != 1 || !options.has("out"))
  {
    std::cerr << "usage: wmm tune DATASET_DIR --out params.yaml [--seed N] [--repr dbm|powed]\n"
                 "  splits the first grid map in two halves (positives, negatives) as in the paper\n";
    return 2;
  }
  const Dataset dataset = readDataset(options.positional()[0]);
  FeatureOptions features;
  features.representation = parseRepresentation(options.get("repr", "dbm"));
  const OneClassSplit split = spatialSplit(dataset.grid_maps.at(0).scans, features,
                                           static_cast<unsigned>(options.getInt("seed", 0)));
  std::map<std::string, ParameterSet> tuned;
  for (const std::string& name : oneClassClassifierNames())
  {
    auto classifier = makeOneClassClassifier(name);
    const double accuracy = tuneOneClass(*classifier, split);
    tuned[name] = classifier->parameters();
    std::cout << name << ": accuracy " << accuracy;
    for (const auto& [key, value] : tuned[name]) std::cout << " " << key << "=" << value;
    std::cout << "\n";
  }
  saveOneClassParameters(tuned, options.get("out", ""));
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("tune", "brute-force cross-validated parameters of the five one-class classifiers", runTune);

}  // namespace tools
}  // namespace wifi_map_merge
