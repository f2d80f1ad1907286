#include "wifi_map_merge/appearance/graph_builder.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
namespace appearance
{
namespace fs = std::filesystem;

CandidateSelection parseCandidateSelection(const std::string& text, const std::string& parameter)
{
  if (text == "vocabulary") return CandidateSelection::kVocabulary;
  if (text == "brute_force") return CandidateSelection::kBruteForce;
  throw std::invalid_argument("parameter " + parameter +
                              " must be 'vocabulary' or 'brute_force', got '" + text + "'");
}

void validate(const AppearanceOptions& p, const std::string& prefix)
{
  validate(p.features, prefix);
  validate(p.vocabulary, prefix + "vocabulary_");
  auto require = [&](bool ok, const std::string& name, const std::string& rule, double value)
  {
    if (!ok)
      throw std::invalid_argument("parameter " + prefix + name + " " + rule + ", got " +
                                  std::to_string(value));
  };
  require(p.similarity_threshold >= 1, "similarity_threshold", "must be >= 1 shared feature",
          p.similarity_threshold);
  require(p.candidates >= 1, "candidates", "must be >= 1", p.candidates);
  require(p.max_candidates >= p.candidates, "max_candidates", "must be >= candidates",
          p.max_candidates);
  require(p.recent_candidates >= 0, "recent_candidates", "must be >= 0", p.recent_candidates);
  require(std::isfinite(p.max_wifi_gap) && p.max_wifi_gap >= 0.0, "max_wifi_gap",
          "must be a finite number of seconds >= 0", p.max_wifi_gap);
  if (p.image_format != "jpg" && p.image_format != "png" && p.image_format != "none")
    throw std::invalid_argument("parameter " + prefix +
                                "image_format must be 'jpg', 'png' or 'none', got '" +
                                p.image_format + "'");
}

struct AppearanceGraphBuilder::Record
{
  double stamp = 0.0;
  ImageFeatures features;
  BowVector bow;
  std::vector<AppearanceEdge> edges;  ///< to earlier images
  std::vector<unsigned char> encoded;
};

AppearanceGraphBuilder::AppearanceGraphBuilder(const AppearanceOptions& parameters)
    : parameters_((validate(parameters), parameters)),
      extractor_(parameters.features),
      similarity_(parameters.features),
      wifi_(parameters.max_wifi_gap),
      last_image_stamp_(-std::numeric_limits<double>::infinity()),
      last_scan_stamp_(-std::numeric_limits<double>::infinity()),
      next_training_(static_cast<std::size_t>(parameters.vocabulary.training_images))
{
}

AppearanceGraphBuilder::~AppearanceGraphBuilder() = default;

void AppearanceGraphBuilder::checkImage(double stamp, const cv::Mat& image) const
{
  const std::string where = "image at " + std::to_string(stamp) + ": ";
  if (!std::isfinite(stamp)) throw AppearanceInputError("image stamp is not a finite number");
  if (image.empty()) throw AppearanceInputError(where + "empty image");
  if (image.depth() != CV_8U ||
      (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
    throw AppearanceInputError(where + "unsupported pixel type " + cv::typeToString(image.type()) +
                               " (need 8-bit grey, BGR or BGRA)");
  if (image.dims != 2 || image.rows < 16 || image.cols < 16)
    throw AppearanceInputError(where + "image smaller than 16x16 pixels");
  if (stamp <= last_image_stamp_)
    throw AppearanceInputError(where + "time going backwards: previous image was at " +
                               std::to_string(last_image_stamp_));
}

VertexId AppearanceGraphBuilder::addImage(double stamp, const cv::Mat& image)
{
  checkImage(stamp, image);
  const VertexId id = records_.size();
  auto record = std::make_unique<Record>();
  record->stamp = stamp;
  record->features = extractor_.extract(image);
  if (vocabulary_.trained()) record->bow = vocabulary_.bagOfWords(record->features.descriptors);
  if (parameters_.image_format != "none")
  {
    std::vector<int> options;
    if (parameters_.image_format == "jpg") options = {cv::IMWRITE_JPEG_QUALITY, 90};
    cv::imencode("." + parameters_.image_format, image, record->encoded, options);
  }
  std::vector<std::size_t> always, ranked;
  selectCandidates(*record, always, ranked);
  std::map<std::size_t, int> shared_with;  // candidate -> shared features, each verified once
  const auto matches = [&](std::size_t candidate)
  {
    auto found = shared_with.find(candidate);
    if (found == shared_with.end())
    {
      ++verifications_;
      found = shared_with
                  .emplace(candidate, similarity_.sharedFeatures(records_[candidate]->features,
                                                                 record->features))
                  .first;
    }
    return found->second >= parameters_.similarity_threshold;
  };
  for (const std::size_t candidate : always) matches(candidate);
  std::size_t misses_in_a_row = 0;
  for (std::size_t rank = 0; rank < ranked.size(); ++rank)
  {
    misses_in_a_row = matches(ranked[rank]) ? 0 : misses_in_a_row + 1;
    if (rank + 1 >= static_cast<std::size_t>(parameters_.candidates) && misses_in_a_row >= 2) break;
  }
  for (const auto& [candidate, shared] : shared_with)
    if (shared >= parameters_.similarity_threshold)
      record->edges.push_back(AppearanceEdge{candidate, id, static_cast<double>(shared)});

  // Everything that can fail is done: commit.
  if (vocabulary_.trained()) index_.add(id, record->bow);
  edge_count_ += record->edges.size();
  records_.push_back(std::move(record));
  last_image_stamp_ = stamp;
  if (records_.size() >= next_training_ &&
      records_.size() <= static_cast<std::size_t>(parameters_.vocabulary.max_training_images))
    trainVocabulary();
  settle(wifi_.addVertex(id, stamp));
  return id;
}

void AppearanceGraphBuilder::selectCandidates(const Record& record,
                                              std::vector<std::size_t>& always,
                                              std::vector<std::size_t>& ranked) const
{
  const std::size_t earlier = records_.size();
  if (parameters_.selection == CandidateSelection::kBruteForce || !vocabulary_.trained())
  {
    for (std::size_t i = 0; i < earlier; ++i) always.push_back(i);
    return;
  }
  const std::size_t recent = std::min<std::size_t>(parameters_.recent_candidates, earlier);
  for (std::size_t i = earlier - recent; i < earlier; ++i) always.push_back(i);
  for (const auto& [document, score] :
       index_.query(record.bow, static_cast<std::size_t>(parameters_.max_candidates)))
    ranked.push_back(document);
}

void AppearanceGraphBuilder::trainVocabulary()
{
  std::vector<cv::Mat> descriptors;
  for (const auto& record : records_) descriptors.push_back(record->features.descriptors);
  try
  {
    vocabulary_.train(descriptors, parameters_.vocabulary);
  }
  catch (const std::invalid_argument&)
  {
    return;  // too few features so far (blank images): the next image tries again
  }
  next_training_ = 2 * records_.size();
  index_ = InvertedIndex();
  for (std::size_t id = 0; id < records_.size(); ++id)
  {
    records_[id]->bow = vocabulary_.bagOfWords(records_[id]->features.descriptors);
    index_.add(id, records_[id]->bow);
  }
}

void AppearanceGraphBuilder::addWifiScan(const WifiScanSample& scan)
{
  try
  {
    validateScan(scan);
  }
  catch (const std::invalid_argument& error)
  {
    throw AppearanceInputError(error.what());
  }
  if (scan.stamp <= last_scan_stamp_)
    throw AppearanceInputError("WiFi scan at " + std::to_string(scan.stamp) +
                               ": time going backwards: previous scan was at " +
                               std::to_string(last_scan_stamp_));
  last_scan_stamp_ = scan.stamp;
  settle(wifi_.addScan(scan));
}

void AppearanceGraphBuilder::finish()
{
  settle(wifi_.finish());
}

void AppearanceGraphBuilder::settle(const std::vector<WifiAssignment>& assignments)
{
  // All of them are recorded before any callback runs: a throwing callback loses nothing.
  std::vector<NewVertex> settled;
  for (const WifiAssignment& assignment : assignments)
  {
    settled.push_back(
        NewVertex{AppearanceVertex{assignment.vertex, assignment.vertex_stamp, assignment.readings},
                  records_[assignment.vertex]->edges, assignment.within_gap});
    settled_.push_back(settled.back().vertex);
    if (!assignment.within_gap) ++stale_wifi_;
  }
  if (callback_)
    for (const NewVertex& vertex : settled) callback_(vertex);
}

AppearanceMap AppearanceGraphBuilder::map(const std::string& name) const
{
  AppearanceMap map;
  map.name = name;
  map.vertices = settled_;
  for (const AppearanceVertex& vertex : settled_)
    for (const AppearanceEdge& edge : records_[vertex.id]->edges) map.edges.push_back(edge);
  return map;
}

const std::vector<unsigned char>& AppearanceGraphBuilder::encodedImage(VertexId id) const
{
  if (id >= records_.size()) throw std::out_of_range("no vertex " + std::to_string(id));
  return records_[id]->encoded;
}

const std::vector<AppearanceEdge>& AppearanceGraphBuilder::edgesOf(VertexId id) const
{
  if (id >= records_.size()) throw std::out_of_range("no vertex " + std::to_string(id));
  return records_[id]->edges;
}

BuilderStatistics AppearanceGraphBuilder::statistics() const
{
  BuilderStatistics statistics;
  statistics.images = records_.size();
  statistics.settled = settled_.size();
  statistics.edges = edge_count_;
  statistics.stale_wifi = stale_wifi_;
  statistics.verifications = verifications_;
  statistics.vocabulary_trained = vocabulary_.trained();
  return statistics;
}

void saveAppearanceFolder(const AppearanceGraphBuilder& builder, const AppearanceMap& map,
                          const std::string& directory)
{
  if (builder.imageExtension() != "none")
  {
    const fs::path images = fs::path(directory) / "images";
    fs::create_directories(images);
    for (const AppearanceVertex& vertex : map.vertices)
    {
      const std::vector<unsigned char>& bytes = builder.encodedImage(vertex.id);
      const fs::path path = images / (std::to_string(vertex.id) + "." + builder.imageExtension());
      std::ofstream out(path, std::ios::binary);
      out.write(reinterpret_cast<const char*>(bytes.data()),
                static_cast<std::streamsize>(bytes.size()));
      if (!out) throw std::runtime_error("cannot write " + path.string());
    }
  }
  writeAppearanceMap(map, directory);
}

}  // namespace appearance
}  // namespace wifi_map_merge
