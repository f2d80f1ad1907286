// Known answers for the evaluation of a merge against its truth.
#include <gtest/gtest.h>

#include "wifi_map_merge/core/evaluation.h"

using namespace wifi_map_merge;

TEST(Evaluation, CountsOverlapAndErrorsAgainstTruth)
{
  std::vector<TruthVertex> truth(3);
  truth[0] = {"cam", 0, "a", {0, 0}, {0, 0}};
  truth[1] = {"cam", 1, "a", {1, 0}, {1, 0}};
  truth[2] = {"cam", 2, "", {0, 0}, {9, 9}};
  std::vector<VertexPlacement> placements(3);
  placements[0] = {"cam", 0, "a", {0, 3}, 0.9, 0.1};  // right map, 3 m off
  placements[1] = {"cam", 1, "", {0, 0}, 0.6, 0.0};   // missed
  placements[2] = {"cam", 2, "", {0, 0}, 0.8, 0.0};   // rightly outside
  const MergeEvaluation e = evaluateMerge(placements, truth);
  EXPECT_EQ(e.vertices, 3u);
  EXPECT_NEAR(e.overlap_accuracy, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(e.precision, 1.0, 1e-9);
  EXPECT_NEAR(e.recall, 0.5, 1e-9);
  EXPECT_EQ(e.placed_right, 1u);
  EXPECT_NEAR(e.mean_error, 3.0, 1e-9);
}
