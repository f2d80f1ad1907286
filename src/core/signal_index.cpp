#include "wifi_map_merge/core/signal_index.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wifi_map_merge
{
SignalIndex::SignalIndex(const FeatureMatrix& rows, float unheard)
    : SignalIndex(static_cast<int>(rows.cols()), unheard)
{
  rows_.reserve(static_cast<std::size_t>(rows.rows()));
  squared_norms_.reserve(static_cast<std::size_t>(rows.rows()));
  for (Eigen::Index r = 0; r < rows.rows(); ++r) addRow(rows.row(r));
}

SignalIndex::SignalIndex(int columns, float unheard)
    : unheard_(unheard),
      postings_(static_cast<std::size_t>(columns)),
      dense_of_(static_cast<std::size_t>(columns), -1)
{
}

namespace
{
// A column is dense when a quarter of the rows heard it: when chosen, its dense copy costs at
// most twice its postings (8 bytes a posting), four times once the rows have doubled and the
// choice is made again (signal_index.h); a contiguous pass beats the scattered adds.
constexpr std::size_t kDenseShare = 4;
constexpr std::size_t kMinRowsForDense = 64;
}  // namespace

void SignalIndex::chooseDenseColumns()
{
  const std::size_t rows = rows_.size();
  dense_.clear();
  std::fill(dense_of_.begin(), dense_of_.end(), -1);
  for (std::size_t c = 0; c < postings_.size(); ++c)
  {
    if (postings_[c].size() * kDenseShare < rows) continue;
    dense_of_[c] = static_cast<int>(dense_.size());
    std::vector<float>& column = dense_.emplace_back(rows, 0.0f);
    for (const auto& [r, value] : postings_[c]) column[static_cast<std::size_t>(r)] = value;
  }
  dense_chosen_at_ = rows;
}

void SignalIndex::addRow(const FeatureVector& row)
{
  addRow(query(row));
}

void SignalIndex::addRow(const SparseQuery& row)
{
  const int r = static_cast<int>(rows_.size());
  rows_.push_back(row.entries);
  squared_norms_.push_back(row.squared_norm);
  for (const auto& [c, value] : row.entries)
    postings_[static_cast<std::size_t>(c)].emplace_back(r, value);
  for (std::vector<float>& column : dense_) column.push_back(0.0f);
  for (const auto& [c, value] : row.entries)
    if (dense_of_[static_cast<std::size_t>(c)] >= 0)
      dense_[static_cast<std::size_t>(dense_of_[static_cast<std::size_t>(c)])].back() = value;
  if (rows_.size() >= kMinRowsForDense && rows_.size() >= 2 * dense_chosen_at_)
    chooseDenseColumns();
}

SparseQuery sparseFeatureRow(const std::vector<WifiReading>& readings,
                             const std::vector<int>& columns, const FeatureOptions& options)
{
  std::vector<std::pair<int, float>> heard;  // in reading order: a repeated one's last wins
  heard.reserve(readings.size());
  for (std::size_t i = 0; i < readings.size(); ++i)
    if (columns[i] >= 0) heard.emplace_back(columns[i], featureValue(readings[i].rssi, options));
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
  q.entries = rows_[static_cast<std::size_t>(row)];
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
      for (const auto& [row, stored] : postings_[static_cast<std::size_t>(column)])
        sums[static_cast<std::size_t>(row)] += value * stored;
  }
  const float base = query.squared_norm + extra_energy;
  for (std::size_t r = 0; r < out.size(); ++r)
    out[r] = std::max(0.0f, base + squared_norms_[r] - 2.0f * out[r]);
}

Neighbours SignalIndex::nearest(const SparseQuery& query, float extra_energy, int count) const
{
  std::vector<float> d2;
  squaredDistances(query, extra_energy, d2);
  const int k = std::min<int>(count, static_cast<int>(d2.size()));
  std::vector<int> order(d2.size());
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + k, order.end(),
                    [&](int a, int b)
                    { return d2[static_cast<std::size_t>(a)] < d2[static_cast<std::size_t>(b)]; });
  Neighbours result;
  for (int i = 0; i < k; ++i)
  {
    result.scans.push_back(order[static_cast<std::size_t>(i)]);
    result.distances.push_back(
        std::sqrt(d2[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]));
  }
  return result;
}

}  // namespace wifi_map_merge
