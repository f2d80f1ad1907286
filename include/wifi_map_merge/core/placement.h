// Placement of appearance vertices in a grid map (Sec. IV-B/C): the mixture of a vertex
// aggregated with its neighbours', k-NN regression weighted by it (Algorithm 2), and the
// iterative pruning of far components (Algorithm 3); or, in the improved mode, each vertex's
// own estimate fused with its neighbours' by their precisions.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "wifi_map_merge/core/correspondence.h"
#include "wifi_map_merge/core/grid_model.h"

namespace wifi_map_merge
{
/// Where a vertex lies in a grid map's frame.
struct PlacementResult
{
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  /// Metres: the weighted spread of the regression's scans (fused: the fused estimate's std).
  double sigma = 0.0;
};

/// What placement needs of one vertex in one grid map.
struct VertexEvidence
{
  Gmm gmm;                ///< Algorithm 1 from the forest's votes
  Neighbours neighbours;  ///< nearest grid scans in signal space (for Algorithm 2)
  /// The vertex's estimate from its own mixture alone (ownEstimate), when already computed.
  std::optional<PlacementResult> own;
};

/// An edge of the appearance graph between two vertices placed in the same grid map.
struct PlacementEdge
{
  int neighbour = 0;    ///< index into the placed vertices
  double weight = 1.0;  ///< already scaled (see aggregationWeights)
};

/// Algorithm 2: weighted mean of the nearest scans' positions, each weighted by the
/// aggregated mixture's density there, times (signal distance)^-distance_power. Falls back to
/// inverse-distance weights where the mixture gives no density to any of them.
PlacementResult regressPosition(const Gmm& aggregated, const Neighbours& neighbours,
                                const GridModel& model, double distance_power = 0.0);

/// Algorithm 2 on the vertex's own mixture: no neighbour (the cached `own` when there is one).
PlacementResult ownEstimate(const VertexEvidence& evidence, const GridModel& model,
                            double distance_power);

/// The scans of both lists once each, every distance relative to the nearest of its own list
/// (signal distances in two feature spaces are not comparable; ratios are).
Neighbours unionOfNeighbours(const Neighbours& a, const Neighbours& b);

/// The aggregated mixture of vertex i: its own plus each neighbour's, scaled by the edge
/// weight; neighbours whose position lies at r_max or more from i's position, and components
/// at r_max or more from it, are left out (Algorithm 3's pruning) when `positions` is given.
Gmm aggregateGmm(int vertex, const std::vector<VertexEvidence>& evidence,
                 const std::vector<std::vector<PlacementEdge>>& adjacency,
                 const std::vector<Eigen::Vector2d>* positions, double r_max);

/// The median of all raw similarity weights (1 with no edge).
double medianEdgeWeight(const std::vector<std::vector<std::pair<int, double>>>& raw);
/// One vertex's raw weights scaled to [0, neighbour_weight]: w / median, capped at 1.
std::vector<PlacementEdge> scaledEdges(const std::vector<std::pair<int, double>>& raw,
                                       double median, double neighbour_weight);
/// scaledEdges of every vertex, with the median of all the weights.
std::vector<std::vector<PlacementEdge>> aggregationWeights(
    const std::vector<std::vector<std::pair<int, double>>>& raw, double neighbour_weight);

/// Scales each vertex's edges down so that they weigh at most `cap` together: an image similar
/// to many others (repeated textures) does not let its neighbours' mixtures drown its own.
std::vector<std::vector<PlacementEdge>> capNeighbourWeight(
    std::vector<std::vector<PlacementEdge>> adjacency, double cap);

/// r_max = mean + 3 std of the distances between placed neighbours.
double maximumNeighbourDistance(const std::vector<Eigen::Vector2d>& positions,
                                const std::vector<std::vector<PlacementEdge>>& adjacency);

/// The variance of the physical offset between two neighbouring vertices, from their own
/// estimates: E|p_i - p_j|^2 over the edges less the estimates' own variances (each
/// estimateVariance), at least kMinNeighbourOffsetVariance.
double neighbourOffsetVariance(const std::vector<PlacementResult>& own,
                               const std::vector<std::vector<PlacementEdge>>& adjacency);
/// sigma^2 of an own estimate, sigma at least kMinEstimateSigma: a vertex whose scans all sit
/// at one spot is not exact.
double estimateVariance(const PlacementResult& own);
constexpr double kMinEstimateSigma = 0.25;            ///< metres
constexpr double kMinNeighbourOffsetVariance = 0.05;  ///< m^2

/// Vertex i's own estimate fused with each neighbour's own estimate, as independent
/// measurements of its position: precision 1 / estimateVariance for its own, edge weight /
/// (offset_variance + the neighbour's variance) for a neighbour's. sigma: the fused std.
PlacementResult fuseWithNeighbours(int vertex, const std::vector<PlacementResult>& own,
                                   const std::vector<std::vector<PlacementEdge>>& adjacency,
                                   double offset_variance);

/// Robust least squares over the whole graph: minimises, over the positions p of the placed
/// vertices, sum_i rho_u(|p_i - own_i|^2 / var_i) + sum_edges w_ij rho_e(|p_i - p_j|^2 /
/// offset_variance), with Cauchy losses rho (an aliased edge, joining look-alike places far
/// apart, or a WiFi estimate metres off, stops pulling once it disagrees with the rest), by
/// iteratively reweighted Gauss-Seidel sweeps over `work` (the others stay at `results`).
/// `results` holds the starting positions and receives the solution; sigma: the std of each
/// position given its neighbours'.
void placeOnGraph(const std::vector<PlacementResult>& own,
                  const std::vector<std::vector<PlacementEdge>>& adjacency, double offset_variance,
                  const std::vector<int>& work, std::vector<PlacementResult>& results,
                  double epsilon, int max_iterations);
constexpr double kGraphUnaryScale = 3.0;  ///< Cauchy scale of the own estimate's residual, in std
constexpr double kGraphEdgeScale = 3.0;   ///< of an edge's length, in neighbour-offset std

enum class RefinementMethod
{
  kMixture,  ///< the paper: Algorithm 2 on the aggregated mixture, then Algorithm 3
  kFusion,   ///< own estimates fused with the neighbours' by precision (fuseWithNeighbours)
  kGraph,    ///< every position at once against all edges (placeOnGraph)
};

struct RefinementOptions
{
  bool use_edges = true;  ///< false: each vertex alone (no aggregation, no pruning)
  RefinementMethod method = RefinementMethod::kMixture;
  bool prune = true;  ///< Algorithm 3's iterations (kMixture)
  double epsilon = 0.01;
  int max_iterations = 20;
  double distance_power = 0.0;  ///< of regressPosition
};

/// Places every vertex. kMixture: aggregated regression, then Algorithm 3 until the mean move
/// < epsilon; kFusion: each own estimate (ownEstimate) fused with its neighbours'
/// (fuseWithNeighbours). `active` (optional) restricts the work to those vertices, the others
/// keeping `previous`.
std::vector<PlacementResult> placeVertices(const std::vector<VertexEvidence>& evidence,
                                           const std::vector<std::vector<PlacementEdge>>& adjacency,
                                           const GridModel& model, const RefinementOptions& options,
                                           std::vector<PlacementResult> previous = {},
                                           const std::vector<int>* active = nullptr,
                                           double* r_max_used = nullptr);

}  // namespace wifi_map_merge
