// Image similarity: shared SIFT features of two views of one place, and of different places.
#include <gtest/gtest.h>

#include "wifi_map_merge/appearance/features.h"
#include "wifi_map_merge/appearance/synthetic_scenes.h"

namespace app = wifi_map_merge::appearance;

namespace
{
int shared(const cv::Mat& a, const cv::Mat& b, const app::ImageFeatureOptions& parameters = {})
{
  const app::FeatureExtractor extractor(parameters);
  return app::SimilarityMeasure(parameters)
      .sharedFeatures(extractor.extract(a), extractor.extract(b));
}
}  // namespace

TEST(Features, SyntheticViewsHaveManyFeatures)
{
  const app::SyntheticWorld world(11);
  const app::ImageFeatures features = app::FeatureExtractor({}).extract(world.view(300, 1));
  EXPECT_GE(features.size(), 200u);
  EXPECT_EQ(features.descriptors.rows, static_cast<int>(features.size()));
  EXPECT_EQ(features.descriptors.type(), CV_8U);
}

TEST(Features, SamePlaceWithViewpointShiftSharesManyFeatures)
{
  const app::SyntheticWorld world(11);
  const int same_place = shared(world.view(300, 1), world.view(330, 2));
  EXPECT_GE(same_place, 100);
  // Less overlap, fewer shared features.
  EXPECT_LT(shared(world.view(300, 1), world.view(480, 3)), same_place);
}

TEST(Features, DifferentPlacesShareFewFeatures)
{
  const app::SyntheticWorld first(11), second(12);
  EXPECT_LT(shared(first.view(300, 1), second.view(300, 1)), 20);
  EXPECT_LT(shared(first.view(300, 1), first.view(1800, 1)), 20);  // same world, far apart
}

TEST(Features, HomographyModelAgreesOnAPlanarScene)
{
  app::ImageFeatureOptions homography;
  homography.model = app::GeometricModel::kHomography;
  const app::SyntheticWorld world(11), other(12);
  EXPECT_GE(shared(world.view(300, 1), world.view(330, 2), homography), 100);
  EXPECT_LT(shared(world.view(300, 1), other.view(300, 1), homography), 20);
}

TEST(Features, GeometricCheckRemovesRatioTestMatches)
{
  const app::ImageFeatureOptions parameters;
  const app::FeatureExtractor extractor(parameters);
  const app::SimilarityMeasure similarity(parameters);
  const app::SyntheticWorld first(11), second(12);
  const auto a = extractor.extract(first.view(300, 1));
  const auto b = extractor.extract(second.view(300, 1));
  EXPECT_LE(similarity.sharedFeatures(a, b),
            static_cast<int>(similarity.ratioMatches(a, b).size()));
}

TEST(Features, ImageWithoutTextureHasNoSharedFeatures)
{
  const cv::Mat blank(240, 320, CV_8UC1, cv::Scalar(128));
  EXPECT_EQ(shared(blank, blank), 0);
}

TEST(Features, ParametersOutOfRangeNameTheParameter)
{
  app::ImageFeatureOptions parameters;
  parameters.ratio = 1.5;
  try
  {
    app::validate(parameters, "~");
    FAIL() << "ratio 1.5 accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("~ratio"), std::string::npos) << error.what();
  }
  EXPECT_THROW(app::parseGeometricModel("affine", "~model"), std::invalid_argument);
}
