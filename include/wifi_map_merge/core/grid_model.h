// Everything learned from one grid map's WiFi log, trained once and shared read-only: the
// position clusters, the forest over cluster labels, the overlap model and its calibration.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wifi_map_merge/core/clustering.h"
#include "wifi_map_merge/core/correspondence.h"
#include "wifi_map_merge/core/features.h"
#include "wifi_map_merge/core/one_class.h"
#include "wifi_map_merge/core/progress.h"
#include "wifi_map_merge/core/signal_index.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
/// The overlap confidence: the probability that a vertex's label is right, from the
/// decision's cost gap (the cost of the best other label less that of the chosen one, after
/// graph smoothing) and the strength of the vertex's own evidence (log(1 + |margin|) of its
/// unclipped margin in its label's grid map; for a vertex put outside, in the grid map it came
/// closest to). A label carried by the neighbours against weak own evidence is less sure, and
/// where the evidence does not separate the sides every margin sits near zero, so a whole map
/// is then reported uncertain. Logistic in both; the constants are fit on the sweep's tuning
/// part and the fit sweep (bench/fit_confidence.py) and checked on its reporting part.
struct ConfidenceCalibration
{
  // bench/fit_confidence.py: the tuning part of bench/sweep_parts.txt and the fit sweep.
  double intercept = -0.1131;
  double gap_slope = 0.0464;
  double margin_slope = 0.9171;  ///< of log(1 + |margin|)
  double probability(double gap, double margin_strength) const;
};

struct OverlapOptions
{
  /// "calibrated" (default: distance to the k nearest scans, threshold calibrated on the grid
  /// map itself at boundary_radius) or a one-class classifier of the paper: svm, pca,
  /// kmeans, nnratio, gaussian.
  std::string method = "calibrated";
  std::string parameters_file;   ///< the classifiers' parameters; empty: built-in defaults
  double boundary_radius = 2.0;  ///< metres from the grid robot's log that still count as inside
  double boundary_quantile = 0.7;
  int neighbours = 3;  ///< k of the distance score
  /// What the calibrated margin looks at: "distance" (signal distance to the k nearest
  /// scans), "excess" (dB by which a vertex hears access points louder than the grid robot
  /// ever did: robust to holes in the log, since being near a map never makes a reading
  /// stronger than the loudest the map saw) or "combined" (their weighted mean: the distance
  /// margin weighs 1, or less under adapt_distance_weight, against the excess margin's 1).
  std::string score = "combined";
  double excess_tolerance_db = 0.0;  ///< dB of excess forgiven per access point
  /// dB of excess counted at most per access point (0: no cap). One access point far louder
  /// than the map ever heard it (a doorway's line of sight, a moved or replaced access point,
  /// a phone's odd antenna) says little; leaving the map makes many of them louder at once.
  double excess_cap_db = 4.0;
  double excess_quantile = 0.97;  ///< of the boundary scans' excess: the threshold
  /// "combined": the excess margin only lowers the distance margin (louder than the map ever
  /// heard says "elsewhere"; not louder says nothing: a vertex far outside hears the map's
  /// access points weaker, never louder).
  bool excess_only_lowers = true;
  /// Also score the *deficit* ("combined" only, with the distance's weight): access points the
  /// nearest grid scans heard at deficit_strong_dbm or louder that the vertex hears more than
  /// deficit_tolerance_db weaker or not at all, at most excess_cap_db counted per access point.
  /// Any card hears a strong access point, so this is the part of the signal distance that
  /// says "elsewhere": it only lowers the distance margin (hearing all that a weak map scan
  /// heard proves little).
  bool deficit = true;
  double deficit_strong_dbm = -80.0;
  double deficit_tolerance_db = 5.0;
  double deficit_quantile = 0.9;  ///< of the boundary scans' deficit: the threshold
  /// Also veto ("combined" only) a vertex whose dispersion_neighbours nearest scans in signal
  /// space lie scattered across the map: it matches no one place of it, as a vertex from
  /// elsewhere does when the map's signals are alike far apart (sparse or crowdsourced maps).
  /// Only lowers the combined margin, by how far the scatter exceeds that of the map's own
  /// boundary samples (their dispersion_quantile, at least boundary_radius).
  bool dispersion = true;
  int dispersion_neighbours = 8;
  double dispersion_quantile = 0.95;
  bool estimate_card_offset = true;
  /// Ignore an access point the grid robot never heard that at least 30 % of the vertices its
  /// known access points call inside do hear: installed after the survey, not a sign of being
  /// elsewhere (an access point of an unmapped area is heard only near that area).
  bool ignore_new_access_points = true;
  /// Weigh the distance margin down for a robot on whose vertices it often contradicts the
  /// excess score (another phone, another day, access points gone: far in signal space even
  /// where it overlaps, while never louder than the map). Off by default: on the sweep's
  /// tuning part it left the excess alone on maps mostly outside, which then called nearly
  /// everything inside (the excess cannot see a vertex that hears the map only weaker).
  bool adapt_distance_weight = false;
  /// Where the grid map's access points are a part of the building's ("combined" only): when
  /// at least unheard_vertices of the robot's vertices hear access points no grid map heard
  /// (those new since the survey left out) on more than unheard_share of their readings, a
  /// vertex that hears that many the map never heard is outside it, and one that hears fewer
  /// is inside from a margin of -heard_shift on. Which access points a vertex hears does not depend
  /// on its card or day, where the signal distance does: another phone or another month puts
  /// vertices inside a map a few spreads below its calibrated threshold. A robot that hears only
  /// the map's access points everywhere (a simulated building, a map covering its whole floor)
  /// learns nothing from this and keeps the threshold. Chosen on the sweep's tuning part (README).
  bool unheard_rule = true;
  double unheard_share = 0.05;
  double unheard_vertices = 0.05;
  double heard_shift = 2.0;
  bool graph_smoothing = true;
  double smoothing_strength = 1.0;  ///< cost of disagreeing with all of a vertex's neighbours
  ConfidenceCalibration confidence;
};

constexpr int kImprovedTrees = 50;

struct EngineOptions
{
  ClusteringOptions clustering;
  FeatureOptions features;  ///< rssi_offset_db is set per map pair by the card estimate
  /// 50 trees, not the paper's 250 (paper() has those): on the sweep's tuning part the
  /// placements of 50 and 250 trees agree within 0.005 of the error against plain k-NN, far
  /// within the forest seed's own scatter (0.03), and 50 train in a fifth of the time. The
  /// forest serves only placement (its mixture), never the overlap decision.
  ForestOptions forest{kImprovedTrees};
  OverlapOptions overlap;
  double gmm_sigma = 0.0;         ///< 0: from the spacing of neighbouring centroids
  int regression_neighbours = 8;  ///< k of Algorithm 2
  /// Algorithm 2 weighs each of the k scans by the mixture's density there; this also weighs
  /// it by (signal distance)^-power: the mixture says where the forest and the graph agree,
  /// the distance how well that scan matches (0: the paper's weights).
  double regression_distance_power = 4.0;
  /// For a robot whose readings do not match the grid robot's (distance weight below 0.5),
  /// the regression's scans are also the k nearest in plain dBm: the two feature spaces fail
  /// differently across devices, and the mixture's density arbitrates between them.
  bool dbm_neighbours_on_mismatch = true;
  /// "gmm" (the paper's forest, mixture and regression) or "knn": plain weighted k-NN
  /// fingerprinting with k = baseline_neighbours on dBm features, for comparison.
  std::string placement = "gmm";
  int baseline_neighbours = 3;
  bool refine = true;  ///< use the graph's edges in placement
  /// "graph" (all placed vertices at once: robust least squares of their own estimates
  /// against the graph's edges), "fusion" (each vertex's own estimate fused with its direct
  /// neighbours' by precision) or "mixture" (the paper: the aggregated mixture of Algorithm 2,
  /// pruned by Algorithm 3).
  std::string refine_method = "fusion";
  double refine_epsilon = 0.01;  ///< metres: stop when the mean move is below it
  int refine_max_iterations = 20;
  double neighbour_weight = 1.0;  ///< scale of an edge's weight in the aggregated mixture

  /// Throws std::invalid_argument naming the option to fix.
  void validate() const;
  /// The paper's pipeline: dBm features, one-class SVM, no card estimate, no smoothing.
  static EngineOptions paper();
};

/// Seconds spent in each part of GridModel::train.
struct TrainingTimes
{
  double features = 0.0;  ///< feature matrices and signal indexes
  double clustering = 0.0;
  double forest = 0.0;
  double calibration = 0.0;  ///< the overlap model
  TrainingTimes& operator+=(const TrainingTimes& other)
  {
    features += other.features;
    clustering += other.clustering;
    forest += other.forest;
    calibration += other.calibration;
    return *this;
  }
};

/// The parts of one vertex's calibrated overlap evidence in one grid map, each a margin in
/// units of its own calibration spread (> 0 looks inside).
struct OverlapParts
{
  static constexpr double kPartClip = 5.0;
  double distance = 0.0;    ///< distanceMargin
  double excess = 0.0;      ///< excessMargin
  double deficit = 0.0;     ///< deficitMargin
  double dispersion = 0.0;  ///< dispersionMargin (+infinity for a map too small for it)
  /// Share of the vertex's readings (by count) from access points the map heard: offset-free.
  double known_share = 0.0;
  /// The margins clipped to +-kPartClip (for reports: a tiny map's dispersion is infinite).
  OverlapParts clipped() const;
};

class GridModel;
class PackedWifiMap;

/// What an extended model (GridModel::extend) added to the model it grew from: enough for a
/// merger holding that model to re-read only the vertices the new scans can change.
struct GridModelGrowth
{
  std::weak_ptr<const GridModel> base;
  std::size_t base_scans = 0;  ///< scans [base_scans, scans) are new
  int base_columns = 0;        ///< columns from base_columns on are access points new to it
  /// Per base column: the base's loudest reading where the new scans heard it louder, else
  /// +infinity. A reading's excess moves only if it was already above the base's loudest.
  std::vector<float> louder_than;
  /// The new scans alone, in the feature index's representation and the model's columns.
  SignalIndex added;
};

class GridModel
{
 public:
  /// Trains everything for one grid map. Throws std::invalid_argument for an empty map.
  /// `progress` (may be null) hears the stages "train <map>: index", "...: clusters",
  /// "...: forest" (one item a tree) and "...: calibration" (one item a boundary sample).
  static std::shared_ptr<const GridModel> train(const GridWifiMap& map,
                                                const EngineOptions& options,
                                                const ProgressSink* progress = nullptr);
  /// The same model; the map's readings are released once indexed, before the forest grows
  /// (at 100x the paper's size they are 0.6 GB, the forest's peak with them).
  static std::shared_ptr<const GridModel> train(GridWifiMap&& map, const EngineOptions& options,
                                                const ProgressSink* progress = nullptr);
  /// The same model from the map packed (the live merger receives and keeps maps packed: at
  /// 100x the paper's size 80 MB where the GridWifiMap is 0.5 GB).
  static std::shared_ptr<const GridModel> train(const PackedWifiMap& map,
                                                const EngineOptions& options,
                                                const ProgressSink* progress = nullptr);

  /// `base` with `scans` appended, without training anything again: the scans join both signal
  /// indexes, the access points and the loudest readings; the clusters, the forest, the
  /// calibration and gmm sigma stay the base's (the new scans are neighbours, the regression's
  /// and the overlap score's, but no forest label until a full train). For a map that grew a
  /// little since its last full train: at 100x the paper's size 100 scans cost 17-25 ms (the
  /// indexes share the base's rows and postings) where train() costs seconds. Null for a
  /// one-class classifier's model (the paper's classifier must be trained again) or when
  /// `scans` is empty.
  static std::shared_ptr<const GridModel> extend(const std::shared_ptr<const GridModel>& base,
                                                 const std::vector<GridScan>& scans);
  /// Set on a model made by extend(); null for a trained one.
  const GridModelGrowth* growth() const { return growth_.get(); }
  /// Scans in the model (the forest's training rows are the first scansInForest() of them).
  std::size_t scans() const { return positions_.size(); }
  std::size_t scansInForest() const { return cluster_of_scan_.size(); }

  const std::string& name() const { return name_; }
  const AccessPointIndex& accessPoints() const { return access_points_; }
  const std::vector<Eigen::Vector2d>& positions() const { return positions_; }
  const std::vector<PositionCluster>& clusters() const { return clusters_; }
  const std::vector<Eigen::Vector2d>& centroids() const { return centroids_; }
  const WifiForest& forest() const { return *forest_; }
  double gmmSigma() const { return gmm_sigma_; }
  /// Scan `scan`'s reading of access point `column` in dBm, kUnheardRssi when not heard.
  float rssiAt(int scan, int column) const;
  const EngineOptions& options() const { return options_; }

  /// Scans nearest to a feature row; `outside_energy` counts access points this map never heard.
  Neighbours nearest(const FeatureVector& row, float outside_energy, int count) const;

  /// Nearest scans by plain dBm distance (the k-NN fingerprinting baseline).
  Neighbours nearestInDbm(const FeatureVector& dbm_row, int count) const;

  /// Calibrated overlap margin: > 0 inside, in units of the calibration spread.
  /// `nearest`: the query's nearest scans (at least options().overlap.neighbours and
  /// dispersion_neighbours of them);
  /// `distance_weight` in [0, 1]: the distance margin's weight against the excess margin's 1;
  /// a negative deficit margin is added to the distance margin, a negative dispersion margin
  /// to the result.
  double overlapMargin(const Neighbours& nearest, const std::vector<WifiReading>& readings,
                       double offset_db, double distance_weight = 1.0) const;
  /// Every part of the calibrated evidence at once; overlapMargin is combinedMargin of them.
  OverlapParts overlapParts(const Neighbours& nearest, const std::vector<WifiReading>& readings,
                            double offset_db) const;
  /// The margin options().overlap.score makes of the parts (see overlapMargin); with
  /// `local_access_points` (the robot often hears access points the map never heard:
  /// OverlapOptions::unheard_rule), shifted by the vertex's known_share.
  double combinedMargin(const OverlapParts& parts, double distance_weight = 1.0,
                        bool local_access_points = false) const;
  /// combinedMargin without the unheard rule's shift.
  double unshiftedMargin(const OverlapParts& parts, double distance_weight) const;
  /// The parts of the calibrated margin: signal distance to the nearest scans, excess, deficit.
  double distanceMargin(const Neighbours& nearest) const;
  /// `heard_only`: as if the readings of access points the map never heard were not there.
  double excessMargin(const std::vector<WifiReading>& readings, double offset_db,
                      bool heard_only = false) const;
  double deficitMargin(const Neighbours& nearest, const std::vector<WifiReading>& readings,
                       double offset_db) const;
  /// Mean over the first options().overlap.neighbours of `nearest` of the dB by which the
  /// readings fall short of each access point the scan heard strongly, less the tolerance,
  /// each term at most the excess cap.
  double deficitStrength(const Neighbours& nearest, const std::vector<WifiReading>& readings,
                         double offset_db) const;
  /// Metres: the mean distance of the first options().overlap.dispersion_neighbours scans of
  /// `nearest` from their centroid.
  double dispersion(const Neighbours& nearest) const;
  /// (threshold - dispersion) / spread; +infinity for a map too small to calibrate it.
  double dispersionMargin(const Neighbours& nearest) const;
  /// The distance margin's weight for a robot on whose contested vertices (one part says
  /// inside) the two parts disagree at `rate`: 1 up to kAgreeingRate, 0 from kDisagreeingRate.
  static double distanceWeight(double rate);
  static constexpr double kAgreeingRate = 0.2;
  static constexpr double kDisagreeingRate = 0.35;
  /// Sum over the readings of the dB by which each exceeds the loudest the map heard of
  /// that access point (kUnheardRssi for one it never heard), less the tolerance, each term
  /// at most the cap. `heard_only`: as excessMargin's.
  double excessStrength(const std::vector<WifiReading>& readings, double offset_db,
                        bool heard_only = false) const;
  /// The paper's one-class decision (> 0 inside); only for a classifier method.
  double classifierDecision(const FeatureVector& row) const;
  bool usesClassifier() const { return classifier_ != nullptr; }

  const TrainingTimes& trainingTimes() const { return training_times_; }
  double calibrationThreshold() const { return threshold_; }
  double calibrationSpread() const { return spread_; }

 private:
  GridModel();
  GridModel(const GridModel&) = default;  // extend(): shares the forest and the classifier
  void calibrate(const ProgressSink* progress);
  /// One of the map's scans scored as a vertex just outside it would be, against the scans
  /// farther than boundary_radius; all -1 when fewer than k are that far.
  struct BoundarySample
  {
    double score = -1.0, deficit = -1.0, dispersion = -1.0;
  };
  BoundarySample boundarySample(std::size_t scan) const;
  /// train()'s body, whatever holds the map: `index` fills the signal indexes, the loudest
  /// readings and the positions; `classify` trains the paper's classifier (only for a classifier
  /// method); `read` is called once neither is needed, before the clusters and the forest.
  static std::shared_ptr<const GridModel> train(const std::string& name,
                                                const EngineOptions& options,
                                                const ProgressSink* progress,
                                                const std::function<void(GridModel&)>& index,
                                                const std::function<void(GridModel&)>& classify,
                                                const std::function<void()>& read);
  /// The signal indexes of the map's scans, the loudest reading per access point, positions.
  void indexScans(const GridWifiMap& map);
  void indexScans(const PackedWifiMap& map);
  /// loudest_ from the dBm index's postings.
  void findLoudest();
  /// Both indexes' rows of one scan (each reading's column in access_points_).
  void addScanRows(const GridScan& scan, const std::vector<int>& columns);
  void trainOverlapClassifier(const std::vector<GridScan>& scans);
  void calibrateExcess(const std::vector<std::size_t>& samples, ProgressStage& progress);
  /// deficitStrength for readings given as (column, dBm shifted by 100), sorted by column.
  double deficitOf(RowEntries heard, const std::vector<int>& scans) const;
  /// One reading's part of the excess: `louder_by` dB above the loudest, less the tolerance,
  /// capped.
  double excessTerm(double louder_by) const;
  /// The mean distance of the scans' positions from their centroid, in metres.
  double dispersionOf(const std::vector<int>& scans) const;
  /// The mean signal distance to the first options().overlap.neighbours of `neighbours`.
  double distanceScore(const Neighbours& neighbours) const;

  std::string name_;
  EngineOptions options_;
  AccessPointIndex access_points_;
  SignalIndex feature_index_;
  SignalIndex rssi_index_;
  std::vector<Eigen::Vector2d> positions_;
  std::vector<PositionCluster> clusters_;
  std::vector<Eigen::Vector2d> centroids_;
  std::vector<int> cluster_of_scan_;
  std::shared_ptr<const WifiForest> forest_;
  double gmm_sigma_ = 1.0;
  double threshold_ = 0.0;
  double spread_ = 1.0;
  Eigen::VectorXf loudest_;  ///< per access point, dBm
  double excess_threshold_ = 0.0;
  double excess_spread_ = 1.0;
  double deficit_threshold_ = 0.0;
  double deficit_spread_ = 1.0;
  double dispersion_threshold_ = 0.0;
  double dispersion_spread_ = 1.0;
  std::shared_ptr<const OneClassClassifier> classifier_;
  TrainingTimes training_times_;
  std::shared_ptr<const GridModelGrowth> growth_;
};

}  // namespace wifi_map_merge
