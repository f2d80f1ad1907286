// Known answers for the forest over cluster labels and its mixture (Algorithm 1).
#include <gtest/gtest.h>

#include <numeric>
#include <tuple>

#include <cmath>
#include <random>
#include <set>
#include "wifi_map_merge/core/correspondence.h"
#include "wifi_map_merge/core/signal_index.h"

using namespace wifi_map_merge;

TEST(Gmm, DensityEqualsTheClosedForm)
{
  Gmm gmm;
  gmm.sigma = 0.7;
  gmm.components = {{0, {0.0, 0.0}, 0.25}, {1, {2.0, -1.0}, 0.75}};
  const Eigen::Vector2d x(0.5, -0.2);
  const double s2 = 0.49;
  const double expected = 0.25 / (2 * M_PI * s2) * std::exp(-(0.25 + 0.04) / (2 * s2)) +
                          0.75 / (2 * M_PI * s2) * std::exp(-(2.25 + 0.64) / (2 * s2));
  EXPECT_NEAR(gmm.pdf(x), expected, 1e-12);
  EXPECT_NEAR(gmm.totalWeight(), 1.0, 1e-12);
  EXPECT_NEAR((gmm.weightedMean() - Eigen::Vector2d(1.5, -0.75)).norm(), 0.0, 1e-12);
}

TEST(Gmm, BuiltFromVotesWithMeansAtCentroidsAndZeroWeightsLeftOut)
{
  const std::vector<Eigen::Vector2d> centroids = {{0, 0}, {2, 0}, {4, 0}};
  Eigen::VectorXf votes(3);
  votes << 0.6f, 0.0f, 0.4f;
  const Gmm gmm = buildGmm(votes, centroids, 1.5);
  ASSERT_EQ(gmm.components.size(), 2u);
  EXPECT_EQ(gmm.components[0].cluster, 0);
  EXPECT_NEAR(gmm.components[0].weight, 0.6, 1e-6);
  EXPECT_EQ(gmm.components[1].mean, centroids[2]);
  EXPECT_DOUBLE_EQ(gmm.sigma, 1.5);
}

TEST(Gmm, DefaultSigmaIsTheMedianNearestCentroidSpacing)
{
  std::vector<Eigen::Vector2d> centroids;
  for (int i = 0; i < 10; ++i) centroids.emplace_back(2.0 * i, 0.0);
  centroids.emplace_back(100.0, 0.0);  // an outlier does not move the median
  EXPECT_NEAR(defaultGmmSigma(centroids), 2.0, 1e-9);
}

TEST(Forest, VotesForTheLabelOfTheNearestTrainingRows)
{
  // Three well separated label classes.
  FeatureMatrix features(90, 4);
  std::vector<int> labels;
  std::mt19937 random(5);
  std::normal_distribution<float> noise(0.0f, 0.3f);
  for (int r = 0; r < 90; ++r)
  {
    const int label = r % 3;
    labels.push_back(label);
    for (int c = 0; c < 4; ++c) features(r, c) = (c == label ? 5.0f : 0.0f) + noise(random);
  }
  WifiForest forest;
  ForestOptions options;
  options.trees = 50;
  forest.train(features, labels, 3, options);
  ASSERT_TRUE(forest.trained());
  FeatureMatrix queries(3, 4);
  queries << 5, 0, 0, 0, 0, 5, 0, 0, 0, 0, 5, 0;
  const Eigen::MatrixXf votes = forest.voteDistribution(queries);
  for (int q = 0; q < 3; ++q)
  {
    EXPECT_NEAR(votes.row(q).sum(), 1.0f, 1e-5f);
    Eigen::Index best = 0;
    votes.row(q).maxCoeff(&best);
    EXPECT_EQ(best, q);
    EXPECT_GT(votes(q, q), 0.8f);
  }
}

TEST(Forest, SparseRowsGrowTheSameTreesAsTheDenseMatrix)
{
  // WiFi-like rows: most access points unheard (-100), the rest at a few dB values. The
  // index's shift (its unheard value) must not change a single split or threshold.
  FeatureMatrix dense = FeatureMatrix::Constant(120, 12, -100.0f);
  std::vector<int> labels;
  std::mt19937 random(7);
  std::uniform_int_distribution<int> level(-90, -40);
  for (int r = 0; r < 120; ++r)
  {
    labels.push_back(r % 6);
    for (int c = 2 * (r % 6); c < 2 * (r % 6) + 3 && c < 12; ++c)
      dense(r, c) = static_cast<float>(level(random));
  }
  ForestOptions options;
  options.trees = 30;
  options.seed = 3;
  WifiForest from_dense, from_sparse;
  from_dense.train(dense, labels, 6, options);
  from_sparse.train(SignalIndex(dense, -100.0f), labels, 6, options);
  FeatureMatrix queries = dense.topRows(40);
  queries.array() += 0.5f;  // between training values: thresholds are compared, not just ranks
  const Eigen::MatrixXf a = from_dense.voteDistribution(queries),
                        b = from_sparse.voteDistribution(queries);
  EXPECT_EQ(a, b);
  EXPECT_GT(a.rowwise().maxCoeff().mean(), 0.5f);  // the trees did learn something
}

// A building of parts, each hearing its own access points, with rows in walk order (a part's
// rows together, one part revisited at the end): ranks stored by blocks of rows grow exactly
// the trees that dense ranks do, for one-byte and two-byte ranks, and so do samples kept in
// row order and rows renumbered into another order.
TEST(Forest, RanksStoredByBlocksOfRowsGrowTheSameTreesAsDenseRanks)
{
  const int parts = 12, per_part = 300, aps_per_part = 5;
  const int rows = parts * per_part + 200;
  FeatureMatrix features = FeatureMatrix::Constant(rows, parts * aps_per_part, -100.0f);
  std::vector<int> labels;
  std::mt19937 random(9);
  std::uniform_int_distribution<int> level(-90, -40);
  std::uniform_real_distribution<float> fine(-90.0f, -40.0f);
  for (int r = 0; r < rows; ++r)
  {
    const int part = r < parts * per_part ? r / per_part : 3;
    labels.push_back(2 * part + (r % 2));
    for (int c = part * aps_per_part; c < (part + 1) * aps_per_part; ++c)
      if (level(random) > -80)
        features(r, c) = c % aps_per_part == 0 ? fine(random) : static_cast<float>(level(random));
  }
  for (const bool two_byte_ranks : {false, true})
  {
    FeatureMatrix data = features;
    if (!two_byte_ranks)
      data = data.array().round();  // at most 51 distinct values a column: one-byte ranks
    ForestOptions options;
    options.trees = 12;
    options.seed = 4;
    const SignalIndex index(data, -100.0f);  // -100: unheard, as the grid model indexes
    WifiForest dense, blocked, dense_sorted, blocked_sorted;
    dense.train(index, labels, 2 * parts, options);
    options.dense_rank_bytes = 0;
    blocked.train(index, labels, 2 * parts, options);
    options.sorted_samples_from_rows = 0;  // and with every node's samples in row order,
    std::vector<int> order(static_cast<std::size_t>(rows));  // the rows renumbered in reverse
    std::iota(order.rbegin(), order.rend(), 0);
    blocked_sorted.train(index, labels, 2 * parts, options, nullptr, order);
    options.dense_rank_bytes = ForestOptions().dense_rank_bytes;
    dense_sorted.train(index, labels, 2 * parts, options);
    FeatureMatrix queries = data.topRows(rows / 3);
    queries.array() += 0.25f;
    const char* ranks = two_byte_ranks ? "two-byte ranks" : "one-byte ranks";
    EXPECT_EQ(dense.voteDistribution(queries), blocked.voteDistribution(queries)) << ranks;
    EXPECT_EQ(dense.voteDistribution(queries), blocked_sorted.voteDistribution(queries)) << ranks;
    EXPECT_EQ(dense.voteDistribution(queries), dense_sorted.voteDistribution(queries)) << ranks;
    EXPECT_GT(dense.voteDistribution(queries).rowwise().maxCoeff().mean(), 0.4f);
    order.pop_back();
    EXPECT_THROW(blocked.train(index, labels, 2 * parts, options, nullptr, order),
                 std::invalid_argument);
  }
}

// Ranks are stored in the narrowest type that holds them: one byte for WiFi readings, more for
// a column with more distinct values than 16 bits count, which must not wrap around.
TEST(Forest, RanksAColumnWithMoreDistinctValuesThanSixteenBitsHold)
{
  const int rows = 70000;
  FeatureMatrix features(rows, 1);
  std::vector<int> labels;
  for (int r = 0; r < rows; ++r)
  {
    features(r, 0) = static_cast<float>(r);
    labels.push_back(r >= 50000 ? 1 : 0);
  }
  ForestOptions options;
  options.trees = 5;
  WifiForest forest;
  forest.train(features, labels, 2, options);
  FeatureMatrix queries(7, 1);
  queries << 1000, 30000, 49900, 50100, 60000, 66000, 69000;
  const Eigen::MatrixXf votes = forest.voteDistribution(queries);
  for (int q = 0; q < 7; ++q)
    EXPECT_EQ(votes(q, 1), q < 3 ? 0.0f : 1.0f) << "query " << queries(q, 0);
}

// Columns most rows heard are also kept dense (chosen again as rows are added one at a time);
// the distances through them are the postings' sums exactly, before and after the choice.
TEST(SignalIndex, DenseColumnsGiveThePostingsDistancesExactly)
{
  std::mt19937 random(11);
  std::uniform_real_distribution<float> value(0.05f, 1.0f);
  std::bernoulli_distribution rare(0.05), common(0.9);
  const int columns = 6;
  SignalIndex index(columns, 0.0f);
  std::vector<FeatureVector> rows;
  FeatureVector query = FeatureVector::Zero(columns);
  for (int c = 0; c < columns; ++c) query[c] = value(random);
  for (int r = 0; r < 300; ++r)
  {
    FeatureVector row = FeatureVector::Zero(columns);
    for (int c = 0; c < columns; ++c)
      if (c < 2 ? common(random) : rare(random)) row[c] = value(random);
    rows.push_back(row);
    index.addRow(row);
    if (r != 10 && r != 63 && r != 64 && r != 299) continue;
    std::vector<float> d2;
    index.squaredDistances(index.query(query), 0.25f, d2);
    ASSERT_EQ(d2.size(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
      // The index's expansion, summed in the query's column order.
      float dot = 0.0f, norm = 0.0f, query_norm = 0.0f;
      for (int c = 0; c < columns; ++c)
      {
        if (query[c] != 0.0f) dot += query[c] * rows[i][c];
        norm += rows[i][c] * rows[i][c];
        query_norm += query[c] * query[c];
      }
      EXPECT_EQ(d2[i], std::max(0.0f, query_norm + 0.25f + norm - 2.0f * dot))
          << "row " << i << " of " << rows.size();
      EXPECT_NEAR(d2[i], 0.25f + (rows[i] - query).squaredNorm(), 1e-4f);
    }
  }
}

// nearest() looks only at the rows a query's postings reach and the lowest-norm others; it
// must rank exactly as a pass over every row does, by (distance, norm, row): with repeated
// rows (ties), rows that heard nothing, a building of many parts (few rows reached) and one
// where a query reaches most of the lowest-norm rows (the pass over every row is taken).
TEST(SignalIndex, NearestFromThePostingsRanksAsAPassOverEveryRow)
{
  std::mt19937 random(5);
  std::uniform_real_distribution<float> value(0.05f, 1.0f);
  const int parts = 30, per_part = 6;
  SignalIndex index(parts * per_part, 0.0f);
  std::vector<FeatureVector> rows;
  for (int r = 0; r < 3000; ++r)
  {
    FeatureVector row = FeatureVector::Zero(parts * per_part);
    const int part = r % parts;
    if (r % 97 != 0)  // every 97th row heard nothing
      for (int c = 0; c < per_part; ++c)
        if (value(random) < 0.7f) row[part * per_part + c] = value(random);
    if (r % 11 == 5) row = rows[static_cast<std::size_t>(r - 5)];  // repeats: exact ties
    rows.push_back(row);
    index.addRow(row);
  }
  auto expectBruteForceOrder = [&](const SparseQuery& query, float extra, int k)
  {
    std::vector<float> d2;
    index.squaredDistances(query, extra, d2);
    std::vector<int> order(d2.size());
    std::iota(order.begin(), order.end(), 0);
    auto norm = [&](int r) { return index.queryOfRow(r).squared_norm; };
    std::sort(order.begin(), order.end(),
              [&](int a, int b)
              { return std::make_tuple(d2[a], norm(a), a) < std::make_tuple(d2[b], norm(b), b); });
    const Neighbours near = index.nearest(query, extra, k);
    ASSERT_EQ(near.scans.size(), static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i)
    {
      EXPECT_EQ(near.scans[i], order[i]) << "neighbour " << i << " of " << k;
      EXPECT_EQ(near.distances[i], std::sqrt(d2[order[i]])) << "neighbour " << i;
    }
  };
  for (int q = 0; q < 200; ++q)
  {
    SCOPED_TRACE("query of row " + std::to_string(q * 13));
    expectBruteForceOrder(index.queryOfRow(q * 13), q % 2 ? 0.3f : 0.0f, 1 + q % 12);
  }
  // A query heard nowhere reaches no row: its nearest are the lowest-norm rows (the empty ones);
  // asking for more of them than are remembered takes the pass over every row.
  expectBruteForceOrder(SparseQuery{}, 0.0f, 3);
  expectBruteForceOrder(SparseQuery{}, 0.0f, 80);
}

// A scan's row built from its readings alone is the dense row's query, bit for bit: unknown
// access points left out, a repeated one's last reading kept, "unheard" readings dropped.
TEST(SignalIndex, ASparseRowFromReadingsIsTheDenseRowsQuery)
{
  AccessPointIndex aps;
  for (const char* name : {"ap0", "ap1", "ap2", "ap3", "ap4"}) aps.insert(name);
  const std::vector<WifiReading> readings = {{"ap3", -61.5},  {"ap0", -48.0},  {"new", -40.0},
                                             {"ap3", -70.25}, {"ap1", -100.0}, {"ap4", -130.0},
                                             {"ap2", -33.0}};
  for (const Representation representation : {Representation::kPowed, Representation::kDbm})
  {
    FeatureOptions options;
    options.representation = representation;
    options.rssi_offset_db = 2.5;
    SignalIndex dense_built(5, unheardFeatureValue(options));
    const SparseQuery dense = dense_built.query(featureRow(readings, aps, options));
    std::vector<int> columns;
    for (const WifiReading& reading : readings) columns.push_back(aps.find(reading.bssid));
    const SparseQuery sparse = sparseFeatureRow(readings, columns, options);
    EXPECT_EQ(sparse.entries, dense.entries);
    EXPECT_EQ(sparse.squared_norm, dense.squared_norm);
    ASSERT_EQ(sparse.entries.size(), 4u) << "ap4 at -130 dBm is unheard, 'new' is not the map's";
    EXPECT_EQ(sparse.entries[3].first, 3);
    EXPECT_EQ(sparse.entries[3].second,
              featureValue(-70.25, options) - unheardFeatureValue(options))
        << "the last of two readings of one access point";
    SignalIndex from_sparse(5, unheardFeatureValue(options));
    from_sparse.addRow(sparse);
    dense_built.addRow(featureRow(readings, aps, options));
    EXPECT_EQ(from_sparse.queryOfRow(0).entries, dense_built.queryOfRow(0).entries);
  }
}

// A copy shares the rows and postings of the index it was copied from (GridModel::extend):
// rows added to one copy, even to a column both share and across blocks of rows, change
// neither the original nor another copy. (A copy also starts a block of its own, so two
// copies extended on two threads never append to one shared block; no test here can see that
// race.)
TEST(SignalIndex, RowsAddedToACopyLeaveTheOriginalAndOtherCopiesAlone)
{
  std::mt19937 random(5);
  std::uniform_real_distribution<float> value(0.05f, 1.0f);
  std::bernoulli_distribution heard(0.3);
  const int columns = 40;
  const auto randomRow = [&]
  {
    FeatureVector row = FeatureVector::Zero(columns);
    for (int c = 0; c < columns; ++c)
      if (heard(random)) row[c] = value(random);
    return row;
  };
  SignalIndex original(columns, 0.0f);
  for (int r = 0; r < 500; ++r) original.addRow(randomRow());
  const std::vector<FeatureVector> added_one{randomRow(), randomRow()};
  std::vector<FeatureVector> added_two;
  // More entries than a block of rows holds: the copy's own blocks fill and move on.
  for (int r = 0; r < 7000; ++r) added_two.push_back(randomRow());
  SignalIndex one = original, two = original;
  SignalIndex expected_one = SignalIndex(columns, 0.0f), expected_two(columns, 0.0f);
  for (int r = 0; r < original.rows(); ++r)
  {
    expected_one.addRow(original.queryOfRow(r));
    expected_two.addRow(original.queryOfRow(r));
  }
  const SignalIndex untouched = expected_one;
  for (const auto& row : added_one)
  {
    one.addRow(row);
    expected_one.addRow(row);
  }
  for (const auto& row : added_two)
  {
    two.addRow(row);
    expected_two.addRow(row);
  }
  const auto same = [&](const SignalIndex& got, const SignalIndex& expected)
  {
    ASSERT_EQ(got.rows(), expected.rows());
    for (int r = 0; r < got.rows(); ++r)
      ASSERT_EQ(got.queryOfRow(r).entries, expected.queryOfRow(r).entries) << "row " << r;
    for (int c = 0; c < columns; ++c)
      ASSERT_EQ(got.postings(c), expected.postings(c)) << "column " << c;
    const SparseQuery query = got.query(randomRow());
    EXPECT_EQ(got.nearest(query, 0.0f, 5).scans, expected.nearest(query, 0.0f, 5).scans);
  };
  same(original, untouched);
  same(one, expected_one);
  same(two, expected_two);
}
