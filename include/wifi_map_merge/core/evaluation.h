// Scores a merge against ground truth: the overlap decision and the placement error.
#pragma once

#include <string>
#include <vector>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
struct MergeEvaluation
{
  std::size_t vertices = 0;       ///< vertices with truth
  std::size_t missing = 0;        ///< truth vertices absent from the result
  double overlap_accuracy = 0.0;  ///< right map, or rightly none
  double precision = 0.0;         ///< of the vertices placed, the fraction in the right map
  double recall = 0.0;            ///< of the vertices truly inside a map, the fraction placed there
  std::size_t placed_right = 0;   ///< placed in the right map: the error's population
  double mean_error = 0.0;        ///< metres
  double median_error = 0.0;
  double p90_error = 0.0;
  std::vector<double> errors;  ///< one per vertex placed right
};

MergeEvaluation evaluateMerge(const std::vector<VertexPlacement>& placements,
                              const std::vector<TruthVertex>& truth);

/// "key: value" lines, one figure per line.
std::string formatEvaluation(const MergeEvaluation& evaluation);

}  // namespace wifi_map_merge
