// One CART tree of the forest (wifi_forest.cpp) grown on forest_ranks.h's ranks: the
// split search, by Gini impurity over ranked features, and its scratch space.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "forest_ranks.h"
#include "wifi_map_merge/core/correspondence.h"

namespace wifi_map_merge::forest_detail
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
        options_(options),
        active_(active),
        rng_(seed),
        parent_(label_count, 0),
        right_(label_count, 0),
        weight_(y.size(), 0),
        sorted_samples_(sorted)
  {
  }

  Tree grow()
  {
    const int n = static_cast<int>(y_.size());
    std::uniform_int_distribution<int> pick(0, n - 1);
    // The bootstrap as the rows drawn, ascending, each with the number of times it was drawn:
    // n draws from n rows hold about 63 % of them, and every pass over a node walks only
    // those. The sums of the split search count each row as often as it was drawn, so the
    // trees are those of the draws one by one (no order of a node's samples matters).
    for (int k = 0; k < n; ++k)
    {
      const int row = pick(rng_);
      ++weight_[static_cast<std::size_t>(
          position_of_.empty() ? row : position_of_[static_cast<std::size_t>(row)])];
    }
    std::vector<int> samples;
    samples.reserve(static_cast<std::size_t>(n));
    for (int row = 0; row < n; ++row)
      if (weight_[static_cast<std::size_t>(row)] > 0) samples.push_back(row);
    tree_.clear();
    tree_.emplace_back();
    candidates_.resize(static_cast<std::size_t>(ranked_.columns()));
    std::iota(candidates_.begin(), candidates_.end(), 0);
    struct Task
    {
      int node, begin, end, depth;
      int known_constant;  ///< candidates_[0, known_constant) are constant in this node
    };
    std::vector<Task> stack{{0, 0, static_cast<int>(samples.size()), 0, 0}};
    while (!stack.empty())
    {
      const Task task = stack.back();
      stack.pop_back();
      int feature = -1;
      float threshold = 0.0f;
      int threshold_rank = 0;  ///< samples of rank <= it go left: the same test as the value's
      int constant = task.known_constant;
      const NodeCounts counts = countLabels(samples, task.begin, task.end);
      const bool pure = parent_[static_cast<std::size_t>(counts.majority)] == counts.drawn;
      if (task.depth < options_.max_depth && counts.drawn > options_.min_sample_count && !pure)
        findSplit(samples, task.begin, task.end, counts, constant, feature, threshold,
                  threshold_rank);
      for (int i = task.begin; i < task.end; ++i) parent_[y_[samples[i]]] = 0;
      tree_[task.node].label = counts.majority;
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
  /// A node's samples counted as drawn: per label in parent_ (the caller clears it), in all,
  /// and their sum of squared label counts.
  struct NodeCounts
  {
    int drawn = 0;
    int majority = 0;  ///< the most frequent label; ties go to the lowest
    std::int64_t squared = 0;
  };
  NodeCounts countLabels(const std::vector<int>& s, int begin, int end)
  {
    NodeCounts counts;
    counts.majority = y_[s[begin]];
    for (int i = begin; i < end; ++i)
    {
      const int label = y_[s[i]];
      const int w = weight_[s[i]];
      int& count = parent_[label];
      counts.squared += 2 * std::int64_t{count} * w + std::int64_t{w} * w;
      count += w;
      counts.drawn += w;
      const int most = parent_[counts.majority];
      if (count > most || (count == most && label < counts.majority)) counts.majority = label;
    }
    return counts;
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

  /// Fills order_ with the node's samples above rank 0, in ascending rank, and returns their
  /// count: rank 0 (the lowest value, "unheard" for most access
  /// points) is most samples of a node, and the split search needs only the others.
  int sortHeardByRank(const std::vector<int>& s, int begin, int end, int f)
  {
    const int n = end - begin;
    const int distinct = static_cast<int>(ranked_.values[f].size());
    const typename Ranks::Column column = ranked_.column(f);
    if (8 * n <= distinct)  // a small node: sorting beats counting over every distinct value
    {
      order_.clear();
      bool any_unheard = false;
      if (segmented())
        forHeardBlocks(s, column, any_unheard,
                       [&](int r, int sample)
                       {
                         if (r != 0) order_.push_back({r, y_[sample], weight_[sample]});
                         return true;
                       });
      else
        for (int i = begin; i < end; ++i)
          if (column[s[i]] != 0)
            order_.push_back({static_cast<int>(column[s[i]]), y_[s[i]], weight_[s[i]]});
      std::sort(order_.begin(), order_.end(),
                [](const HeardSample& a, const HeardSample& b) { return a.rank < b.rank; });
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
                       heard_[heard] = {r, y_[sample], weight_[sample]};
                       heard += r != 0;
                       return true;
                     });
    else
      for (int i = begin; i < end; ++i)
      {
        const int r = column[s[i]];
        heard_[heard] = {r, y_[s[i]], weight_[s[i]]};
        heard += r != 0;
      }
    bin_start_.assign(distinct + 1, 0);
    for (int j = 0; j < heard; ++j) ++bin_start_[heard_[j].rank + 1];
    for (int r = 2; r < distinct; ++r) bin_start_[r + 1] += bin_start_[r];
    order_.resize(heard);  // not cleared first: every entry is written below
    for (int j = 0; j < heard; ++j) order_[bin_start_[heard_[j].rank]++] = heard_[j];
    return heard;
  }

  /// The best cut of the `heard` samples sorted in order_ (`parent` counted at the node): its
  /// score, the rank below it and the rank above it. From the highest rank down, samples move
  /// to the right side; the left side is the parent's counts less the right's, so the rank-0
  /// block is never walked. The sums of squared counts are integers, summed as such (an
  /// integer add does not wait on the one before as a floating-point add does) and exact in a
  /// double.
  void bestCut(int heard, const NodeCounts& parent, double& best, int& rank, int& upper)
  {
    const int n = parent.drawn;
    std::int64_t left_sq = parent.squared, right_sq = 0;
    int moved = 0;
    for (int j = heard - 1; j >= 0; --j)
    {
      const int c = order_[j].label;
      const std::int64_t w = order_[j].weight;
      right_sq += 2 * right_[c] * w + w * w;
      left_sq -= 2 * (parent_[c] - right_[c]) * w - w * w;
      right_[c] += order_[j].weight;
      moved += order_[j].weight;
      const int lower = j > 0 ? order_[j - 1].rank : 0;
      if (lower == order_[j].rank || moved == n) continue;  // all moved: no left side
      const double score =
          static_cast<double>(left_sq) / (n - moved) + static_cast<double>(right_sq) / moved;
      if (score >= best - 1e-12)  // ties: the lowest threshold, as an upward scan
      {
        best = score;
        rank = lower;
        upper = order_[j].rank;
      }
    }
    for (int j = 0; j < heard; ++j) right_[order_[j].label] = 0;
  }

  /// Best Gini split over `active_` random non-constant features; feature = -1 when none
  /// separates. Features found constant here stay constant in the children: they move into
  /// candidates_[0, constant) and are never sorted again below this node (scikit-learn's
  /// bookkeeping; it matters when each part of a building hears only its own access points).
  void findSplit(const std::vector<int>& s, int begin, int end, const NodeCounts& counts,
                 int& constant, int& best_feature, float& best_threshold, int& best_rank)
  {
    if (segmented()) segmentNode(s, begin, end);
    double best_score = -1.0;
    const double parent_score = static_cast<double>(counts.squared) / counts.drawn;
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
      bestCut(heard, counts, feature_best, feature_rank, feature_upper);
      if (feature_best > best_score + 1e-12)
      {
        best_score = feature_best;
        best_feature = f;
        best_threshold =
            0.5f * (ranked_.values[f][feature_rank] + ranked_.values[f][feature_upper]);
        best_rank = feature_rank;
      }
    }
    if (best_score <= parent_score + 1e-12) best_feature = -1;
  }

  const Ranks& ranked_;
  const std::vector<int>& y_;
  const std::vector<int>& position_of_;
  const ForestOptions& options_;
  int active_;  ///< features tried per split; 0: sqrt of the node's non-constant ones
  std::mt19937 rng_;
  std::vector<int> parent_, right_;  ///< per label: the node's and the right side's counts
  std::vector<int> weight_;          ///< per row: the times the bootstrap drew it
  std::vector<int> candidates_;
  struct HeardSample
  {
    int rank, label, weight;  ///< weight: the times the row was drawn
  };
  std::vector<HeardSample> order_;  ///< a node's samples that heard the feature's access point
  std::vector<HeardSample> heard_;  ///< the same in sample order, before sorting
  std::vector<int> right_samples_;  ///< partition()'s scratch
  std::vector<Segment> segments_;   ///< the node's, when segmented(); then a sentinel
  /// Each node's samples kept in ascending row order (ForestOptions).
  const bool sorted_samples_;
  std::vector<int> bin_start_;
  Tree tree_;
};

}  // namespace wifi_map_merge::forest_detail
