// `wmm tune DATASET_DIR --out params.yaml`: the paper's brute-force parameter search of the
// one-class classifiers, by cross-validation on a dataset with positives and negatives.
#include <iostream>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/one_class.h"
#include "wifi_map_merge/tools/command.h"
#include "wifi_map_merge/tools/progress_bar.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
int runTune(const CommandArgs& args)
{
  CommandLine cli("tune",
                  "The paper's brute-force parameter search of the one-class "
                  "classifiers: the first grid map split in two halves (positives, "
                  "negatives), cross-validated.");
  std::string dataset, out, representation = "dbm";
  long seed = 0;
  cli.positional("DATASET_DIR", dataset, "the dataset (docs/formats.md)");
  cli.option("--out", out, "params.yaml to write (read by --occ-params)", true);
  cli.option("--seed", seed, "seed of the split");
  cli.option("--repr", representation, "features: dbm or powed");
  const ProgressArguments progress_arguments(cli);
  if (!cli.parse(args)) return 0;
  if (seed < 0) throw std::invalid_argument("option --seed must not be negative");
  ProgressReporter progress(std::cerr, progress_arguments.mode());
  const Dataset loaded = asStage(progress, "read " + dataset, [&] { return readDataset(dataset); });
  FeatureOptions features;
  features.representation = parseRepresentation(representation);
  const OneClassSplit split =
      spatialSplit(loaded.grid_maps.at(0).scans, features, static_cast<unsigned>(seed));
  std::map<std::string, ParameterSet> tuned;
  for (const std::string& name : oneClassClassifierNames())
  {
    auto classifier = makeOneClassClassifier(name);
    const double accuracy = tuneOneClass(*classifier, split, progress.sinkPointer());
    tuned[name] = classifier->parameters();
    std::cout << name << ": accuracy " << accuracy;
    for (const auto& [key, value] : tuned[name]) std::cout << " " << key << "=" << value;
    std::cout << "\n";
  }
  saveOneClassParameters(tuned, out);
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("tune",
                     "brute-force cross-validated parameters of the five one-class classifiers",
                     runTune);

}  // namespace tools
}  // namespace wifi_map_merge
