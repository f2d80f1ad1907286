#include "wifi_map_merge/core/signal_index.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <tuple>

namespace wifi_map_merge
{
SignalIndex::SignalIndex(const FeatureMatrix& rows, float unheard)
    : SignalIndex(static_cast<int>(rows.cols()), unheard)
{
  row_first_.reserve(static_cast<std::size_t>(rows.rows()));
  row_size_.reserve(static_cast<std::size_t>(rows.rows()));
  squared_norms_.reserve(static_cast<std::size_t>(rows.rows()));
  for (Eigen::Index r = 0; r < rows.rows(); ++r) addRow(rows.row(r));
}

SignalIndex::SignalIndex(int columns, float unheard)
    : unheard_(unheard),
      postings_(static_cast<std::size_t>(columns)),
      dense_of_(static_cast<std::size_t>(columns), -1)
{
}

const SignalIndex::Entries SignalIndex::kNoPostings;

namespace
{
/// Entries per block of rows: 512 KB, so a block is filled by a few thousand scans.
constexpr std::size_t kRowBlockEntries = std::size_t{1} << 16;
// A column is dense when a quarter of the rows heard it: when chosen, its dense copy costs at
// most twice its postings (8 bytes a posting), four times once the rows have doubled and the
// choice is made again (signal_index.h); a contiguous pass beats the scattered adds.
constexpr std::size_t kDenseShare = 4;
constexpr std::size_t kMinRowsForDense = 64;
/// Lowest-norm rows remembered: a query needs `count` of them it does not reach (count is
/// the k of a k-NN, a handful); one that reaches more of them takes the pass over every row.
constexpr std::size_t kLowNormRows = 64;

/// Scratch of candidatesFromPostings(), per thread (queries run in parallel): the dot products
/// of the rows reached and which rows those are. Left zeroed after each query.
struct PostingsScratch
{
  std::vector<float> sums;
  std::vector<std::uint32_t> reached;  ///< not char: a char store may alias anything
  std::vector<int> rows;

  void clear()
  {
    for (const int r : rows)
    {
      sums[static_cast<std::size_t>(r)] = 0.0f;
      reached[static_cast<std::size_t>(r)] = 0;
    }
    rows.clear();
  }
};
thread_local PostingsScratch postings_scratch;

float squaredDistance(float base, float squared_norm, float dot)
{
  return std::max(0.0f, base + squared_norm - 2.0f * dot);
}
}  // namespace

void SignalIndex::chooseDenseColumns()
{
  const std::size_t rows = squared_norms_.size();
  dense_.clear();
  std::fill(dense_of_.begin(), dense_of_.end(), -1);
  for (std::size_t c = 0; c < postings_.size(); ++c)
  {
    const Entries& heard = postings(static_cast<int>(c));
    if (heard.size() * kDenseShare < rows) continue;
    dense_of_[c] = static_cast<int>(dense_.size());
    std::vector<float>& column = dense_.emplace_back(rows, 0.0f);
    for (const auto& [r, value] : heard) column[static_cast<std::size_t>(r)] = value;
  }
  dense_chosen_at_ = rows;
}

void SignalIndex::addColumns(int count)
{
  // Unheard so far, so no dense copy: chooseDenseColumns() would not have picked them.
  postings_.resize(postings_.size() + static_cast<std::size_t>(count));
  dense_of_.resize(postings_.size(), -1);
}

void SignalIndex::addRow(const FeatureVector& row)
{
  addRow(query(row));
}

void SignalIndex::addRow(const SparseQuery& row)
{
  const int r = rows();
  const std::size_t size = row.entries.size();
  if (row_blocks_.empty() || !owns_last_block_.value ||
      row_blocks_.back()->size() + size > row_blocks_.back()->capacity())
  {
    row_blocks_.push_back(std::make_shared<Entries>());
    row_blocks_.back()->reserve(std::max(kRowBlockEntries, size));
    owns_last_block_ = SoleOwner();
  }
  Entries& block = *row_blocks_.back();
  row_first_.push_back(block.data() + block.size());  // within capacity: never moves
  block.insert(block.end(), row.entries.begin(), row.entries.end());
  row_size_.push_back(static_cast<std::uint32_t>(size));
  squared_norms_.push_back(row.squared_norm);
  rememberLowNorm(r);
  for (const auto& [c, value] : row.entries)
  {
    auto& column = postings_[static_cast<std::size_t>(c)];
    if (!column)
      column = std::make_shared<Entries>();
    else if (column.use_count() > 1)  // shared with the index this one was copied from
      column = std::make_shared<Entries>(*column);
    column->emplace_back(r, value);
  }
  for (std::vector<float>& column : dense_) column.push_back(0.0f);
  for (const auto& [c, value] : row.entries)
    if (dense_of_[static_cast<std::size_t>(c)] >= 0)
      dense_[static_cast<std::size_t>(dense_of_[static_cast<std::size_t>(c)])].back() = value;
  if (squared_norms_.size() >= kMinRowsForDense && squared_norms_.size() >= 2 * dense_chosen_at_)
    chooseDenseColumns();
}

void SignalIndex::rememberLowNorm(int row)
{
  auto lower = [this](int a, int b)
  {
    return std::make_pair(squared_norms_[static_cast<std::size_t>(a)], a) <
           std::make_pair(squared_norms_[static_cast<std::size_t>(b)], b);
  };
  if (low_norm_rows_.size() == kLowNormRows && !lower(row, low_norm_rows_.back())) return;
  low_norm_rows_.insert(std::upper_bound(low_norm_rows_.begin(), low_norm_rows_.end(), row, lower),
                        row);
  if (low_norm_rows_.size() > kLowNormRows) low_norm_rows_.pop_back();
}

namespace
{
/// sparseFeatureRow of `count` readings, reading i's RSSI rssi_of(i).
template <typename RssiOf>
SparseQuery sparseRow(std::size_t count, RssiOf rssi_of, const int* columns,
                      const FeatureOptions& options)
{
  std::vector<std::pair<int, float>> heard;  // in reading order: a repeated one's last wins
  heard.reserve(count);
  for (std::size_t i = 0; i < count; ++i)
    if (columns[i] >= 0) heard.emplace_back(columns[i], featureValue(rssi_of(i), options));
  std::stable_sort(heard.begin(), heard.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  const float unheard = unheardFeatureValue(options);
  SparseQuery q;
  for (std::size_t i = 0; i < heard.size(); ++i)
  {
    if (i + 1 < heard.size() && heard[i + 1].first == heard[i].first) continue;
    const float value = heard[i].second - unheard;  // as query() shifts a dense row's value
    if (value == 0.0f) continue;
    q.entries.emplace_back(heard[i].first, value);
    q.squared_norm += value * value;  // in ascending column order, as query() sums
  }
  return q;
}
}  // namespace

SparseQuery sparseFeatureRow(const std::vector<WifiReading>& readings,
                             const std::vector<int>& columns, const FeatureOptions& options)
{
  return sparseRow(
      readings.size(), [&](std::size_t i) { return readings[i].rssi; }, columns.data(), options);
}

SparseQuery sparseFeatureRow(const double* rssi, const int* columns, std::size_t count,
                             const FeatureOptions& options)
{
  return sparseRow(
      count, [rssi](std::size_t i) { return rssi[i]; }, columns, options);
}

SparseQuery SignalIndex::query(const FeatureVector& row) const
{
  SparseQuery q;
  for (Eigen::Index c = 0; c < row.size(); ++c)
  {
    const float value = row[c] - unheard_;
    if (value == 0.0f) continue;
    q.entries.emplace_back(static_cast<int>(c), value);
    q.squared_norm += value * value;
  }
  return q;
}

SparseQuery SignalIndex::queryOfRow(int row) const
{
  SparseQuery q;
  const RowEntries entries = this->row(row);
  q.entries.assign(entries.begin(), entries.end());
  q.squared_norm = squared_norms_[static_cast<std::size_t>(row)];
  return q;
}

void SignalIndex::squaredDistances(const SparseQuery& query, float extra_energy,
                                   std::vector<float>& out) const
{
  out.assign(squared_norms_.size(), 0.0f);
  float* sums = out.data();
  for (const auto& [column, value] : query.entries)
  {
    const int dense = dense_of_[static_cast<std::size_t>(column)];
    if (dense >= 0)
    {
      const float* stored = dense_[static_cast<std::size_t>(dense)].data();
      for (std::size_t r = 0; r < out.size(); ++r) sums[r] += value * stored[r];
    }
    else
      for (const auto& [row, stored] : postings(column))
        sums[static_cast<std::size_t>(row)] += value * stored;
  }
  const float base = query.squared_norm + extra_energy;
  for (std::size_t r = 0; r < out.size(); ++r)
    out[r] = squaredDistance(base, squared_norms_[r], out[r]);
}

bool SignalIndex::candidatesFromPostings(const SparseQuery& query, float extra_energy,
                                         std::size_t count,
                                         std::vector<std::pair<float, int>>& candidates) const
{
  const std::size_t rows = squared_norms_.size();
  std::size_t postings = 0;
  for (const auto& [column, value] : query.entries)
  {
    if (dense_of_[static_cast<std::size_t>(column)] >= 0) return false;
    postings += this->postings(column).size();
  }
  // Marking the rows reached costs about as much again as the sums; a pass over every row is
  // cheaper until the map has more rows than the query has postings (a building of parts).
  if (postings >= rows) return false;
  // Through plain pointers: a reference to the thread_local is the thread_local itself to the
  // compiler, which looked its address up again for every posting.
  PostingsScratch* const scratch_of_thread = &postings_scratch;
  PostingsScratch& scratch = *scratch_of_thread;
  if (scratch.sums.size() < rows)
  {
    scratch.sums.resize(rows, 0.0f);
    scratch.reached.resize(rows, 0);
  }
  float* const sums = scratch.sums.data();
  std::uint32_t* const reached = scratch.reached.data();
  std::vector<int>& reached_rows = scratch.rows;
  // Each reached row's sum takes the same terms in the same order as squaredDistances() (a
  // dense column's zeros add nothing), so the distances are the same floats.
  for (const auto& [column, value] : query.entries)
    for (const auto& [row, stored] : this->postings(column))
    {
      const std::size_t r = static_cast<std::size_t>(row);
      if (!reached[r])
      {
        reached[r] = 1;
        reached_rows.push_back(row);
      }
      sums[r] += value * stored;
    }
  const float base = query.squared_norm + extra_energy;
  candidates.clear();
  for (const int row : scratch.rows)
    candidates.emplace_back(squaredDistance(base, squared_norms_[static_cast<std::size_t>(row)],
                                            scratch.sums[static_cast<std::size_t>(row)]),
                            row);
  std::size_t unreached = 0;
  for (const int row : low_norm_rows_)
  {
    if (unreached == count) break;
    if (scratch.reached[static_cast<std::size_t>(row)]) continue;
    candidates.emplace_back(
        squaredDistance(base, squared_norms_[static_cast<std::size_t>(row)], 0.0f), row);
    ++unreached;
  }
  scratch.clear();
  // Fewer than `count` unreached among the remembered rows while others exist: one of those
  // others could be nearer than a reached row.
  return unreached == count || low_norm_rows_.size() == rows;
}

Neighbours SignalIndex::nearest(const SparseQuery& query, float extra_energy, int count) const
{
  const std::size_t k =
      std::min(static_cast<std::size_t>(std::max(count, 0)), squared_norms_.size());
  // Ascending distance; ties (repeated fingerprints) by norm, then row.
  auto nearer = [this](float d2_a, int a, float d2_b, int b)
  {
    if (d2_a != d2_b) return d2_a < d2_b;
    const float norm_a = squared_norms_[static_cast<std::size_t>(a)];
    const float norm_b = squared_norms_[static_cast<std::size_t>(b)];
    return std::tie(norm_a, a) < std::tie(norm_b, b);
  };
  std::vector<std::pair<float, int>> candidates;
  if (!candidatesFromPostings(query, extra_energy, k, candidates))
  {
    // Every row: their distances in place and the nearest k of their indices.
    std::vector<float> d2;
    squaredDistances(query, extra_energy, d2);
    std::vector<int> order(d2.size());
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(
        order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(),
        [&](int a, int b)
        { return nearer(d2[static_cast<std::size_t>(a)], a, d2[static_cast<std::size_t>(b)], b); });
    candidates.clear();
    for (std::size_t i = 0; i < k; ++i)
      candidates.emplace_back(d2[static_cast<std::size_t>(order[i])], order[i]);
  }
  else
    std::partial_sort(
        candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(k), candidates.end(),
        [&](const auto& a, const auto& b) { return nearer(a.first, a.second, b.first, b.second); });
  Neighbours result;
  for (std::size_t i = 0; i < k; ++i)
  {
    result.scans.push_back(candidates[i].second);
    result.distances.push_back(std::sqrt(candidates[i].first));
  }
  return result;
}

}  // namespace wifi_map_merge
