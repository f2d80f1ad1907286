#include "wifi_map_merge/core/occupancy_grid.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
namespace fs = std::filesystem;

namespace
{
/// The `key: value` lines of a map_server yaml (flat; the origin as "[x, y, yaw]"). A full
/// YAML parser is not needed for map_server's fixed keys, and yaml-cpp is not a dependency.
std::map<std::string, std::string> readYamlKeys(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::map<std::string, std::string> keys;
  std::string line;
  while (std::getline(in, line))
  {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const auto trim = [](std::string text)
    {
      const auto first = text.find_first_not_of(" \t\r\"'");
      const auto last = text.find_last_not_of(" \t\r\"'");
      return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
    };
    keys[trim(line.substr(0, colon))] = trim(line.substr(colon + 1));
  }
  return keys;
}

double yamlNumber(const std::map<std::string, std::string>& keys, const std::string& key,
                  const std::string& path, double fallback, bool required)
{
  const auto it = keys.find(key);
  if (it == keys.end())
  {
    if (required) throw std::runtime_error(path + ": key '" + key + "' is missing");
    return fallback;
  }
  try
  {
    std::size_t used = 0;
    const double value = std::stod(it->second, &used);
    if (used == it->second.size() && std::isfinite(value)) return value;
  }
  catch (const std::exception&)
  {
  }
  throw std::runtime_error(path + ": key '" + key + "' needs a number, got '" + it->second + "'");
}

Eigen::Vector3d yamlOrigin(const std::map<std::string, std::string>& keys, const std::string& path)
{
  const auto it = keys.find("origin");
  if (it == keys.end()) throw std::runtime_error(path + ": key 'origin' is missing");
  std::string text = it->second;
  for (char& c : text)
    if (c == '[' || c == ']' || c == ',') c = ' ';
  std::istringstream in(text);
  Eigen::Vector3d origin;
  if (!(in >> origin.x() >> origin.y() >> origin.z()) || !origin.allFinite())
    throw std::runtime_error(path + ": key 'origin' needs [x, y, yaw], got '" + it->second + "'");
  return origin;
}
}  // namespace

std::uint8_t mapServerPixel(int value)
{
  if (value >= 100.0 * kOccupiedThresh) return 0;
  if (value >= 0 && value <= 100.0 * kFreeThresh) return 254;
  return 205;
}

std::vector<std::uint8_t> mapServerImage(const OccupancyGrid& grid)
{
  std::vector<std::uint8_t> image(static_cast<std::size_t>(grid.width) * grid.height);
  for (int row = 0; row < grid.height; ++row)
    for (int col = 0; col < grid.width; ++col)
      image[static_cast<std::size_t>(grid.height - 1 - row) * grid.width + col] =
          mapServerPixel(grid.at(col, row));
  return image;
}

std::string OccupancyGrid::check() const
{
  if (width <= 0 || height <= 0)
    return "size " + std::to_string(width) + "x" + std::to_string(height) + " is empty";
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    return "resolution " + std::to_string(resolution) + " is not > 0";
  if (cells.size() != static_cast<std::size_t>(width) * height)
    return std::to_string(cells.size()) + " cells for a " + std::to_string(width) + "x" +
           std::to_string(height) + " grid";
  if (!origin.allFinite() || !std::isfinite(origin_yaw)) return "origin is not finite";
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells[i] < -1 || cells[i] > 100)
      return "cell " + std::to_string(i) + " has value " + std::to_string(cells[i]) +
             ", outside -1..100";
  return "";
}

Eigen::Vector2d OccupancyGrid::cellCentre(int col, int row) const
{
  const Eigen::Vector2d local((col + 0.5) * resolution, (row + 0.5) * resolution);
  const double c = std::cos(origin_yaw), s = std::sin(origin_yaw);
  return origin + Eigen::Vector2d(c * local.x() - s * local.y(), s * local.x() + c * local.y());
}

void writeMapServerFiles(const OccupancyGrid& grid, const std::string& directory,
                         const std::string& stem)
{
  const std::string why = grid.check();
  if (!why.empty()) throw std::runtime_error("grid map '" + grid.name + "': " + why);
  std::vector<std::uint8_t> image = mapServerImage(grid), pgm;
  if (!cv::imencode(".pgm", cv::Mat(grid.height, grid.width, CV_8UC1, image.data()), pgm,
                    {cv::IMWRITE_PXM_BINARY, 1}))
    throw std::runtime_error(directory + "/" + stem + ".pgm: cannot encode");
  writeAtomically(directory + "/" + stem + ".pgm", std::string(pgm.begin(), pgm.end()));
  std::ostringstream yaml;
  yaml.precision(10);
  yaml << "image: " << stem << ".pgm\nresolution: " << grid.resolution << "\norigin: ["
       << grid.origin.x() << ", " << grid.origin.y() << ", " << grid.origin_yaw
       << "]\nnegate: 0\noccupied_thresh: " << kOccupiedThresh << "\nfree_thresh: " << kFreeThresh
       << "\n";
  writeAtomically(directory + "/" + stem + ".yaml", yaml.str());
}

OccupancyGrid readMapServerFiles(const std::string& yaml_path, const std::string& name)
{
  const auto keys = readYamlKeys(yaml_path);
  const auto image_key = keys.find("image");
  if (image_key == keys.end() || image_key->second.empty())
    throw std::runtime_error(yaml_path + ": key 'image' is missing");
  fs::path image_path = image_key->second;
  if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;
  const cv::Mat image = cv::imread(image_path.string(), cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw std::runtime_error(image_path.string() + ": cannot read the image");
  OccupancyGrid grid;
  grid.name = name;
  grid.resolution = yamlNumber(keys, "resolution", yaml_path, 0.0, true);
  const Eigen::Vector3d origin = yamlOrigin(keys, yaml_path);
  grid.origin = origin.head<2>();
  grid.origin_yaw = origin.z();
  const bool negate = yamlNumber(keys, "negate", yaml_path, 0.0, false) != 0.0;
  const double occupied = yamlNumber(keys, "occupied_thresh", yaml_path, kOccupiedThresh, false);
  const double free = yamlNumber(keys, "free_thresh", yaml_path, kFreeThresh, false);
  grid.width = image.cols;
  grid.height = image.rows;
  grid.cells.resize(static_cast<std::size_t>(grid.width) * grid.height);
  for (int row = 0; row < grid.height; ++row)
    for (int col = 0; col < grid.width; ++col)
    {
      const double pixel = image.at<std::uint8_t>(grid.height - 1 - row, col);
      const double p = negate ? pixel / 255.0 : (255.0 - pixel) / 255.0;
      grid.cells[static_cast<std::size_t>(row) * grid.width + col] =
          p > occupied ? 100 : (p < free ? 0 : -1);
    }
  const std::string why = grid.check();
  if (!why.empty()) throw std::runtime_error(yaml_path + ": " + why);
  return grid;
}

}  // namespace wifi_map_merge
