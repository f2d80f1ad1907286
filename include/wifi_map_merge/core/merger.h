// The merging API (after multirobot_map_merge's small verb set): feed grid maps and
// appearance maps, decide overlap, place, refine, read the placements. Incremental: adding
// vertices to a merged appearance map re-evaluates only them and their neighbourhoods; adding
// or replacing one grid map re-evaluates the vertices against that grid map only.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "wifi_map_merge/core/grid_model.h"
#include "wifi_map_merge/core/placement.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
/// The overlap decision for one appearance map against every grid map.
struct OverlapSummary
{
  std::string appearance_map;
  std::size_t vertices = 0;
  std::map<std::string, std::size_t> vertices_in;  ///< grid map -> vertices judged inside it
  std::size_t vertices_outside = 0;
  std::map<std::string, double> card_offset_db;   ///< grid map -> estimated card offset
  std::map<std::string, double> distance_weight;  ///< grid map -> the distance margin's weight
  /// grid map -> access points ignored as new since its survey
  std::map<std::string, std::size_t> new_access_points;
  /// grid map -> the robot often hears access points no grid map heard, so the unheard rule
  /// applies to this map (OverlapOptions::unheard_rule)
  std::map<std::string, bool> unheard_rule;
  /// grid map -> vertices inside it only through the unheard rule's shift (their margin less
  /// heard_shift is not above 0)
  std::map<std::string, std::size_t> inside_by_shift;
  /// The expected share of right labels: the confidences are calibrated probabilities.
  double mean_confidence = 0.0;

  static constexpr std::size_t kMinVerticesToDecide = 2;
  static constexpr double kUncertainBelow = 0.8;  ///< expected share of right labels
  /// A map more than this share of whose inside vertices the shift alone put there: on walks
  /// wholly outside the map the shift makes most of the false overlap (README, "Generalisation";
  /// chosen on the sweep's tuning part).
  static constexpr double kShiftAloneAbove = 0.5;
  bool tooFewToDecide() const { return vertices < kMinVerticesToDecide; }
  /// The grid maps most of whose overlap rests on the unheard rule's shift alone.
  std::vector<std::string> restingOnTheShift() const;
  /// The decision as a whole is shaky (for instance nearly all vertices inside at low
  /// margins, or an overlap the unheard rule's shift alone makes): report it so, not as a
  /// clean success.
  bool uncertain() const
  {
    return tooFewToDecide() || mean_confidence < kUncertainBelow || !restingOnTheShift().empty();
  }
  /// "too few vertices to decide", "uncertain (expected accuracy 0.71)" or
  /// "expected accuracy 0.93".
  std::string verdict() const;
};

/// One vertex's overlap evidence in one grid map: for reports and for fitting the learned
/// score (bench/fit_overlap.py).
struct EvidenceRow
{
  std::string appearance_map;
  VertexId id = 0;
  std::string grid_map;
  OverlapParts parts;
  double margin = 0.0;     ///< the unary margin the decision used
  double offset_db = 0.0;  ///< the card offset it was read with
  std::string label;       ///< the grid map the vertex was placed in; empty: none
  double gap = 0.0;        ///< the decision's cost gap (OverlapOptions::confidence's input)
};

/// Time spent in each stage by the last calls, seconds.
struct StageTimes
{
  double train = 0.0;
  TrainingTimes training;  ///< train's parts, summed over the grid maps
  double evaluate = 0.0;   ///< per-vertex features, overlap margins, votes, neighbours
  double overlap = 0.0;
  double place = 0.0;
  /// (vertex, grid map) pairs evaluated: a new vertex costs one a grid map, a new or retrained
  /// grid map one a vertex.
  std::size_t evaluations = 0;
  /// (vertex, grid map) pairs whose placement evidence (the forest's mixture, the own
  /// estimate) was read: only vertices placed in a grid map need it there.
  std::size_t placement_reads = 0;
  /// Card-offset votes read (a sampled vertex at one pass's offset): a re-read of a grown map
  /// reads those of the vertices new since, the rest are kept from the last read.
  std::size_t offset_votes = 0;
  /// Vertices read again in a grid map because the scans its model was extended by can change
  /// their evidence (Merger::setGridModel).
  std::size_t grown_rereads = 0;
};

struct MapEstimates;  // src/core/merger_state.h
class Merger;

/// A vertex as the merger holds it: never changed once added (replacing a vertex puts a new one
/// in its place), so snapshots share it instead of copying its readings.
using SharedVertex = std::shared_ptr<const AppearanceVertex>;

/// An appearance map as the merger holds it: vertices in its order (shared with the merger),
/// edges once each.
struct AppearanceSnapshot
{
  std::string name;
  std::vector<SharedVertex> vertices;
  std::vector<AppearanceEdge> edges;
  /// Per vertex, the grid map it is placed in ("" outside): a retrained grid model reads the
  /// placement evidence of these in advance.
  std::vector<std::string> placed_in;
};

/// A grid model with a snapshot of the merger's appearance maps evaluated against it, made
/// away from the merger (Merger::prepareGridModel, on any thread) so that handing it in
/// (Merger::setGridModel) leaves only the vertices that came since to evaluate.
class PreparedGridModel
{
 public:
  PreparedGridModel();
  PreparedGridModel(PreparedGridModel&&) noexcept;
  PreparedGridModel& operator=(PreparedGridModel&&) noexcept;
  ~PreparedGridModel();
  const std::shared_ptr<const GridModel>& model() const { return model_; }

 private:
  friend class Merger;
  std::shared_ptr<const GridModel> model_;
  std::unique_ptr<Merger> evaluated_;  ///< a merger of the snapshot and this one model
};

class Merger
{
 public:
  explicit Merger(const EngineOptions& options = EngineOptions());
  ~Merger();

  // --- feed
  /// Adds or replaces a grid map; trains its model now.
  void setGridMap(const GridWifiMap& map);
  /// The same, releasing the map's readings as soon as they are indexed (a building's WiFi log
  /// is most of a large merge's memory until then).
  void setGridMap(GridWifiMap&& map);
  /// The same from a packed map (GridModel::train gives it the unpacked map's model).
  void setGridMap(const PackedWifiMap& map);
  /// Adds or replaces a grid map whose model was trained elsewhere (e.g. in a worker thread).
  /// A model GridModel::extend() grew from the one it replaces keeps the estimates (card
  /// offset, ...) and the evidence of every vertex the new scans cannot change: only vertices
  /// that hear an access point new to the map or louder there, or to which a new scan is
  /// nearer than the farthest neighbour they were read with, are evaluated again.
  void setGridModel(std::shared_ptr<const GridModel> model);
  /// The same with its evaluations of the snapshot's vertices: those still here with the
  /// same readings keep them; the rest (and appearance maps new since) are evaluated by the
  /// next merge. Its estimates (card offset, ...) are the snapshot's.
  void setGridModel(PreparedGridModel&& prepared);
  /// Every appearance map, for prepareGridModel: the vertices are shared, not copied.
  std::vector<AppearanceSnapshot> snapshot() const;
  /// `model` with `maps` evaluated against it as setGridModel's next merge would; touches no
  /// merger, so it may run on another thread while this one merges on.
  static PreparedGridModel prepareGridModel(std::shared_ptr<const GridModel> model,
                                            const std::vector<AppearanceSnapshot>& maps,
                                            const EngineOptions& options);
  void removeGridMap(const std::string& name);
  /// Tells `sink` (empty: nobody) the stages of the calls that follow: GridModel::train's in
  /// setGridMap, "evaluate <appearance map>" (one item a vertex), "overlap <appearance map>",
  /// "place <appearance map>" (one item a grid map). See core/progress.h.
  void setProgress(ProgressSink sink) { progress_ = std::move(sink); }
  /// Adds vertices and edges to an appearance map (created when new). Edges may join new and
  /// old vertices; a vertex id already present is replaced. Throws std::invalid_argument for
  /// an edge to an unknown vertex or a weight <= 0, adding nothing of that call.
  void addVertices(const std::string& appearance_map, const std::vector<AppearanceVertex>& vertices,
                   const std::vector<AppearanceEdge>& edges);
  void addAppearanceMap(const AppearanceMap& map)
  {
    addVertices(map.name, map.vertices, map.edges);
  }

  /// At most `n` re-reads of grown estimates per decideOverlap (a grid map's estimates for an
  /// appearance map whose vertex count grew by half since they were read), the most overdue
  /// first; the rest stay due for the next call. 0 (the default, as `wmm merge`): all. A live
  /// merger bounds so the time of one merge: each re-read may evaluate a whole column again.
  void setGrowthRereadsPerMerge(std::size_t n) { growth_rereads_per_merge_ = n; }
  /// Re-reads the last decideOverlap left due under that bound.
  bool growthRereadsDue() const { return growth_rereads_due_ > 0; }

  // --- verbs (each does only what changed since the last call)
  void decideOverlap();
  void place();
  void merge()
  {
    decideOverlap();
    place();
  }

  // --- read
  std::vector<VertexPlacement> placements() const;
  std::vector<OverlapSummary> overlapSummaries() const;
  /// Every evaluated vertex's evidence in every grid map (calibrated methods only).
  std::vector<EvidenceRow> evidenceRows() const;
  std::vector<std::string> gridMapNames() const;
  std::shared_ptr<const GridModel> gridModel(const std::string& name) const;
  const StageTimes& stageTimes() const { return times_; }
  const EngineOptions& options() const { return options_; }

 private:
  /// One appearance map's vertices, evidence and labels (src/core/merger_state.h).
  struct AppearanceState;
  friend class LabelSmoother;  // merger_labels.cpp
  void setTrainedGridModel(std::shared_ptr<const GridModel> model, double training_seconds);
  /// addVertices with the vertices already shared (a snapshot's, on the prepare thread).
  void addSharedVertices(const std::string& appearance_map,
                         const std::vector<SharedVertex>& vertices,
                         const std::vector<AppearanceEdge>& edges);
  /// Reads the estimates of the grid maps that are new, replaced or due (the vertex count grew
  /// by half since they were read) and evaluates the (vertex, grid map) pairs not evaluated
  /// yet: a grid map whose estimates changed, all its vertices. True when the labels need
  /// smoothing over everything (a whole column or every vertex was evaluated).
  bool evaluate(AppearanceState& state);
  /// setGridModel's re-read of column m after its model was extended (merger_growth.cpp).
  void rereadGrownColumn(AppearanceState& state, std::size_t m);
  /// Marks the grown re-reads beyond growth_rereads_per_merge_ deferred (merger_estimates.cpp).
  void deferGrowthRereads();
  /// Grid map m's estimates for the appearance map (merger_estimates.cpp).
  /// Non-const: they keep the card-offset votes for the next read (AppearanceState::offset_votes).
  MapEstimates estimateMap(AppearanceState& state, std::size_t m);
  double estimateCardOffset(AppearanceState& state, std::size_t m);
  std::unordered_set<std::string> estimateNewAccessPoints(const AppearanceState& state,
                                                          std::size_t m, double offset) const;
  double estimateDistanceWeight(const AppearanceState& state, std::size_t m, double offset,
                                const std::unordered_set<std::string>& new_access_points) const;
  bool estimateLocalAccessPoints(const AppearanceState& state, std::size_t m,
                                 const std::unordered_set<std::string>& new_access_points) const;
  /// After the grid maps changed: each map's local_access_points again, a column read again
  /// only where it changed.
  void refreshLocalAccessPoints(AppearanceState& state) const;
  /// A vertex's readings as grid map m judges them: without the access points new to it.
  const std::vector<WifiReading>& readingsFor(const AppearanceState& state, std::size_t v,
                                              std::size_t m,
                                              std::vector<WifiReading>& buffer) const;
  /// One vertex's evidence in grid map m; safe to run for several pairs at once.
  void evaluateVertex(AppearanceState& state, std::size_t v, std::size_t m) const;
  /// The forest's mixture and the own estimate of `vertices` in grid map `m`, those not read
  /// since their evaluation: only vertices placed there need them, and they cost most of an
  /// evaluation (a vertex outside every map but one would pay them in each).
  void readPlacementEvidence(AppearanceState& state, const std::vector<int>& vertices,
                             std::size_t m);
  void readPlacementEvidence(AppearanceState& state, std::size_t v, std::size_t m) const;
  /// The labels by ICM: over everything, or from the unsettled vertices outwards.
  void smoothLabels(AppearanceState& state, bool everything);
  void placeInMap(AppearanceState& state, std::size_t map);
  void placeByFingerprinting(AppearanceState& state, const std::vector<int>& members,
                             std::size_t map);

  EngineOptions options_;
  std::vector<std::shared_ptr<const GridModel>> grid_models_;
  std::map<std::string, std::unique_ptr<AppearanceState>> appearance_;
  StageTimes times_;
  ProgressSink progress_;
  std::size_t growth_rereads_per_merge_ = 0;
  std::size_t growth_rereads_due_ = 0;
};

}  // namespace wifi_map_merge
