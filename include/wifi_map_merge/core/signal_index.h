// Nearest scans in signal space through an inverted index (access point -> scans that heard
// it). A scan hears a few dozen of a building's access points, so the distance expansion
// |q - s|^2 = |q|^2 + |s|^2 - 2 q.s needs q.s only over the access points both heard; with
// values shifted so that "unheard" is 0, a query costs the postings of its access points plus
// one pass over the scans, instead of scans x access points. Neither OpenCV's FLANN nor Eigen
// offers an exact sparse k-NN of this kind, hence the hand-written index. Columns most rows
// heard (one building's strong access points) are kept dense as well: a contiguous pass over
// them vectorises, where their postings cost a scattered add per row. The sums are the same.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "wifi_map_merge/core/features.h"

namespace wifi_map_merge
{
/// The k nearest rows of a query, ascending distance.
struct Neighbours
{
  std::vector<int> scans;
  std::vector<float> distances;
};

/// A query: (column, value - unheard) for every access point heard, and its squared norm.
struct SparseQuery
{
  std::vector<std::pair<int, float>> entries;
  float squared_norm = 0.0f;
};

/// query() of featureRow(readings, index, options) for an index whose unheard value is
/// unheardFeatureValue(options), built from the readings and each one's column in the index
/// (-1: not the map's) alone: a dense row has a column per access point of the map (7,500 at
/// 100x the paper's size) for the few dozen a scan heard, and filling and scanning those rows
/// was most of indexing a large map.
SparseQuery sparseFeatureRow(const std::vector<WifiReading>& readings,
                             const std::vector<int>& columns, const FeatureOptions& options);
/// The same of `count` readings given as their RSSI and columns (a PackedWifiMap's arrays).
SparseQuery sparseFeatureRow(const double* rssi, const int* columns, std::size_t count,
                             const FeatureOptions& options);

/// One row's (column, value) entries where the index keeps them (all rows in one array: a
/// building's 100,000 rows as as many vectors cost an allocation each to build and to copy).
struct RowEntries
{
  const std::pair<int, float>* first = nullptr;
  const std::pair<int, float>* last = nullptr;
  const std::pair<int, float>* begin() const { return first; }
  const std::pair<int, float>* end() const { return last; }
  std::size_t size() const { return static_cast<std::size_t>(last - first); }
  bool empty() const { return first == last; }
};

class SignalIndex
{
 public:
  SignalIndex() = default;
  /// Indexes the rows; `unheard` is the value of an access point a row did not hear.
  SignalIndex(const FeatureMatrix& rows, float unheard);
  /// An empty index of rows with `columns` columns, filled by addRow (no dense matrix kept).
  SignalIndex(int columns, float unheard);
  void addRow(const FeatureVector& row);
  /// `count` more columns, unheard by every row so far (access points new to a grown map).
  void addColumns(int count);
  /// The same row as its heard entries (query() of it, or sparseFeatureRow).
  void addRow(const SparseQuery& row);

  SparseQuery query(const FeatureVector& row) const;
  /// The query of indexed row `row`.
  SparseQuery queryOfRow(int row) const;

  /// Squared distances from the query to every row; `extra_energy` is added to each (the
  /// query's energy in columns the index does not have).
  void squaredDistances(const SparseQuery& query, float extra_energy,
                        std::vector<float>& out) const;
  /// The `count` nearest rows, ascending by distance, then squared norm, then row. When the
  /// query's postings are fewer than the rows and none is a dense column, only the rows they
  /// reach and the rows of lowest norm are looked at (a row that shares no access point with
  /// the query is as far as its norm says): the same answer as a pass over every row, in time
  /// that follows the postings rather than the map's size.
  Neighbours nearest(const SparseQuery& query, float extra_energy, int count) const;

  int rows() const { return static_cast<int>(squared_norms_.size()); }
  int columns() const { return static_cast<int>(postings_.size()); }
  /// The value of an access point a row did not hear; stored values are shifted by it.
  float unheard() const { return unheard_; }
  /// Rows that heard column `column`, with their shifted values.
  const std::vector<std::pair<int, float>>& postings(int column) const
  {
    const auto& shared = postings_[static_cast<std::size_t>(column)];
    return shared ? *shared : kNoPostings;
  }
  /// Row `r`'s heard columns with their shifted values, in ascending column order.
  RowEntries row(int r) const
  {
    const std::pair<int, float>* first = row_first_[static_cast<std::size_t>(r)];
    return {first, first + row_size_[static_cast<std::size_t>(r)]};
  }

 private:
  float unheard_ = 0.0f;
  using Entries = std::vector<std::pair<int, float>>;
  static const Entries kNoPostings;
  /// True in the index that made it, false in a copy: a copy shares what it was copied from.
  struct SoleOwner
  {
    bool value = true;
    SoleOwner() = default;
    SoleOwner(const SoleOwner&) {}
    SoleOwner& operator=(const SoleOwner&)
    {
      value = false;
      return *this;
    }
    SoleOwner(SoleOwner&&) = default;
    SoleOwner& operator=(SoleOwner&&) = default;
  };
  // A copy (GridModel::extend: a grown map's model beside the one a merger holds) shares the
  // rows and the postings, which take most of the memory: copied, a building's (100,000 rows)
  // cost 80-240 ms of page faults. A shared column is copied when a row is added to it; rows
  // are never changed once added.
  std::vector<std::shared_ptr<Entries>> postings_;  ///< per column: (row, value); null: none
  /// The rows' (column, value) entries, in blocks that never reallocate (row_first_ points
  /// into them); a copy starts a block of its own for the rows it adds.
  std::vector<std::shared_ptr<Entries>> row_blocks_;
  SoleOwner owns_last_block_;
  std::vector<const std::pair<int, float>*> row_first_;
  std::vector<std::uint32_t> row_size_;
  std::vector<float> squared_norms_;
  /// Per column: its index in dense_, or -1. Chosen again each time the rows double, so a
  /// dense copy holds at most 8 values per posting: 4 times the postings' own memory.
  std::vector<int> dense_of_;
  std::vector<std::vector<float>> dense_;  ///< a shifted value per row, 0 where unheard
  std::size_t dense_chosen_at_ = 0;        ///< rows when dense_ was chosen
  /// The rows of lowest squared norm (then lowest index), ascending: the nearest of the rows a
  /// query shares no access point with.
  std::vector<int> low_norm_rows_;

  void chooseDenseColumns();
  void rememberLowNorm(int row);
  /// nearest()'s candidates (squared distance, row) from the postings alone; false when a pass
  /// over every row is cheaper or the query reaches too many of the lowest-norm rows.
  bool candidatesFromPostings(const SparseQuery& query, float extra_energy, std::size_t count,
                              std::vector<std::pair<float, int>>& candidates) const;
};

}  // namespace wifi_map_merge
