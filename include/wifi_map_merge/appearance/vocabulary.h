// Candidate selection for the appearance graph: a hierarchical bag-of-visual-words vocabulary
// (Nister & Stewenius, CVPR 2006) and an inverted index with tf-idf scoring. No ROS here.
//
// The idf weights come from the index (the images seen so far), not from the vocabulary's
// training images: those are the robot's first few frames of one place, and an idf fitted to
// them would mute exactly the words of that place, hiding the loop closures back to it.
//
// Why a tree and not cv::BOWKMeansTrainer: an inverted index only pays off when each word is
// rare (posting lists much shorter than the database), which needs thousands of words. A flat
// k-means vocabulary of K words costs K distances per descriptor to quantize and N*K per
// k-means iteration to train; a tree of branching b and depth L gives b^L words for b*L
// distances per descriptor. OpenCV offers only the flat version, so the tree is built here from
// cv::kmeans calls, one per node.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace wifi_map_merge
{
namespace appearance
{
struct VocabularyOptions
{
  int branching = 8;          ///< children per node
  int depth = 4;              ///< levels: up to branching^depth words
  int kmeans_iterations = 8;  ///< per node
  int training_images = 30;   ///< images whose descriptors train the first vocabulary
  /// Retrained on all images each time their number doubles, up to this many: a vocabulary
  /// of the first few frames knows one place only and quantises the rest coarsely.
  int max_training_images = 480;
};

void validate(const VocabularyOptions& parameters, const std::string& prefix);

using WordId = std::uint32_t;

/// A sparse, L2-normalised term-frequency vector, sorted by word.
using BowVector = std::vector<std::pair<WordId, float>>;

class VocabularyTree
{
 public:
  /// `descriptors_per_image`: CV_8U or CV_32F rows of each training image. Deterministic: the
  /// k-means seeds come from a fixed random state. Throws std::invalid_argument when there are
  /// fewer descriptors than `branching`.
  void train(const std::vector<cv::Mat>& descriptors_per_image,
             const VocabularyOptions& parameters);
  bool trained() const { return !nodes_.empty(); }
  std::size_t wordCount() const { return words_; }

  /// The leaf word of each descriptor row.
  std::vector<WordId> quantize(const cv::Mat& descriptors) const;
  /// Term-frequency vector of an image from its descriptors.
  BowVector bagOfWords(const cv::Mat& descriptors) const;

 private:
  struct Node
  {
    cv::Mat centers;            ///< CV_32F, one row per child
    std::vector<int> children;  ///< >= 0: node index; < 0: leaf word -(child + 1)
  };
  int build(const cv::Mat& samples, const std::vector<int>& rows, int level,
            const VocabularyOptions& parameters);
  WordId quantizeRow(const float* row, int length) const;

  std::vector<Node> nodes_;
  std::size_t words_ = 0;
};

/// Images scored against a query through the posting lists of the query's words only: cost
/// grows with the lengths of those lists, not with the number of images times their features.
class InvertedIndex
{
 public:
  /// Each document once; `vector` from VocabularyTree::bagOfWords.
  void add(std::size_t document, const BowVector& vector);
  /// The `count` documents of highest score (> 0), best first (ties: smaller id first). The
  /// score is sum over shared words of tf_query * tf_document * idf^2, idf = log(N / n_word)
  /// over the N documents indexed now: the cosine of the tf-idf vectors up to each document's
  /// norm, so a word every image has counts for nothing.
  std::vector<std::pair<std::size_t, float>> query(const BowVector& vector,
                                                   std::size_t count) const;
  std::size_t size() const { return documents_; }

 private:
  std::vector<std::vector<std::pair<std::uint32_t, float>>> postings_;  ///< per word
  std::size_t documents_ = 0;
  std::size_t highest_document_ = 0;
};

}  // namespace appearance
}  // namespace wifi_map_merge
