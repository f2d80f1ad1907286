#include "wifi_map_merge/merger/map_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge::merger
{
namespace
{
std::string xmlEscape(const std::string& text)
{
  std::string out;
  for (char c : text)
  {
    switch (c)
    {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// map_server's trinary image of a grid (row 0 the top), as an OpenCV image of its own.
cv::Mat trinary(const GridImage& grid)
{
  std::vector<std::uint8_t> pixels = mapServerImage(grid);
  return cv::Mat(grid.height, grid.width, CV_8UC1, pixels.data()).clone();
}

std::string vertexKey(const std::string& map, VertexId id)
{
  return map + "/" + std::to_string(id);
}

cv::Scalar bgr(const Eigen::Vector3d& rgb)
{
  return cv::Scalar(255.0 * rgb.z(), 255.0 * rgb.y(), 255.0 * rgb.x());
}
}  // namespace

void writeGraphMl(const std::vector<VertexPlacement>& placements,
                  const std::map<std::string, std::vector<AppearanceEdge>>& edges,
                  const std::string& path)
{
  std::ostringstream out;
  out.precision(10);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\">\n"
         "  <key id=\"appearance_map\" for=\"node\" attr.name=\"appearance_map\" "
         "attr.type=\"string\"/>\n"
         "  <key id=\"vertex\" for=\"node\" attr.name=\"vertex\" attr.type=\"long\"/>\n"
         "  <key id=\"grid_map\" for=\"node\" attr.name=\"grid_map\" attr.type=\"string\"/>\n"
         "  <key id=\"x\" for=\"node\" attr.name=\"x\" attr.type=\"double\"/>\n"
         "  <key id=\"y\" for=\"node\" attr.name=\"y\" attr.type=\"double\"/>\n"
         "  <key id=\"confidence\" for=\"node\" attr.name=\"confidence\" attr.type=\"double\"/>\n"
         "  <key id=\"sigma\" for=\"node\" attr.name=\"sigma\" attr.type=\"double\"/>\n"
         "  <key id=\"weight\" for=\"edge\" attr.name=\"weight\" attr.type=\"double\"/>\n"
         "  <graph id=\"merged\" edgedefault=\"undirected\">\n";
  std::set<std::string> nodes;
  for (const VertexPlacement& p : placements)
  {
    const std::string key = vertexKey(p.appearance_map, p.id);
    nodes.insert(key);
    out << "    <node id=\"" << xmlEscape(key) << "\"><data key=\"appearance_map\">"
        << xmlEscape(p.appearance_map) << "</data><data key=\"vertex\">" << p.id
        << "</data><data key=\"grid_map\">" << xmlEscape(p.grid_map) << "</data>";
    if (p.placed())
      out << "<data key=\"x\">" << p.position.x() << "</data><data key=\"y\">" << p.position.y()
          << "</data>";
    out << "<data key=\"confidence\">" << p.overlap_confidence << "</data><data key=\"sigma\">"
        << p.position_sigma << "</data></node>\n";
  }
  for (const auto& [map, list] : edges)
    for (const AppearanceEdge& e : list)
    {
      const std::string a = vertexKey(map, e.source), b = vertexKey(map, e.target);
      if (!nodes.count(a) || !nodes.count(b)) continue;  // GraphML forbids dangling edges
      out << "    <edge source=\"" << xmlEscape(a) << "\" target=\"" << xmlEscape(b)
          << "\"><data key=\"weight\">" << e.weight << "</data></edge>\n";
    }
  out << "  </graph>\n</graphml>\n";
  writeAtomically(path, out.str());
}

Eigen::Vector3d mapColour(int index)
{
  // Well-separated hues (Tableau 10), so two maps never look alike.
  static const double palette[][3] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17},
                                      {0.84, 0.15, 0.16}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                                      {0.89, 0.47, 0.76}, {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
  const auto& c = palette[static_cast<std::size_t>(std::abs(index)) % 9];
  return {c[0], c[1], c[2]};
}

Eigen::Vector3d outsideColour()
{
  return {0.5, 0.5, 0.5};
}

namespace
{
/// The merged frame's canvas of renderMergedPng: the bounding box of every grid and placed
/// vertex, one metre of margin, and rows below it for the vertices outside every map.
class MergedCanvas
{
 public:
  MergedCanvas(const std::vector<GridImage>& grids, const std::map<std::string, Pose2>& poses,
               const std::vector<VertexPlacement>& placements, const std::string& path,
               double pixels_per_metre)
      : poses_(poses), k_(pixels_per_metre)
  {
    low_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::max());
    high_ = -low_;
    for (const GridImage& g : grids)
      for (double cx : {0.0, g.width * g.resolution})
        for (double cy : {0.0, g.height * g.resolution})
          extend(poseOf(g.name).apply(localFrame(g).apply({cx, cy})));
    for (const VertexPlacement& p : placements)
    {
      if (p.placed())
        extend(poseOf(p.grid_map).apply(p.position));
      else
        ++outside_;
    }
    if (low_.x() > high_.x()) low_ = high_ = Eigen::Vector2d::Zero();
    low_ -= Eigen::Vector2d::Constant(1.0);
    high_ += Eigen::Vector2d::Constant(1.0);
    per_row_ =
        std::max<std::size_t>(1, static_cast<std::size_t>((high_.x() - low_.x()) / kSpacing));
    const double rows_height =
        outside_ ? 1.0 + kSpacing * static_cast<double>((outside_ + per_row_ - 1) / per_row_) : 0.0;
    const int width = static_cast<int>(std::ceil((high_.x() - low_.x()) * k_));
    const int height = static_cast<int>(std::ceil((high_.y() - low_.y() + rows_height) * k_));
    if (static_cast<double>(width) * height > 64e6)
      throw std::runtime_error("image of " + path + " would be too large");
    canvas_ = cv::Mat(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  }

  Pose2 poseOf(const std::string& name) const
  {
    const auto it = poses_.find(name);
    return it == poses_.end() ? Pose2() : it->second;
  }

  cv::Point pixel(const Eigen::Vector2d& p) const
  {
    return cv::Point(static_cast<int>(std::lround((p.x() - low_.x()) * k_)),
                     static_cast<int>(std::lround((high_.y() - p.y()) * k_)));
  }

  void drawGrid(const GridImage& g)
  {
    if (!g.check().empty()) return;
    cv::Mat image;
    cv::cvtColor(trinary(g), image, cv::COLOR_GRAY2BGR);
    // Image pixel (c, r) -> map point -> merged point -> canvas pixel, as one affine map.
    const Pose2 pose = poseOf(g.name);
    const Pose2 local = localFrame(g);
    const Eigen::Vector2d p0 = pose.apply(local.apply({0.0, g.height * g.resolution}));
    const Eigen::Vector2d px =
        pose.apply(local.apply({g.resolution, g.height * g.resolution})) - p0;
    const Eigen::Vector2d py = pose.apply(local.apply({0.0, (g.height - 1) * g.resolution})) - p0;
    cv::Mat affine = (cv::Mat_<double>(2, 3) << px.x() * k_, py.x() * k_, (p0.x() - low_.x()) * k_,
                      -px.y() * k_, -py.y() * k_, (high_.y() - p0.y()) * k_);
    cv::warpAffine(image, canvas_, affine, canvas_.size(), cv::INTER_NEAREST,
                   cv::BORDER_TRANSPARENT);
  }

  void drawLine(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
  {
    cv::line(canvas_, pixel(a), pixel(b), cv::Scalar(160, 160, 160), 1, cv::LINE_AA);
  }

  void drawVertex(const Eigen::Vector2d& at, int radius, const cv::Scalar& colour)
  {
    cv::circle(canvas_, pixel(at), radius, colour, cv::FILLED, cv::LINE_AA);
  }

  /// The next free place in the rows of outside vertices.
  Eigen::Vector2d nextOutsidePlace()
  {
    const std::size_t row = outside_drawn_ / per_row_, col = outside_drawn_ % per_row_;
    ++outside_drawn_;
    return {low_.x() + kSpacing * (static_cast<double>(col) + 0.5),
            low_.y() - 1.0 - kSpacing * static_cast<double>(row)};
  }

  void write(const std::string& path)
  {
    if (outside_)
      cv::putText(canvas_, "outside every grid map: " + std::to_string(outside_),
                  pixel({low_.x() + 0.1, low_.y() - 0.3}), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                  cv::Scalar(80, 80, 80));
    std::vector<std::uint8_t> png;
    if (!cv::imencode(".png", canvas_, png)) throw std::runtime_error(path + ": cannot encode");
    writeAtomically(path, std::string(png.begin(), png.end()));
  }

 private:
  static constexpr double kSpacing = 0.5;  // metres between two outside vertices in their row
  static Pose2 localFrame(const GridImage& g) { return {g.origin.x(), g.origin.y(), g.origin_yaw}; }
  void extend(const Eigen::Vector2d& p)
  {
    low_ = low_.cwiseMin(p);
    high_ = high_.cwiseMax(p);
  }

  const std::map<std::string, Pose2>& poses_;
  const double k_;
  Eigen::Vector2d low_, high_;
  std::size_t outside_ = 0, outside_drawn_ = 0, per_row_ = 1;
  cv::Mat canvas_;
};
}  // namespace

void renderMergedPng(const std::vector<GridImage>& grids, const std::map<std::string, Pose2>& poses,
                     const std::vector<VertexPlacement>& placements,
                     const std::map<std::string, std::vector<AppearanceEdge>>& edges,
                     const std::string& path, double pixels_per_metre)
{
  std::map<std::string, int> colour_index;
  for (const GridImage& g : grids) colour_index.emplace(g.name, 0);
  for (const auto& [name, pose] : poses) colour_index.emplace(name, 0);
  int next = 0;
  for (auto& [name, index] : colour_index) index = next++;

  MergedCanvas canvas(grids, poses, placements, path, pixels_per_metre);
  for (const GridImage& g : grids) canvas.drawGrid(g);
  std::map<std::string, Eigen::Vector2d> drawn;
  for (const VertexPlacement& p : placements)
    if (p.placed())
      drawn[vertexKey(p.appearance_map, p.id)] = canvas.poseOf(p.grid_map).apply(p.position);
  for (const auto& [map, list] : edges)
    for (const AppearanceEdge& e : list)
    {
      const auto a = drawn.find(vertexKey(map, e.source)), b = drawn.find(vertexKey(map, e.target));
      if (a != drawn.end() && b != drawn.end()) canvas.drawLine(a->second, b->second);
    }
  for (const VertexPlacement& p : placements)
  {
    const int radius =
        2 + static_cast<int>(std::lround(3.0 * std::clamp(p.overlap_confidence, 0.0, 1.0)));
    if (!p.placed())
    {
      canvas.drawVertex(canvas.nextOutsidePlace(), radius, bgr(outsideColour()));
      continue;
    }
    const auto it = colour_index.find(p.grid_map);
    const Eigen::Vector3d colour = mapColour(it == colour_index.end() ? 0 : it->second);
    canvas.drawVertex(drawn[vertexKey(p.appearance_map, p.id)], radius, bgr(colour));
  }
  canvas.write(path);
}

}  // namespace wifi_map_merge::merger
