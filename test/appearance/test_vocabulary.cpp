// The visual vocabulary and the inverted index behind candidate selection: known scores and
// rankings on hand-made vectors, and a trained tree quantising its own training data.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "wifi_map_merge/appearance/vocabulary.h"

namespace app = wifi_map_merge::appearance;

TEST(InvertedIndex, RanksByIdfWeightedSharedWordsAndIgnoresWordsEveryImageHas)
{
  app::InvertedIndex index;
  index.add(0, {{1, 1.0f}, {9, 1.0f}});
  index.add(1, {{2, 1.0f}, {9, 1.0f}});
  index.add(2, {{1, 0.6f}, {3, 0.8f}, {9, 1.0f}});
  index.add(3, {{4, 1.0f}, {9, 1.0f}});
  ASSERT_EQ(index.size(), 4u);

  // Word 1 is in 2 of 4 images: idf = log 2, score = tf_query * tf_doc * idf^2.
  const auto ranked = index.query({{1, 1.0f}}, 10);
  ASSERT_EQ(ranked.size(), 2u);
  EXPECT_EQ(ranked[0].first, 0u);
  EXPECT_NEAR(ranked[0].second, std::log(2.0) * std::log(2.0), 1e-5);
  EXPECT_EQ(ranked[1].first, 2u);
  EXPECT_NEAR(ranked[1].second, 0.6 * std::log(2.0) * std::log(2.0), 1e-5);

  // Word 9 is in every image: it tells nothing, so it proposes nothing.
  EXPECT_TRUE(index.query({{9, 1.0f}}, 10).empty());
  // A rarer word (1 of 4) outweighs a commoner one (2 of 4).
  const auto mixed = index.query({{1, 1.0f}, {4, 1.0f}}, 1);
  ASSERT_EQ(mixed.size(), 1u);
  EXPECT_EQ(mixed[0].first, 3u);
  EXPECT_TRUE(index.query({{1, 1.0f}}, 0).empty());
  EXPECT_TRUE(app::InvertedIndex().query({{1, 1.0f}}, 5).empty());
}

TEST(VocabularyTree, SeparatedClustersGetTheirOwnWordsAndUnitVectors)
{
  // Four tight clusters of 128-D descriptors far apart: a tree of branching 4, depth 1 must
  // give each cluster one word.
  cv::RNG rng(3);
  std::vector<cv::Mat> images;
  for (int image = 0; image < 4; ++image)
  {
    cv::Mat descriptors(40, 128, CV_8U);
    for (int row = 0; row < descriptors.rows; ++row)
    {
      const int cluster = row % 4;
      for (int col = 0; col < 128; ++col)
        descriptors.at<unsigned char>(row, col) =
            static_cast<unsigned char>((col / 32 == cluster ? 200 : 10) + rng.uniform(0, 5));
    }
    images.push_back(descriptors);
  }
  app::VocabularyOptions parameters;
  parameters.branching = 4;
  parameters.depth = 1;
  parameters.training_images = 4;
  parameters.max_training_images = 4;
  app::validate(parameters, "");
  app::VocabularyTree tree;
  tree.train(images, parameters);
  ASSERT_TRUE(tree.trained());
  EXPECT_EQ(tree.wordCount(), 4u);
  const std::vector<app::WordId> words = tree.quantize(images[0]);
  for (int row = 4; row < images[0].rows; ++row) EXPECT_EQ(words[row], words[row % 4]);
  EXPECT_NE(words[0], words[1]);
  EXPECT_NE(words[0], words[2]);
  EXPECT_NE(words[0], words[3]);

  const app::BowVector vector = tree.bagOfWords(images[1]);
  ASSERT_EQ(vector.size(), 4u);
  double norm = 0.0;
  for (const auto& entry : vector) norm += entry.second * entry.second;
  EXPECT_NEAR(norm, 1.0, 1e-5);
  EXPECT_NEAR(vector[0].second, 0.5, 1e-5);  // ten descriptors in each of four words
}

TEST(VocabularyTree, ParametersOutOfRangeNameTheParameter)
{
  app::VocabularyOptions parameters;
  parameters.max_training_images = parameters.training_images - 1;
  try
  {
    app::validate(parameters, "~vocabulary_");
    FAIL() << "max_training_images below training_images accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("~vocabulary_max_training_images"), std::string::npos);
  }
  app::VocabularyTree tree;
  EXPECT_THROW(tree.train({cv::Mat(3, 128, CV_8U, cv::Scalar(1))}, {}), std::invalid_argument);
  EXPECT_THROW(tree.quantize(cv::Mat(1, 128, CV_8U)), std::logic_error);
}
