// The camera robot's appearance-based map (Erinc et al., Sec. III): an undirected graph whose
// vertices are images, each with the WiFi scan nearest to it in time, and whose edges join
// images sharing at least `similarity_threshold` SIFT features, weighted by that number.
// Built incrementally; no ROS here.
//
// Candidate selection: each new image is verified geometrically only against the
// `candidates` earlier images of highest tf-idf score in a bag-of-visual-words inverted index
// (vocabulary.h), plus the `recent_candidates` last images (consecutive keyframes are the
// likeliest edges and cost nothing to add). While candidates keep passing the check, the next
// ones in score order are verified too, up to `max_candidates`: a place seen many times has
// more true neighbours than `candidates`, and stopping at two misses in a row keeps the cost
// near `candidates` everywhere else. The per-image cost then grows with the posting
// lists, not with `images x features^2` as brute-force matching does. The vocabulary is
// trained on the first `vocabulary.training_images` images (matched to each other by brute
// force while it does not exist yet), then retrained on all images, and the index rebuilt,
// each time their number doubles up to `vocabulary.max_training_images`: amortised, a few
// re-quantisations per image.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "wifi_map_merge/appearance/features.h"
#include "wifi_map_merge/appearance/vocabulary.h"
#include "wifi_map_merge/appearance/wifi_assigner.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
namespace appearance
{
/// Rejected input (empty image, unsupported pixel type, time going backwards, bad scan). The
/// builder is left exactly as it was before the call.
class AppearanceInputError : public std::invalid_argument
{
 public:
  using std::invalid_argument::invalid_argument;
};

enum class CandidateSelection
{
  kVocabulary,  ///< top-K of the inverted index (the default)
  kBruteForce,  ///< every earlier image (reference for tests and the bench)
};

CandidateSelection parseCandidateSelection(const std::string& text, const std::string& parameter);

struct AppearanceOptions
{
  ImageFeatureOptions features;
  VocabularyOptions vocabulary;
  CandidateSelection selection = CandidateSelection::kVocabulary;
  int similarity_threshold = 20;     ///< shared features for an edge (> 0)
  int candidates = 8;                ///< top-K of the inverted index verified per image
  int max_candidates = 32;           ///< at most this many while candidates keep matching
  int recent_candidates = 2;         ///< last images always verified
  double max_wifi_gap = 2.0;         ///< seconds, see wifi_assigner.h
  std::string image_format = "jpg";  ///< kept images: "jpg", "png" or "none"
};

/// Throws std::invalid_argument naming the parameter (prefixed with `prefix`) to fix.
void validate(const AppearanceOptions& parameters, const std::string& prefix = "");

/// One settled vertex and its edges to earlier vertices (source: earlier, target: this one).
struct NewVertex
{
  AppearanceVertex vertex;
  std::vector<AppearanceEdge> edges;
  bool wifi_within_gap = false;
};

struct BuilderStatistics
{
  std::size_t images = 0;         ///< accepted images (= vertices, settled or not)
  std::size_t settled = 0;        ///< vertices with their WiFi scan
  std::size_t edges = 0;          ///< edges between all accepted images
  std::size_t stale_wifi = 0;     ///< settled vertices whose scan is beyond max_wifi_gap
  std::size_t verifications = 0;  ///< geometric checks run
  bool vocabulary_trained = false;
};

class AppearanceGraphBuilder
{
 public:
  /// Called once per vertex, in id order, when its WiFi scan is settled. Runs inside
  /// addImage/addWifiScan/finish on the caller's thread.
  using VertexCallback = std::function<void(const NewVertex&)>;

  explicit AppearanceGraphBuilder(const AppearanceOptions& parameters);
  ~AppearanceGraphBuilder();
  AppearanceGraphBuilder(const AppearanceGraphBuilder&) = delete;
  AppearanceGraphBuilder& operator=(const AppearanceGraphBuilder&) = delete;

  void setVertexCallback(VertexCallback callback) { callback_ = std::move(callback); }

  /// Adds one keyframe; returns its vertex id (0, 1, 2, ...). `image`: CV_8UC1 grey, CV_8UC3
  /// BGR or CV_8UC4 BGRA; `stamp` (seconds) after the previous image's.
  VertexId addImage(double stamp, const cv::Mat& image);
  /// `stamp` after the previous scan's; every reading valid (see validateScan).
  void addWifiScan(const WifiScanSample& scan);
  /// Settles the vertices still waiting for WiFi (see wifi_assigner.h).
  void finish();

  /// The settled vertices and the edges between them.
  AppearanceMap map(const std::string& name) const;
  /// Encoded image of a vertex (empty when image_format is "none"); throws on an unknown id.
  const std::vector<unsigned char>& encodedImage(VertexId id) const;
  const std::string& imageExtension() const { return parameters_.image_format; }
  /// Edges of an accepted image to earlier images, settled or not.
  const std::vector<AppearanceEdge>& edgesOf(VertexId id) const;
  BuilderStatistics statistics() const;
  const AppearanceOptions& parameters() const { return parameters_; }

 private:
  struct Record;
  void checkImage(double stamp, const cv::Mat& image) const;
  /// Earlier images always verified (recent ones; all of them for brute force or before the
  /// vocabulary exists), and the index's ranking, best first (see the file comment).
  void selectCandidates(const Record& record, std::vector<std::size_t>& always,
                        std::vector<std::size_t>& ranked) const;
  void trainVocabulary();
  void settle(const std::vector<WifiAssignment>& assignments);

  AppearanceOptions parameters_;
  FeatureExtractor extractor_;
  SimilarityMeasure similarity_;
  VocabularyTree vocabulary_;
  InvertedIndex index_;
  WifiAssigner wifi_;
  std::vector<std::unique_ptr<Record>> records_;  ///< index = vertex id
  std::vector<AppearanceVertex> settled_;
  double last_image_stamp_;
  double last_scan_stamp_;
  std::size_t edge_count_ = 0;
  std::size_t stale_wifi_ = 0;
  std::size_t verifications_ = 0;
  std::size_t next_training_ = 0;  ///< image count of the next (re)training of the vocabulary
  VertexCallback callback_;
};

/// Writes `map` with writeAppearanceMap and the builder's images as images/<id>.<ext>
/// (images first, so a folder with CSV files always has its images).
void saveAppearanceFolder(const AppearanceGraphBuilder& builder, const AppearanceMap& map,
                          const std::string& directory);

}  // namespace appearance
}  // namespace wifi_map_merge
