// The random forest of Sec. IV-B (WifiForest, correspondence.h): CART trees over ranked
// WiFi features, grown in parallel.
#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "forest_ranks.h"
#include "forest_tree_grower.h"
#include "wifi_map_merge/core/correspondence.h"
#include "wifi_map_merge/core/parallel.h"
#include "wifi_map_merge/core/signal_index.h"

namespace wifi_map_merge
{
using forest_detail::BlockedRanks;
using forest_detail::DenseRanks;
using forest_detail::distinctValues;
using forest_detail::TrainingRows;
using forest_detail::Tree;
using forest_detail::TreeGrower;

// A hand-written forest rather than cv::ml::RTrees: OpenCV's takes ~1.5 s for the paper's
// problem (1000 scans, 230 labels, 250 trees) where this one, with incremental Gini sums,
// integer-friendly sorts and one thread per core, takes a small fraction of that. Trees are
// classic CART on a bootstrap sample with sqrt(features) candidates per split; a tree votes
// for the majority label of the leaf reached, as OpenCV's getVotes() counts.
namespace
{
int leafLabel(const Tree& tree, const float* row)
{
  int node = 0;
  while (tree[node].feature >= 0)
    node = row[tree[node].feature] <= tree[node].threshold ? tree[node].left : tree[node].right;
  return tree[node].label;
}

}  // namespace

struct WifiForest::Model
{
  std::vector<Tree> trees;
};

namespace
{
template <typename Ranks>
void growTrees(const Ranks& ranked, const std::vector<int>& labels,
               const std::vector<int>& position_of, bool sorted, int label_count,
               const ForestOptions& options, std::vector<Tree>& trees, ProgressStage* progress)
{
  const int active = std::max(0, options.active_variables);
  parallelFor(trees.size(),
              [&](std::size_t t)
              {
                const unsigned seed =
                    static_cast<unsigned>(options.seed) * 7919u + static_cast<unsigned>(t);
                TreeGrower<Ranks> grower(ranked, labels, position_of, sorted, label_count, options,
                                         active, seed);
                trees[t] = grower.grow();
                if (progress) progress->advance();
              });
}
}  // namespace

WifiForest::WifiForest() = default;
WifiForest::~WifiForest() = default;
WifiForest::WifiForest(WifiForest&&) noexcept = default;
WifiForest& WifiForest::operator=(WifiForest&&) noexcept = default;

bool WifiForest::trained() const
{
  return model_ && !model_->trees.empty();
}

void WifiForest::train(const FeatureMatrix& features, const std::vector<int>& labels,
                       int label_count, const ForestOptions& options, ProgressStage* progress)
{
  train(SignalIndex(features, 0.0f), labels, label_count, options, progress);
}

void WifiForest::train(const SignalIndex& features, const std::vector<int>& labels, int label_count,
                       const ForestOptions& options, ProgressStage* progress,
                       const std::vector<int>& row_order)
{
  if (features.rows() != static_cast<int>(labels.size()) || labels.empty())
    throw std::invalid_argument("forest: one label per feature row is needed");
  if (options.trees < 1) throw std::invalid_argument("forest: trees must be >= 1");
  TrainingRows rows = row_order.empty() ? TrainingRows{&features, {}, {}, {}}
                                        : TrainingRows::renumber(features, labels, row_order);
  const std::vector<int>& y = row_order.empty() ? labels : rows.labels;
  for (const int label : labels)
    if (label < 0 || label >= label_count)
      throw std::invalid_argument("forest: label out of range");
  std::vector<std::vector<float>> distinct = distinctValues(features);
  std::size_t most = 0;
  for (const auto& column : distinct) most = std::max(most, column.size());
  auto model = std::make_unique<Model>();
  model->trees.resize(static_cast<std::size_t>(options.trees));
  // The ranks are built, then the renumbered postings released (70 MB at 100x), then grown.
  auto growFrom = [&](auto ranks, bool sorted)
  {
    rows.renumbered = {};
    growTrees(ranks, y, rows.position_of, sorted, label_count, options, model->trees, progress);
  };
  auto grow = [&](auto narrowest)
  {
    using Rank = decltype(narrowest);
    const std::size_t dense_bytes = static_cast<std::size_t>(features.rows()) *
                                    static_cast<std::size_t>(features.columns()) * sizeof(Rank);
    if (dense_bytes > options.dense_rank_bytes)
    {
      const std::vector<std::uint32_t> heard = BlockedRanks<Rank>::heardBlocks(rows);
      const std::size_t blocked_bytes =
          BlockedRanks<Rank>::bytes(features.rows(), features.columns(), heard);
      // Blocks where they at least halve the memory (a building's parts hear their own access
      // points) and their offsets fit 32 bits; else the dense layout.
      if (2 * blocked_bytes <= dense_bytes && blocked_bytes / sizeof(Rank) < (std::size_t{1} << 32))
        return growFrom(BlockedRanks<Rank>(rows, std::move(distinct), heard), true);
    }
    growFrom(DenseRanks<Rank>(rows, std::move(distinct)),
             features.rows() >= options.sorted_samples_from_rows);
  };
  if (most <= 1u << 8)
    grow(std::uint8_t{});
  else if (most <= 1u << 16)
    grow(std::uint16_t{});
  else
    grow(std::uint32_t{});
  model_ = std::move(model);
  label_count_ = label_count;
}

Eigen::MatrixXf WifiForest::voteDistribution(const FeatureMatrix& queries) const
{
  if (!trained()) throw std::logic_error("forest: voteDistribution() before train()");
  Eigen::MatrixXf distribution = Eigen::MatrixXf::Zero(queries.rows(), label_count_);
  const float vote = 1.0f / static_cast<float>(model_->trees.size());
  for (Eigen::Index q = 0; q < queries.rows(); ++q)
    for (const Tree& tree : model_->trees)
      distribution(q, leafLabel(tree, queries.row(q).data())) += vote;
  return distribution;
}

}  // namespace wifi_map_merge
