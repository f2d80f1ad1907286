#include "wifi_map_merge/core/grid_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <stdexcept>
#include <tuple>
#include <utility>

namespace wifi_map_merge
{
namespace
{
/// A released map of this many readings (about 80 MB of strings) is worth trimming the heap for.
constexpr std::size_t kTrimFromReadings = 1000000;

void require(bool condition, const std::string& message)
{
  if (!condition) throw std::invalid_argument(message);
}
}  // namespace

void EngineOptions::validate() const
{
  require(clustering.max_diameter > 0.0, "option max_diameter (d_max) must be > 0");
  require(clustering.min_size >= 1, "option min_size (s_min) must be >= 1");
  require(forest.trees >= 1, "option trees must be >= 1");
  require(forest.max_depth >= 1, "option max_depth must be >= 1");
  require(gmm_sigma >= 0.0, "option gmm_sigma must be >= 0 (0: automatic)");
  require(regression_neighbours >= 1, "option regression_neighbours (k) must be >= 1");
  require(regression_distance_power >= 0.0,
          "option regression_distance_power (--distance-power) must be >= 0");
  require(placement == "gmm" || placement == "knn", "option placement must be gmm or knn");
  require(baseline_neighbours >= 1, "option baseline_neighbours must be >= 1");
  require(refine_method == "graph" || refine_method == "fusion" || refine_method == "mixture",
          "option refine_method (--refine-method) must be graph, fusion or mixture");
  require(refine_epsilon > 0.0, "option refine_epsilon must be > 0");
  require(refine_max_iterations >= 1, "option refine_max_iterations must be >= 1");
  require(neighbour_weight >= 0.0, "option neighbour_weight must be >= 0");
  require(overlap.boundary_radius > 0.0, "option boundary_radius must be > 0");
  require(overlap.boundary_quantile > 0.0 && overlap.boundary_quantile < 1.0,
          "option boundary_quantile must be in (0, 1)");
  require(overlap.neighbours >= 1, "option overlap neighbours must be >= 1");
  require(overlap.score == "distance" || overlap.score == "excess" || overlap.score == "combined",
          "option overlap score must be distance, excess or combined");
  require(overlap.excess_quantile > 0.0 && overlap.excess_quantile < 1.0,
          "option excess_quantile must be in (0, 1)");
  require(overlap.excess_tolerance_db >= 0.0, "option excess_tolerance_db must be >= 0");
  require(overlap.excess_cap_db >= 0.0,
          "option excess_cap_db (--excess-cap) must be >= 0 (0: no cap)");
  require(overlap.deficit_strong_dbm >= -100.0 && overlap.deficit_strong_dbm <= 0.0,
          "option deficit_strong_dbm must be in [-100, 0]");
  require(overlap.deficit_tolerance_db >= 0.0, "option deficit_tolerance_db must be >= 0");
  require(overlap.deficit_quantile > 0.0 && overlap.deficit_quantile < 1.0,
          "option deficit_quantile must be in (0, 1)");
  require(overlap.dispersion_neighbours >= 2,
          "option dispersion_neighbours must be >= 2 (one scan has no scatter)");
  require(overlap.dispersion_quantile > 0.0 && overlap.dispersion_quantile < 1.0,
          "option dispersion_quantile must be in (0, 1)");
  require(overlap.smoothing_strength >= 0.0, "option smoothing_strength must be >= 0");
  require(overlap.unheard_share >= 0.0 && overlap.unheard_share < 1.0,
          "option unheard_share must be in [0, 1)");
  require(overlap.unheard_vertices >= 0.0 && overlap.unheard_vertices <= 1.0,
          "option unheard_vertices must be in [0, 1]");
  require(overlap.heard_shift >= 0.0, "option heard_shift must be >= 0");
  if (overlap.method != "calibrated") makeOneClassClassifier(overlap.method);  // throws if unknown
}

double ConfidenceCalibration::probability(double gap, double margin_strength) const
{
  return 1.0 / (1.0 + std::exp(-(intercept + gap_slope * gap + margin_slope * margin_strength)));
}

GridModel::GridModel() : forest_(std::make_shared<WifiForest>()) {}

EngineOptions EngineOptions::paper()
{
  EngineOptions options;
  options.features.representation = Representation::kDbm;
  options.forest.trees = 250;  // the paper's
  options.overlap.method = "svm";
  options.overlap.estimate_card_offset = false;
  options.overlap.ignore_new_access_points = false;
  options.overlap.deficit = false;
  options.overlap.dispersion = false;
  options.overlap.adapt_distance_weight = false;
  options.overlap.unheard_rule = false;
  options.regression_distance_power = 0.0;
  options.refine_method = "mixture";
  options.dbm_neighbours_on_mismatch = false;
  options.overlap.graph_smoothing = false;
  // Not fit on anything: the one-class classifiers' decisions have scales of their own.
  options.overlap.confidence = {0.0, 1.5, 0.0};
  return options;
}

std::shared_ptr<const GridModel> GridModel::train(const GridWifiMap& map,
                                                  const EngineOptions& options,
                                                  const ProgressSink* progress)
{
  if (map.scans.empty()) throw std::invalid_argument("grid map '" + map.name + "' has no scans");
  return train(
      map.name, options, progress, [&](GridModel& model) { model.indexScans(map); },
      [&](GridModel& model) { model.trainOverlapClassifier(map.scans); }, [] {});
}

std::shared_ptr<const GridModel> GridModel::train(GridWifiMap&& map, const EngineOptions& options,
                                                  const ProgressSink* progress)
{
  if (map.scans.empty()) throw std::invalid_argument("grid map '" + map.name + "' has no scans");
  const auto release = [&map]
  {
    std::size_t readings = 0;
    for (const GridScan& scan : map.scans) readings += scan.readings.size();
    map.scans = {};
#ifdef __GLIBC__
    // Millions of freed strings stay in glibc's heap, counted in the process's memory, until
    // it is asked to give back the pages they leave free. Below that, trimming costs more
    // than it returns (2 ms of a paper-sized merge's 0.1 s, for a few MB).
    if (readings >= kTrimFromReadings) malloc_trim(0);
#endif
  };
  return train(
      map.name, options, progress, [&](GridModel& model) { model.indexScans(map); },
      [&](GridModel& model) { model.trainOverlapClassifier(map.scans); }, release);
}

std::shared_ptr<const GridModel> GridModel::train(const std::string& name,
                                                  const EngineOptions& options,
                                                  const ProgressSink* progress,
                                                  const std::function<void(GridModel&)>& index,
                                                  const std::function<void(GridModel&)>& classify,
                                                  const std::function<void()>& read)
{
  options.validate();
  using Clock = std::chrono::steady_clock;
  auto lap = Clock::now();
  auto seconds = [&lap]
  {
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - lap).count();
    lap = now;
    return elapsed;
  };
  const std::string stage = "train " + name + ": ";
  std::shared_ptr<GridModel> model(new GridModel());
  model->name_ = name;
  model->options_ = options;
  model->options_.features.rssi_offset_db = 0.0;  // the grid robot's card is the reference
  ProgressStage indexing(progress, stage + "index", 1);
  index(*model);
  indexing.finish();
  model->training_times_.features = seconds();
  if (options.overlap.method != "calibrated")  // the paper's classifiers read the readings
  {
    ProgressStage classifier(progress, stage + "classifier", 1);
    classify(*model);
    classifier.finish();
  }
  const double classifier_seconds = seconds();
  read();  // nothing below reads the scans

  ProgressStage clustering(progress, stage + "clusters", 1);
  model->clusters_ = binarySplitClustering(model->positions_, options.clustering);
  model->cluster_of_scan_.assign(model->positions_.size(), 0);
  for (std::size_t c = 0; c < model->clusters_.size(); ++c)
  {
    model->centroids_.push_back(model->clusters_[c].centroid);
    for (const std::size_t member : model->clusters_[c].members)
      model->cluster_of_scan_[member] = static_cast<int>(c);
  }
  model->gmm_sigma_ =
      options.gmm_sigma > 0.0 ? options.gmm_sigma : defaultGmmSigma(model->centroids_);
  clustering.finish();
  model->training_times_.clustering = seconds();
  ProgressStage forest(progress, stage + "forest", static_cast<std::size_t>(options.forest.trees));
  // Scans in space order: a log that revisits places (or is in no order) then still has
  // each access point heard in few blocks of rows (forest_ranks.h).
  auto trees = std::make_shared<WifiForest>();
  trees->train(model->feature_index_, model->cluster_of_scan_,
               static_cast<int>(model->clusters_.size()), options.forest, &forest,
               spatialOrder(model->positions_));
  model->forest_ = std::move(trees);
  forest.finish();
  model->training_times_.forest = seconds();

  if (options.overlap.method == "calibrated") model->calibrate(progress);
  model->training_times_.calibration = seconds() + classifier_seconds;
  return model;
}

void GridModel::findLoudest()
{
  const int columns = rssi_index_.columns();
  const auto rows = static_cast<std::size_t>(rssi_index_.rows());
  loudest_.resize(columns);
  for (int c = 0; c < columns; ++c)
  {
    const auto& heard = rssi_index_.postings(c);
    // A scan missing from the postings read exactly kUnheardRssi.
    float loudest = heard.size() < rows ? static_cast<float>(kUnheardRssi)
                                        : -std::numeric_limits<float>::infinity();
    for (const auto& [scan, shifted] : heard)
      loudest = std::max(loudest, shifted + static_cast<float>(kUnheardRssi));
    loudest_[c] = loudest;
  }
}

void GridModel::trainOverlapClassifier(const std::vector<GridScan>& scans)
{
  auto classifier = makeOneClassClassifier(options_.overlap.method);
  if (!options_.overlap.parameters_file.empty())
  {
    const auto parameters = loadOneClassParameters(options_.overlap.parameters_file);
    const auto found = parameters.find(options_.overlap.method);
    if (found == parameters.end())
      throw std::invalid_argument(options_.overlap.parameters_file + ": no section '" +
                                  options_.overlap.method + "'");
    classifier->setParameters(found->second);
  }
  classifier->train(featureMatrix(scans, access_points_, options_.features));
  classifier_ = std::move(classifier);
}

Neighbours GridModel::nearest(const FeatureVector& row, float outside_energy, int count) const
{
  return feature_index_.nearest(feature_index_.query(row), outside_energy, count);
}

float GridModel::rssiAt(int scan, int column) const
{
  const RowEntries entries = rssi_index_.row(scan);  // in column order
  const auto found =
      std::lower_bound(entries.begin(), entries.end(), column,
                       [](const std::pair<int, float>& e, int c) { return e.first < c; });
  if (found == entries.end() || found->first != column) return static_cast<float>(kUnheardRssi);
  return found->second + static_cast<float>(kUnheardRssi);
}

Neighbours GridModel::nearestInDbm(const FeatureVector& dbm_row, int count) const
{
  return rssi_index_.nearest(rssi_index_.query(dbm_row), 0.0f, count);
}

double GridModel::distanceScore(const Neighbours& neighbours) const
{
  // The mean distance to the k nearest (neighbours may hold more, for the regression).
  const std::size_t k = std::min<std::size_t>(
      neighbours.distances.size(), static_cast<std::size_t>(options_.overlap.neighbours));
  double sum = 0.0;
  for (std::size_t i = 0; i < k; ++i) sum += neighbours.distances[i];
  return k == 0 ? 0.0 : sum / static_cast<double>(k);
}

double GridModel::dispersionOf(const std::vector<int>& scans) const
{
  if (scans.empty()) return 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const int scan : scans) centroid += positions_[static_cast<std::size_t>(scan)];
  centroid /= static_cast<double>(scans.size());
  double total = 0.0;
  for (const int scan : scans)
    total += (positions_[static_cast<std::size_t>(scan)] - centroid).norm();
  return total / static_cast<double>(scans.size());
}

double GridModel::dispersion(const Neighbours& nearest) const
{
  const std::size_t k = std::min<std::size_t>(
      nearest.scans.size(), static_cast<std::size_t>(options_.overlap.dispersion_neighbours));
  return dispersionOf(
      std::vector<int>(nearest.scans.begin(), nearest.scans.begin() + static_cast<long>(k)));
}

double GridModel::dispersionMargin(const Neighbours& nearest) const
{
  if (std::isinf(dispersion_threshold_)) return dispersion_threshold_;
  return (dispersion_threshold_ - dispersion(nearest)) / dispersion_spread_;
}

double GridModel::deficitOf(RowEntries heard, const std::vector<int>& scans) const
{
  const float strong =
      static_cast<float>(options_.overlap.deficit_strong_dbm - kUnheardRssi);  // shifted
  const double tolerance = options_.overlap.deficit_tolerance_db;
  const double cap = options_.overlap.excess_cap_db;
  double total = 0.0;
  for (const int scan : scans)
    for (const auto& [column, value] : rssi_index_.row(scan))
    {
      if (value < strong) continue;
      const auto found = std::lower_bound(
          heard.begin(), heard.end(), std::make_pair(column, std::numeric_limits<float>::lowest()));
      const float mine = found != heard.end() && found->first == column ? found->second : 0.0f;
      const double term = std::max(0.0, static_cast<double>(value - mine) - tolerance);
      total += cap > 0.0 ? std::min(term, cap) : term;
    }
  return scans.empty() ? 0.0 : total / static_cast<double>(scans.size());
}

double GridModel::deficitStrength(const Neighbours& nearest,
                                  const std::vector<WifiReading>& readings, double offset_db) const
{
  std::vector<std::pair<int, float>> heard;
  for (const WifiReading& reading : readings)
  {
    const int column = access_points_.find(reading.bssid);
    if (column >= 0)
      heard.emplace_back(column, static_cast<float>(reading.rssi + offset_db - kUnheardRssi));
  }
  std::sort(heard.begin(), heard.end());
  const std::size_t k = std::min<std::size_t>(
      nearest.scans.size(), static_cast<std::size_t>(options_.overlap.neighbours));
  return deficitOf(
      {heard.data(), heard.data() + heard.size()},
      std::vector<int>(nearest.scans.begin(), nearest.scans.begin() + static_cast<long>(k)));
}

double GridModel::deficitMargin(const Neighbours& nearest, const std::vector<WifiReading>& readings,
                                double offset_db) const
{
  return (deficit_threshold_ - deficitStrength(nearest, readings, offset_db)) / deficit_spread_;
}

double GridModel::excessStrength(const std::vector<WifiReading>& readings, double offset_db,
                                 bool heard_only) const
{
  double excess = 0.0;
  for (const WifiReading& reading : readings)
  {
    const int column = access_points_.find(reading.bssid);
    if (column < 0 && heard_only) continue;
    const double loudest = column >= 0 ? loudest_[column] : kUnheardRssi;
    excess += excessTerm(reading.rssi + offset_db - loudest);
  }
  return excess;
}

double GridModel::excessTerm(double louder_by) const
{
  const double term = std::max(0.0, louder_by - options_.overlap.excess_tolerance_db);
  const double cap = options_.overlap.excess_cap_db;
  return cap > 0.0 ? std::min(term, cap) : term;
}

double GridModel::distanceWeight(double rate)
{
  return std::clamp((kDisagreeingRate - rate) / (kDisagreeingRate - kAgreeingRate), 0.0, 1.0);
}

double GridModel::distanceMargin(const Neighbours& nearest) const
{
  return (threshold_ - distanceScore(nearest)) / spread_;
}

double GridModel::excessMargin(const std::vector<WifiReading>& readings, double offset_db,
                               bool heard_only) const
{
  return (excess_threshold_ - excessStrength(readings, offset_db, heard_only)) / excess_spread_;
}

double GridModel::overlapMargin(const Neighbours& nearest, const std::vector<WifiReading>& readings,
                                double offset_db, double distance_weight) const
{
  return combinedMargin(overlapParts(nearest, readings, offset_db), distance_weight);
}

double GridModel::combinedMargin(const OverlapParts& parts, double distance_weight,
                                 bool local_access_points) const
{
  const OverlapOptions& overlap = options_.overlap;
  const double margin = unshiftedMargin(parts, distance_weight);
  if (!local_access_points || !overlap.unheard_rule || overlap.score != "combined") return margin;
  // A vertex that hears access points of a part of the building the grid robot never reached
  // is in that part; one that hears only the map's, where other vertices of its robot do not,
  // is near it (OverlapOptions::unheard_rule).
  if (parts.known_share < 1.0 - overlap.unheard_share - 1e-9)
    return std::min(margin, -overlap.heard_shift);
  return margin + overlap.heard_shift;
}

double GridModel::unshiftedMargin(const OverlapParts& parts, double distance_weight) const
{
  const std::string& score = options_.overlap.score;
  if (score == "distance") return parts.distance;
  if (score == "excess") return parts.excess;
  // A deficit says "elsewhere"; hearing all the nearest scans heard says little more than the
  // distance does (a weak map scan is matched by weak readings), so the deficit only lowers.
  double distance = parts.distance;
  if (options_.overlap.deficit) distance += std::min(0.0, parts.deficit);
  const double combined =
      options_.overlap.excess_only_lowers
          ? distance + std::min(0.0, parts.excess)
          : (distance_weight * distance + parts.excess) / (distance_weight + 1.0);
  // Scattered nearest scans say "no one place of this map"; compact ones say no more than the
  // signal distance already does, so the dispersion too only lowers.
  return options_.overlap.dispersion ? combined + std::min(0.0, parts.dispersion) : combined;
}

OverlapParts GridModel::overlapParts(const Neighbours& nearest,
                                     const std::vector<WifiReading>& readings,
                                     double offset_db) const
{
  OverlapParts parts;
  parts.distance = distanceMargin(nearest);
  parts.excess = excessMargin(readings, offset_db);
  parts.deficit = deficitMargin(nearest, readings, offset_db);
  parts.dispersion = dispersionMargin(nearest);
  std::size_t known = 0;
  for (const WifiReading& reading : readings) known += access_points_.find(reading.bssid) >= 0;
  parts.known_share =
      readings.empty() ? 0.0 : static_cast<double>(known) / static_cast<double>(readings.size());
  return parts;
}

OverlapParts OverlapParts::clipped() const
{
  const auto clip = [](double margin) { return std::clamp(margin, -kPartClip, kPartClip); };
  OverlapParts out = *this;
  out.distance = clip(distance);
  out.excess = clip(excess);
  out.deficit = clip(deficit);
  out.dispersion = clip(dispersion);
  return out;
}

double GridModel::classifierDecision(const FeatureVector& row) const
{
  if (!classifier_)
    throw std::logic_error("grid model '" + name_ + "' has no one-class classifier");
  FeatureMatrix one(1, row.size());
  one.row(0) = row;
  return classifier_->decision(one)[0];
}

}  // namespace wifi_map_merge
