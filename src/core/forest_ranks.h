// The forest's training features (wifi_forest.cpp): each value replaced by its rank among its
// column's distinct values. WiFi readings take few distinct values, so nodes sort their
// samples by counting; `Rank` is the narrowest type that holds every column's ranks (one byte
// for dBm readings). Ranked straight from the signal index's postings: no dense copy of the
// features is made. Two layouts of the same ranks, which grow the same trees:
// - DenseRanks: column-major, rows x columns. A building-sized map (100,000 scans, 7,500
//   access points) makes that 0.75 GB, nearly all of it the rank of "unheard".
// - BlockedRanks: each column cut into blocks of kBlockRows rows; only blocks in which some row
//   heard the access point are stored, the others share one block of rank 0. A part of a
//   building hears only its own access points, so that is a few MB; a read costs one more load.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "wifi_map_merge/core/parallel.h"
#include "wifi_map_merge/core/signal_index.h"

namespace wifi_map_merge::forest_detail
{
/// Each column's distinct values, ascending, from the index's postings (shifted: 0 is
/// unheard); the rows that did not hear an access point share the value 0.
inline std::vector<std::vector<float>> distinctValues(const SignalIndex& index)
{
  std::vector<std::vector<float>> values(static_cast<std::size_t>(index.columns()));
  parallelFor(values.size(),
              [&](std::size_t f)
              {
                const auto& heard = index.postings(static_cast<int>(f));
                std::vector<float>& distinct = values[f];
                distinct.reserve(heard.size() + 1);
                for (const auto& [row, shifted] : heard) distinct.push_back(shifted);
                if (static_cast<int>(heard.size()) < index.rows()) distinct.push_back(0.0f);
                std::sort(distinct.begin(), distinct.end());
                distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
              });
  return values;
}

/// The rows the forest trains on: each column's (row, shifted value) pairs in ascending row
/// order, the signal index's own or, renumbered, in another order of the rows. The trees do not
/// depend on the order; the blocks of rows do: rows of one part of a building together make
/// its access points heard in few blocks, whatever order the scans were logged in.
struct TrainingRows
{
  const SignalIndex* index = nullptr;
  std::vector<std::vector<std::pair<int, float>>> renumbered;  ///< empty: the index's order
  std::vector<int> position_of;  ///< where the index's row r is here (empty: at r)
  std::vector<int> labels;       ///< each row's label, renumbered (empty: not renumbered)

  int rows() const { return index->rows(); }
  int columns() const { return index->columns(); }
  float unheard() const { return index->unheard(); }
  const std::vector<std::pair<int, float>>& postings(int f) const
  {
    return renumbered.empty() ? index->postings(f) : renumbered[static_cast<std::size_t>(f)];
  }

  /// Row order[k] of the index becomes row k; throws std::invalid_argument unless `order`
  /// holds every row once.
  static TrainingRows renumber(const SignalIndex& index, const std::vector<int>& labels,
                               const std::vector<int>& order)
  {
    TrainingRows rows{
        &index,
        std::vector<std::vector<std::pair<int, float>>>(static_cast<std::size_t>(index.columns())),
        std::vector<int>(order.size(), -1),
        {}};
    if (order.size() != labels.size() || static_cast<int>(order.size()) != index.rows())
      throw std::invalid_argument("forest: row_order must hold every row once");
    for (std::size_t k = 0; k < order.size(); ++k)
    {
      const int row = order[k];
      if (row < 0 || row >= index.rows() || rows.position_of[static_cast<std::size_t>(row)] >= 0)
        throw std::invalid_argument("forest: row_order must hold every row once");
      rows.position_of[static_cast<std::size_t>(row)] = static_cast<int>(k);
      rows.labels.push_back(labels[static_cast<std::size_t>(row)]);
    }
    for (int c = 0; c < index.columns(); ++c)
      rows.renumbered[static_cast<std::size_t>(c)].reserve(index.postings(c).size());
    for (std::size_t k = 0; k < order.size(); ++k)
      for (const auto& [column, value] : index.row(order[k]))
        rows.renumbered[static_cast<std::size_t>(column)].emplace_back(static_cast<int>(k), value);
    return rows;
  }
};

/// The rank of a shifted value among the column's distinct values (ascending).
template <typename Rank>
Rank rankOf(const std::vector<float>& distinct, float value)
{
  return static_cast<Rank>(std::lower_bound(distinct.begin(), distinct.end(), value) -
                           distinct.begin());
}

/// The distinct values as the features' own (unshifted) values, once ranked.
inline void unshift(std::vector<std::vector<float>>& values, float unheard)
{
  for (std::vector<float>& column : values)
    for (float& value : column) value += unheard;
}

template <typename RankType>
struct DenseRanks
{
  using Rank = RankType;
  using Column = const Rank*;
  static constexpr bool kBlocked = false;

  std::vector<Rank> rank;                  ///< column-major
  std::vector<std::vector<float>> values;  ///< per column: distinct values, ascending
  int rows = 0;

  DenseRanks(const TrainingRows& index, std::vector<std::vector<float>> distinct)
      : rank(static_cast<std::size_t>(index.rows()) * static_cast<std::size_t>(index.columns())),
        values(std::move(distinct)),
        rows(index.rows())
  {
    parallelFor(values.size(),
                [&](std::size_t f)
                {
                  const std::vector<float>& column_values = values[f];
                  Rank* out = rank.data() + f * static_cast<std::size_t>(rows);
                  std::fill(out, out + rows, rankOf<Rank>(column_values, 0.0f));
                  for (const auto& [row, shifted] : index.postings(static_cast<int>(f)))
                    out[row] = rankOf<Rank>(column_values, shifted);
                });
    unshift(values, index.unheard());
  }
  Column column(int f) const
  {
    return rank.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(rows);
  }
  int columns() const { return static_cast<int>(values.size()); }
};

constexpr int kBlockShift = 8;
constexpr int kBlockRows = 1 << kBlockShift;

template <typename RankType>
struct BlockedRanks
{
  using Rank = RankType;
  static constexpr bool kBlocked = true;
  /// One column: per block of rows, where its ranks start in the store.
  struct Column
  {
    const std::uint32_t* block_start;
    const Rank* store;
    /// Whether some row of block `block` heard the access point (else all its ranks are 0).
    bool heardIn(int block) const { return block_start[block] != 0; }
    /// The ranks of block `block`'s rows, indexed by row & (kBlockRows - 1).
    const Rank* ranksOf(int block) const { return store + block_start[block]; }
    Rank operator[](int row) const
    {
      return store[block_start[row >> kBlockShift] +
                   static_cast<std::uint32_t>(row & (kBlockRows - 1))];
    }
  };

  std::vector<Rank> store;                 ///< block 0: all rank 0; then each column's heard blocks
  std::vector<std::uint32_t> block_start;  ///< column-major: columns x blocks
  std::vector<std::vector<float>> values;  ///< per column: distinct values, ascending
  int rows = 0;
  int blocks = 0;  ///< blocks of rows per column

  /// `heard_blocks`: heardBlocks(index), counted when the layout was chosen.
  BlockedRanks(const TrainingRows& index, std::vector<std::vector<float>> distinct,
               const std::vector<std::uint32_t>& heard_blocks)
      : values(std::move(distinct)), rows(index.rows()), blocks(blockCount(index.rows()))
  {
    block_start.assign(values.size() * static_cast<std::size_t>(blocks), 0u);
    std::vector<std::size_t> first_block(values.size() + 1, 1);  // block 0 is the shared one
    for (std::size_t f = 0; f < values.size(); ++f)
      first_block[f + 1] = first_block[f] + heard_blocks[f];
    store.assign(first_block.back() * kBlockRows, Rank{0});
    parallelFor(values.size(),
                [&](std::size_t f) { fillColumn(index, static_cast<int>(f), first_block[f]); });
    unshift(values, index.unheard());
  }

  static int blockCount(int rows) { return (rows + kBlockRows - 1) / kBlockRows; }
  /// Per column, the blocks of rows in which some row heard it.
  static std::vector<std::uint32_t> heardBlocks(const TrainingRows& index)
  {
    std::vector<std::uint32_t> heard(static_cast<std::size_t>(index.columns()), 0u);
    parallelFor(heard.size(),
                [&](std::size_t f)
                {
                  int last = -1;  // postings are in ascending row order
                  for (const auto& [row, shifted] : index.postings(static_cast<int>(f)))
                    if ((row >> kBlockShift) != last)
                    {
                      last = row >> kBlockShift;
                      ++heard[f];
                    }
                });
    return heard;
  }
  static std::size_t bytes(int rows, int columns, const std::vector<std::uint32_t>& heard_blocks)
  {
    std::size_t stored = 1;
    for (const std::uint32_t count : heard_blocks) stored += count;
    return stored * kBlockRows * sizeof(Rank) +
           static_cast<std::size_t>(columns) * blockCount(rows) * sizeof(std::uint32_t);
  }

  Column column(int f) const
  {
    return {block_start.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(blocks),
            store.data()};
  }
  int columns() const { return static_cast<int>(values.size()); }

 private:
  void fillColumn(const TrainingRows& index, int f, std::size_t next_block)
  {
    const std::vector<float>& column_values = values[static_cast<std::size_t>(f)];
    std::uint32_t* starts = block_start.data() + static_cast<std::size_t>(f) * blocks;
    int last = -1;
    for (const auto& [row, shifted] : index.postings(f))
    {
      const int block = row >> kBlockShift;
      if (block != last)
      {
        starts[block] = static_cast<std::uint32_t>(next_block++ * kBlockRows);
        last = block;
      }
      store[starts[block] + static_cast<std::uint32_t>(row & (kBlockRows - 1))] =
          rankOf<Rank>(column_values, shifted);
    }
  }
};

}  // namespace wifi_map_merge::forest_detail
