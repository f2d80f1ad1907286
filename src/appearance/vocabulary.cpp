#include "wifi_map_merge/appearance/vocabulary.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace wifi_map_merge
{
namespace appearance
{
void validate(const VocabularyOptions& p, const std::string& prefix)
{
  auto require = [&](bool ok, const std::string& name, const std::string& rule, int value)
  {
    if (!ok)
      throw std::invalid_argument("parameter " + prefix + name + " " + rule + ", got " +
                                  std::to_string(value));
  };
  require(p.branching >= 2 && p.branching <= 64, "branching", "must be in [2, 64]", p.branching);
  require(p.depth >= 1 && p.depth <= 8, "depth", "must be in [1, 8]", p.depth);
  require(std::pow(p.branching, p.depth) <= 1e6, "depth",
          "gives more than a million words with this branching", p.depth);
  require(p.kmeans_iterations >= 1, "kmeans_iterations", "must be >= 1", p.kmeans_iterations);
  require(p.training_images >= 2, "training_images", "must be >= 2", p.training_images);
  require(p.max_training_images >= p.training_images, "max_training_images",
          "must be >= training_images", p.max_training_images);
}

namespace
{
cv::Mat asFloat(const cv::Mat& descriptors)
{
  if (descriptors.type() == CV_32F) return descriptors;
  cv::Mat converted;
  descriptors.convertTo(converted, CV_32F);
  return converted;
}
}  // namespace

void VocabularyTree::train(const std::vector<cv::Mat>& descriptors_per_image,
                           const VocabularyOptions& parameters)
{
  cv::Mat samples;
  for (const cv::Mat& descriptors : descriptors_per_image)
    if (!descriptors.empty()) samples.push_back(asFloat(descriptors));
  if (samples.rows < parameters.branching)
    throw std::invalid_argument("vocabulary training needs at least " +
                                std::to_string(parameters.branching) + " descriptors, got " +
                                std::to_string(samples.rows));
  nodes_.clear();
  words_ = 0;
  const cv::RNG saved = cv::theRNG();
  cv::theRNG().state = 0x5eed;  // reproducible vocabularies, hence reproducible graphs
  std::vector<int> all_rows(samples.rows);
  std::iota(all_rows.begin(), all_rows.end(), 0);
  build(samples, all_rows, 0, parameters);
  cv::theRNG() = saved;
}

int VocabularyTree::build(const cv::Mat& samples, const std::vector<int>& rows, int level,
                          const VocabularyOptions& parameters)
{
  const int node_index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  const int k = std::min<int>(parameters.branching, static_cast<int>(rows.size()));
  cv::Mat subset(static_cast<int>(rows.size()), samples.cols, CV_32F);
  for (std::size_t i = 0; i < rows.size(); ++i) samples.row(rows[i]).copyTo(subset.row(i));
  cv::Mat labels, centers;
  if (k >= 2)
    cv::kmeans(subset, k, labels,
               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                parameters.kmeans_iterations, 1e-3),
               1, cv::KMEANS_PP_CENTERS, centers);
  else
  {
    centers = subset.row(0).clone();
    labels = cv::Mat::zeros(subset.rows, 1, CV_32S);
  }
  nodes_[node_index].centers = centers;

  std::vector<std::vector<int>> members(k);
  for (int i = 0; i < labels.rows; ++i) members[labels.at<int>(i)].push_back(rows[i]);
  std::vector<int> children(k);
  for (int child = 0; child < k; ++child)
  {
    const bool leaf = level + 1 >= parameters.depth ||
                      static_cast<int>(members[child].size()) < 2 * parameters.branching;
    if (leaf)
    {
      children[child] = -static_cast<int>(words_) - 1;
      ++words_;
    }
    else
      children[child] = build(samples, members[child], level + 1, parameters);
  }
  nodes_[node_index].children = std::move(children);  // nodes_ may have reallocated
  return node_index;
}

WordId VocabularyTree::quantizeRow(const float* row, int length) const
{
  int node = 0;
  while (true)
  {
    const Node& current = nodes_[node];
    int best = 0;
    float best_distance = std::numeric_limits<float>::max();
    for (int child = 0; child < current.centers.rows; ++child)
    {
      const float distance =
          cv::normL2Sqr<float, float>(row, current.centers.ptr<float>(child), length);
      if (distance < best_distance)
      {
        best_distance = distance;
        best = child;
      }
    }
    const int next = current.children[best];
    if (next < 0) return static_cast<WordId>(-next - 1);
    node = next;
  }
}

std::vector<WordId> VocabularyTree::quantize(const cv::Mat& descriptors) const
{
  if (!trained()) throw std::logic_error("VocabularyTree::quantize before train");
  const cv::Mat rows = asFloat(descriptors);
  std::vector<WordId> words(rows.rows);
  for (int row = 0; row < rows.rows; ++row)
    words[row] = quantizeRow(rows.ptr<float>(row), rows.cols);
  return words;
}

BowVector VocabularyTree::bagOfWords(const cv::Mat& descriptors) const
{
  std::vector<WordId> words = quantize(descriptors);
  std::sort(words.begin(), words.end());
  BowVector vector;
  for (std::size_t i = 0; i < words.size();)
  {
    std::size_t j = i;
    while (j < words.size() && words[j] == words[i]) ++j;
    vector.emplace_back(words[i], static_cast<float>(j - i));
    i = j;
  }
  double norm = 0.0;
  for (const auto& entry : vector) norm += static_cast<double>(entry.second) * entry.second;
  if (norm > 0.0)
    for (auto& entry : vector) entry.second = static_cast<float>(entry.second / std::sqrt(norm));
  return vector;
}

void InvertedIndex::add(std::size_t document, const BowVector& vector)
{
  for (const auto& [word, weight] : vector)
  {
    if (word >= postings_.size()) postings_.resize(word + 1);
    postings_[word].emplace_back(static_cast<std::uint32_t>(document), weight);
  }
  highest_document_ = std::max(highest_document_, document);
  ++documents_;
}

std::vector<std::pair<std::size_t, float>> InvertedIndex::query(const BowVector& vector,
                                                                std::size_t count) const
{
  std::vector<std::pair<std::size_t, float>> ranked;
  if (documents_ == 0 || count == 0) return ranked;
  std::vector<float> scores(highest_document_ + 1, 0.0f);
  const double documents = static_cast<double>(documents_);
  for (const auto& [word, weight] : vector)
  {
    if (word >= postings_.size() || postings_[word].empty()) continue;
    const double idf = std::log(documents / static_cast<double>(postings_[word].size()));
    const float query_weight = static_cast<float>(weight * idf * idf);
    if (query_weight <= 0.0f) continue;
    for (const auto& [document, document_weight] : postings_[word])
      scores[document] += query_weight * document_weight;
  }
  for (std::size_t document = 0; document < scores.size(); ++document)
    if (scores[document] > 0.0f) ranked.emplace_back(document, scores[document]);
  const std::size_t kept = std::min(count, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + kept, ranked.end(),
                    [](const auto& a, const auto& b)
                    { return a.second > b.second || (a.second == b.second && a.first < b.first); });
  ranked.resize(kept);
  return ranked;
}

}  // namespace appearance
}  // namespace wifi_map_merge
