// `wmm fig3`: the paper's Fig. 3 on real fingerprints. Overlap accuracy of the five one-class
// classifiers as the number of observations per location grows, over randomised repetitions:
// the locations of one floor are split along the longest axis (one half positive, the other
// negative, as in Sec. IV-A), and each repetition draws n observations at every location.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <random>

#include "wifi_map_merge/core/one_class.h"
#include "wifi_map_merge/sim/realdata.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
using Location = std::vector<const sim::FingerprintRecord*>;

/// Locations (records sharing position and floor) with at least `min_observations` records.
std::vector<Location> repeatedLocations(const std::vector<sim::FingerprintRecord>& records,
                                        std::size_t min_observations)
{
  std::map<std::tuple<int, long, long>, Location> grouped;
  for (const auto& r : records)
    grouped[{r.floor, std::lround(r.position.x() * 100), std::lround(r.position.y() * 100)}]
        .push_back(&r);
  std::vector<Location> locations;
  for (auto& [key, location] : grouped)
    if (location.size() >= min_observations) locations.push_back(location);
  return locations;
}

/// n observations drawn at every location, as grid scans at the location's position.
std::vector<GridScan> drawScans(const std::vector<Location>& locations, int n, std::mt19937& random)
{
  std::vector<GridScan> scans;
  for (Location location : locations)
  {
    std::shuffle(location.begin(), location.end(), random);
    for (int i = 0; i < n; ++i)
    {
      GridScan scan;
      scan.position = location[static_cast<std::size_t>(i)]->position;
      scan.readings = location[static_cast<std::size_t>(i)]->readings;
      scans.push_back(scan);
    }
  }
  return scans;
}

int runFig3(const CommandArgs& args)
{
  CommandLine cli("fig3",
                  "The paper's Fig. 3 on real fingerprints: overlap accuracy of the "
                  "five one-class classifiers against observations per location.");
  std::string data = WMM_SOURCE_DIR "/../shared/data/torres-sospedra-collection";
  std::string name = "LIB1", out;
  int max_n = 20, repetitions = 50;
  cli.option("--data", data, "the folder of the fingerprint databases");
  cli.option("--set", name, "the database (NAME_train.csv.gz, NAME_test.csv.gz)");
  cli.option("--max-n", max_n, "most observations per location (>= 1)");
  cli.option("--repetitions", repetitions, "randomised repetitions (>= 1)");
  cli.option("--out", out, "table.csv to write (default: stdout)");
  if (!cli.parse(args)) return 0;
  if (max_n < 1 || repetitions < 1) throw UsageError("--max-n and --repetitions need counts >= 1");
  std::vector<sim::FingerprintRecord> records =
      sim::readFingerprintCsvGz(data + "/" + name + "_train.csv.gz");
  const auto test = sim::readFingerprintCsvGz(data + "/" + name + "_test.csv.gz");
  records.insert(records.end(), test.begin(), test.end());
  const std::vector<Location> locations =
      repeatedLocations(records, static_cast<std::size_t>(max_n));
  if (locations.size() < 8)
  {
    std::cerr << "wmm fig3: " << name << " has only " << locations.size() << " locations with "
              << max_n << " observations or more\n";
    return 1;
  }
  std::cerr << name << ": " << locations.size() << " locations with >= " << max_n
            << " observations\n";

  FeatureOptions features;
  features.representation = Representation::kDbm;  // the paper's features
  std::ofstream table_file;
  if (!out.empty()) table_file.open(out);
  std::ostream& table = !out.empty() ? table_file : std::cout;
  table << "observations,classifier,mean_accuracy,std_accuracy\n";
  for (int n = 1; n <= max_n; ++n)
    for (const std::string& classifier_name : oneClassClassifierNames())
    {
      // The brute force picks parameters on the first repetition; all repetitions use them.
      std::mt19937 random(static_cast<unsigned>(1000 * n + 1));
      auto classifier = makeOneClassClassifier(classifier_name);
      tuneOneClass(*classifier, spatialSplit(drawScans(locations, n, random), features, 0));
      const ParameterSet tuned = classifier->parameters();
      std::vector<double> accuracies;
      for (int repetition = 0; repetition < repetitions; ++repetition)
      {
        const OneClassSplit split = spatialSplit(drawScans(locations, n, random), features,
                                                 static_cast<unsigned>(repetition));
        auto fresh = makeOneClassClassifier(classifier_name);
        fresh->setParameters(tuned);
        fresh->train(split.train_positives);
        accuracies.push_back(oneClassAccuracy(*fresh, split));
      }
      double mean = 0.0, variance = 0.0;
      for (const double a : accuracies) mean += a / accuracies.size();
      for (const double a : accuracies) variance += (a - mean) * (a - mean) / accuracies.size();
      table << n << "," << classifier_name << "," << mean << "," << std::sqrt(variance) << "\n";
      table.flush();
    }
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("fig3",
                     "the paper's Fig. 3: one-class accuracy against observations per location",
                     runFig3);

}  // namespace tools
}  // namespace wifi_map_merge
