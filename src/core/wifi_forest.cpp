// The random forest of Sec. IV-B (WifiForest, correspondence.h): CART trees over ranked
// WiFi features, grown in parallel.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>

#include "forest_ranks.h"
#include "wifi_map_merge/core/correspondence.h"
#include "wifi_map_merge/core/parallel.h"
#include "wifi_map_merge/core/signal_index.h"

namespace wifi_map_merge
{
using forest_detail::BlockedRanks;
using forest_detail::DenseRanks;
using forest_detail::distinctValues;
using forest_detail::TrainingRows;

// A hand-written forest rather than cv::ml::RTrees: OpenCV's takes ~1.5 s for the paper's
// problem (1000 scans, 230 labels, 250 trees) where this one, with incremental Gini sums,
// integer-friendly sorts and one thread per core, takes a small fraction of that. Trees are
// classic CART on a bootstrap sample with sqrt(features) candidates per split; a tree votes
// for the majority label of the leaf reached, as OpenCV's getVotes() counts.
namespace
{
struct TreeNode
{
  int feature = -1;  ///< -1: leaf
  float threshold = 0.0f;
  int left = -1;
  int right = -1;
  int label = 0;
};
using Tree = std::vector<TreeNode>;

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
/// Grows one tree; all scratch space is per call so trees grow in parallel. `Ranks` is one of
/// forest_ranks.h's layouts.
template <typename Ranks>
class TreeGrower
{
  using Rank = typename Ranks::Rank;

 public:
  /// `y`: the label of each of the ranks' rows; `position_of`: where the index's row r is among
  /// them (empty: at r), so the bootstrap draws the same scans in any order of the rows.
  TreeGrower(const Ranks& ranked, const std::vector<int>& y, const std::vector<int>& position_of,
             bool sorted, int label_count, const ForestOptions& options, int active, unsigned seed)
      : ranked_(ranked),
        y_(y),
        position_of_(position_of),
        labels_(label_count),
        options_(options),
        active_(active),
        rng_(seed),
        parent_(label_count, 0),
        right_(label_count, 0),
        sorted_samples_(sorted)
  {
  }

  Tree grow()
  {
    const int n = static_cast<int>(y_.size());
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::vector<int> samples(n);
    for (int& s : samples) s = pick(rng_);
    if (!position_of_.empty())
      for (int& s : samples) s = position_of_[static_cast<std::size_t>(s)];
    if (sorted_samples_) std::sort(samples.begin(), samples.end());
    tree_.clear();
    tree_.emplace_back();
    candidates_.resize(static_cast<std::size_t>(ranked_.columns()));
    std::iota(candidates_.begin(), candidates_.end(), 0);
    struct Task
    {
      int node, begin, end, depth;
      int known_constant;  ///< candidates_[0, known_constant) are constant in this node
    };
    std::vector<Task> stack{{0, 0, n, 0, 0}};
    while (!stack.empty())
    {
      const Task task = stack.back();
      stack.pop_back();
      int feature = -1;
      float threshold = 0.0f;
      int threshold_rank = 0;  ///< samples of rank <= it go left: the same test as the value's
      int constant = task.known_constant;
      const int majority = majorityLabel(samples, task.begin, task.end);
      if (task.depth < options_.max_depth && task.end - task.begin > options_.min_sample_count &&
          !pure(samples, task.begin, task.end))
        findSplit(samples, task.begin, task.end, constant, feature, threshold, threshold_rank);
      tree_[task.node].label = majority;
      if (feature < 0) continue;
      const int split =
          partition(samples, task.begin, task.end, ranked_.column(feature), threshold_rank);
      tree_[task.node].feature = feature;
      tree_[task.node].threshold = threshold;
      tree_[task.node].left = static_cast<int>(tree_.size());
      tree_[task.node].right = static_cast<int>(tree_.size()) + 1;
      tree_.emplace_back();
      tree_.emplace_back();
      stack.push_back({tree_[task.node].left, task.begin, split, task.depth + 1, constant});
      stack.push_back({tree_[task.node].right, split, task.end, task.depth + 1, constant});
    }
    return std::move(tree_);
  }

 private:
  bool pure(const std::vector<int>& s, int begin, int end) const
  {
    for (int i = begin + 1; i < end; ++i)
      if (y_[s[i]] != y_[s[begin]]) return false;
    return true;
  }

  /// Samples of rank <= `threshold_rank` first; returns the split. Sorted samples stay sorted.
  int partition(std::vector<int>& s, int begin, int end, const typename Ranks::Column column,
                int threshold_rank)
  {
    auto left_side = [&](int sample) { return static_cast<int>(column[sample]) <= threshold_rank; };
    if (!sorted_samples_)
      return static_cast<int>(std::partition(s.begin() + begin, s.begin() + end, left_side) -
                              s.begin());
    right_samples_.clear();
    int left = begin;
    for (int i = begin; i < end; ++i)
    {
      if (left_side(s[i]))
        s[left++] = s[i];
      else
        right_samples_.push_back(s[i]);
    }
    std::copy(right_samples_.begin(), right_samples_.end(), s.begin() + left);
    return left;
  }

  /// The most frequent label; ties go to the lowest, so no order of the samples matters.
  int majorityLabel(const std::vector<int>& s, int begin, int end)
  {
    int best = y_[s[begin]];
    for (int i = begin; i < end; ++i)
    {
      const int label = y_[s[i]];
      const int count = ++right_[label];
      if (count > right_[best] || (count == right_[best] && label < best)) best = label;
    }
    for (int i = begin; i < end; ++i) right_[y_[s[i]]] = 0;
    return best;
  }

  /// With blocked ranks and sorted samples: the node's runs of samples in one block of rows,
  /// so a feature is read only in the blocks where its access point was heard (a node in one
  /// part of a building hears few of the building's access points, and fewer of its blocks).
  struct Segment
  {
    int block, begin;  ///< the run starts at samples[begin]; the next segment's begin ends it
  };
  bool segmented() const { return Ranks::kBlocked && sorted_samples_; }
  void segmentNode(const std::vector<int>& s, int begin, int end)
  {
    segments_.clear();
    for (int i = begin; i < end; ++i)
      if (segments_.empty() || (s[i] >> forest_detail::kBlockShift) != segments_.back().block)
        segments_.push_back({s[i] >> forest_detail::kBlockShift, i});
    segments_.push_back({-1, end});
  }
  /// Calls visit(rank, sample) for the node's samples in heard blocks, in sample order; false
  /// from visit stops it. Samples elsewhere have rank 0.
  template <typename Visit>
  void forHeardBlocks(const std::vector<int>& s, const typename Ranks::Column& column,
                      bool& any_unheard, Visit&& visit) const
  {
    if constexpr (Ranks::kBlocked)
      for (std::size_t k = 0; k + 1 < segments_.size(); ++k)
      {
        if (!column.heardIn(segments_[k].block))
        {
          any_unheard = true;
          continue;
        }
        const Rank* ranks = column.ranksOf(segments_[k].block);
        for (int i = segments_[k].begin; i < segments_[k + 1].begin; ++i)
          if (!visit(static_cast<int>(ranks[s[i] & (forest_detail::kBlockRows - 1)]), s[i])) return;
      }
  }

  bool isConstant(const std::vector<int>& s, int begin, int end, int f) const
  {
    const typename Ranks::Column column = ranked_.column(f);
    if (segmented())
    {
      bool any_unheard = false, constant = true;
      int first = -1;
      forHeardBlocks(s, column, any_unheard,
                     [&](int rank, int)
                     {
                       if (first < 0) first = rank;
                       constant = rank == first;
                       return constant;
                     });
      return constant && (!any_unheard || first <= 0);
    }
    const Rank first = column[s[begin]];
    for (int i = begin + 1; i < end; ++i)
      if (column[s[i]] != first) return false;
    return true;
  }

  /// Fills order_ with the (rank, label) pairs of the node's samples above rank 0, in ascending
  /// rank, and returns their count: rank 0 (the lowest value, "unheard" for most access
  /// points) is most samples of a node, and the split search needs only the others.
  int sortHeardByRank(const std::vector<int>& s, int begin, int end, int f)
  {
    const int n = end - begin;
    const int distinct = static_cast<int>(ranked_.values[f].size());
    const typename Ranks::Column column = ranked_.column(f);
    order_.clear();
    if (8 * n <= distinct)  // a small node: sorting beats counting over every distinct value
    {
      bool any_unheard = false;
      if (segmented())
        forHeardBlocks(s, column, any_unheard,
                       [&](int r, int sample)
                       {
                         if (r != 0) order_.emplace_back(r, y_[sample]);
                         return true;
                       });
      else
        for (int i = begin; i < end; ++i)
          if (column[s[i]] != 0) order_.emplace_back(column[s[i]], y_[s[i]]);
      std::sort(order_.begin(), order_.end());
      return static_cast<int>(order_.size());
    }
    // One pass over the node gathers the heard samples in sample order, without a branch
    // (whether a sample heard the access point is a coin toss to the branch predictor) and
    // without counting: most samples have rank 0, and incrementing one counter again and again
    // waits on its own store. Counting and scattering then walk only the heard samples. Two
    // passes over the whole node that did both were most of growing a tree.
    heard_.resize(n);
    int heard = 0;
    bool any_unheard = false;
    if (segmented())
      forHeardBlocks(s, column, any_unheard,
                     [&](int r, int sample)
                     {
                       heard_[heard] = {r, y_[sample]};
                       heard += r != 0;
                       return true;
                     });
    else
      for (int i = begin; i < end; ++i)
      {
        const int r = column[s[i]];
        heard_[heard] = {r, y_[s[i]]};
        heard += r != 0;
      }
    bin_start_.assign(distinct + 1, 0);
    for (int j = 0; j < heard; ++j) ++bin_start_[heard_[j].first + 1];
    for (int r = 2; r < distinct; ++r) bin_start_[r + 1] += bin_start_[r];
    order_.resize(heard);
    for (int j = 0; j < heard; ++j) order_[bin_start_[heard_[j].first]++] = heard_[j];
    return heard;
  }

  /// The best cut of the `heard` samples sorted in order_ (of `n` at the node): its score, the
  /// rank below it and the rank above it. From the highest rank down, samples move to the right
  /// side; the left side is the parent's counts less the right's, so the rank-0 block is never
  /// walked.
  void bestCut(int heard, int n, double parent_sq, double& best, int& rank, int& upper)
  {
    double left_sq = parent_sq, right_sq = 0.0;
    for (int j = heard - 1; j >= 0; --j)
    {
      const int c = order_[j].second;
      right_sq += 2.0 * right_[c] + 1.0;
      left_sq -= 2.0 * (parent_[c] - right_[c]) - 1.0;
      ++right_[c];
      const int lower = j > 0 ? order_[j - 1].first : 0;
      if (lower == order_[j].first || (j == 0 && heard == n)) continue;
      const int moved = heard - j;
      const double score = left_sq / (n - moved) + right_sq / moved;
      if (score >= best - 1e-12)  // ties: the lowest threshold, as an upward scan
      {
        best = score;
        rank = lower;
        upper = order_[j].first;
      }
    }
    for (int j = 0; j < heard; ++j) right_[order_[j].second] = 0;
  }

  /// Best Gini split over `active_` random non-constant features; feature = -1 when none
  /// separates. Features found constant here stay constant in the children: they move into
  /// candidates_[0, constant) and are never sorted again below this node (scikit-learn's
  /// bookkeeping; it matters when each part of a building hears only its own access points).
  void findSplit(const std::vector<int>& s, int begin, int end, int& constant, int& best_feature,
                 float& best_threshold, int& best_rank)
  {
    const int n = end - begin;
    if (segmented()) segmentNode(s, begin, end);
    double best_score = -1.0;
    double parent_sq = 0.0;  // sum of squared class counts
    for (int i = begin; i < end; ++i)
    {
      int& count = parent_[y_[s[i]]];
      parent_sq += 2.0 * count + 1.0;
      ++count;
    }
    const double parent_score = parent_sq / n;
    const int known_constant = constant;
    // sqrt of the features not known to be constant here: a part of a large building hears
    // only its own access points, and sqrt of all of them would make every split there try
    // three times as many features as a forest trained on that part alone.
    const int active =
        active_ > 0 ? active_
                    : std::max(1, static_cast<int>(std::lround(std::sqrt(
                                      static_cast<double>(candidates_.size()) - known_constant))));
    int unvisited_end = static_cast<int>(candidates_.size());  // [unvisited_end, F): tried here
    int found_constant = 0, drawn_constant = 0, visited = 0;
    while (unvisited_end > constant &&
           (visited < active || visited <= found_constant + drawn_constant))
    {
      ++visited;
      std::uniform_int_distribution<int> pick(drawn_constant, unvisited_end - found_constant - 1);
      int j = pick(rng_);
      if (j < known_constant)
      {
        std::swap(candidates_[static_cast<std::size_t>(drawn_constant)],
                  candidates_[static_cast<std::size_t>(j)]);
        ++drawn_constant;
        continue;
      }
      j += found_constant;
      const int f = candidates_[static_cast<std::size_t>(j)];
      if (isConstant(s, begin, end, f))
      {
        std::swap(candidates_[static_cast<std::size_t>(j)],
                  candidates_[static_cast<std::size_t>(constant)]);
        ++found_constant;
        ++constant;
        continue;
      }
      --unvisited_end;
      std::swap(candidates_[static_cast<std::size_t>(unvisited_end)],
                candidates_[static_cast<std::size_t>(j)]);
      const int heard = sortHeardByRank(s, begin, end, f);
      double feature_best = -1.0;
      int feature_rank = 0, feature_upper = 0;
      bestCut(heard, n, parent_sq, feature_best, feature_rank, feature_upper);
      if (feature_best > best_score + 1e-12)
      {
        best_score = feature_best;
        best_feature = f;
        best_threshold =
            0.5f * (ranked_.values[f][feature_rank] + ranked_.values[f][feature_upper]);
        best_rank = feature_rank;
      }
    }
    for (int i = begin; i < end; ++i) parent_[y_[s[i]]] = 0;
    if (best_score <= parent_score + 1e-12) best_feature = -1;
  }

  const Ranks& ranked_;
  const std::vector<int>& y_;
  const std::vector<int>& position_of_;
  int labels_;
  const ForestOptions& options_;
  int active_;  ///< features tried per split; 0: sqrt of the node's non-constant ones
  std::mt19937 rng_;
  std::vector<int> parent_, right_,
      candidates_;                          ///< per label: the node's and the right side's counts
  std::vector<std::pair<int, int>> order_;  ///< (rank, label) of a node's samples
  std::vector<std::pair<int, int>> heard_;  ///< the same in sample order, before sorting
  std::vector<int> right_samples_;          ///< partition()'s scratch
  std::vector<Segment> segments_;           ///< the node's, when segmented(); then a sentinel
  /// The bootstrap sample in ascending row order, each node's kept so (ForestOptions).
  const bool sorted_samples_;
  std::vector<int> bin_start_;
  Tree tree_;
};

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
