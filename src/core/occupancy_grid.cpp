#include "wifi_map_merge/core/occupancy_grid.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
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

// PGM by hand: OpenCV's imgcodecs would bring GDAL, GDCM, OpenEXR and about 120 more shared
// libraries into every process of the engine, whose start-up then costs more CPU than a
// paper-sized merge; netpbm's library ends the process on a malformed file. PGM is a short
// text header and the grey levels, and map_server's map_saver writes nothing else.

/// The next header token of a PGM, skipping whitespace and '#' comments to the end of line.
std::string pgmToken(std::istream& in, const std::string& path)
{
  std::string token;
  for (int c = in.get(); c != EOF; c = in.get())
  {
    if (c == '#' && token.empty())
    {
      std::string comment;
      std::getline(in, comment);
      continue;
    }
    if (std::isspace(c))
    {
      if (token.empty()) continue;
      return token;  // the one whitespace after the last header token is consumed here
    }
    token.push_back(static_cast<char>(c));
  }
  if (!token.empty()) return token;  // a plain PGM's last value may end the file
  throw std::runtime_error(path + ": the PGM file ends early");
}

int pgmNumber(std::istream& in, const std::string& path, const char* what, int low, int high)
{
  const std::string token = pgmToken(in, path);
  std::size_t used = 0;
  int value = 0;
  try
  {
    value = std::stoi(token, &used);
  }
  catch (const std::exception&)
  {
    used = 0;
  }
  if (used != token.size() || value < low || value > high)
    throw std::runtime_error(path + ": PGM " + what + " '" + token + "' is not in " +
                             std::to_string(low) + ".." + std::to_string(high));
  return value;
}

/// A grey image (P5 binary or P2 plain, 8 or 16 bits), rows top first, scaled to 0..255.
std::vector<std::uint8_t> readPgm(const std::string& path, int& width, int& height)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the image");
  const std::string magic = pgmToken(in, path);
  if (magic != "P5" && magic != "P2")
    throw std::runtime_error(path + ": not a PGM image (starts with '" + magic.substr(0, 8) +
                             "'); only PGM maps are read, as map_server's map_saver writes them");
  width = pgmNumber(in, path, "width", 1, 1 << 16);
  height = pgmNumber(in, path, "height", 1, 1 << 16);
  const int maxval = pgmNumber(in, path, "maxval", 1, 65535);
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(width) * height);
  const auto scaled = [&](int value)
  {
    if (value > maxval) throw std::runtime_error(path + ": a PGM value exceeds maxval");
    return static_cast<std::uint8_t>(std::lround(255.0 * value / maxval));
  };
  for (std::uint8_t& pixel : grey)
  {
    int value = 0;
    if (magic == "P2")
      value = pgmNumber(in, path, "value", 0, maxval);  // throws at the end of the file
    else
    {
      value = in.get();
      if (maxval > 255) value = value * 256 + in.get();  // big-endian
      if (!in) throw std::runtime_error(path + ": the PGM data end early");
    }
    pixel = scaled(value);
  }
  return grey;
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
  const std::vector<std::uint8_t> image = mapServerImage(grid);
  const std::string header =
      "P5\n" + std::to_string(grid.width) + " " + std::to_string(grid.height) + "\n255\n";
  writeAtomically(directory + "/" + stem + ".pgm",
                  header + std::string(image.begin(), image.end()));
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
  OccupancyGrid grid;
  const std::vector<std::uint8_t> image = readPgm(image_path.string(), grid.width, grid.height);
  grid.name = name;
  grid.resolution = yamlNumber(keys, "resolution", yaml_path, 0.0, true);
  const Eigen::Vector3d origin = yamlOrigin(keys, yaml_path);
  grid.origin = origin.head<2>();
  grid.origin_yaw = origin.z();
  const bool negate = yamlNumber(keys, "negate", yaml_path, 0.0, false) != 0.0;
  const double occupied = yamlNumber(keys, "occupied_thresh", yaml_path, kOccupiedThresh, false);
  const double free = yamlNumber(keys, "free_thresh", yaml_path, kFreeThresh, false);
  grid.cells.resize(static_cast<std::size_t>(grid.width) * grid.height);
  for (int row = 0; row < grid.height; ++row)
    for (int col = 0; col < grid.width; ++col)
    {
      const double pixel =
          image[static_cast<std::size_t>(grid.height - 1 - row) * grid.width + col];
      const double p = negate ? pixel / 255.0 : (255.0 - pixel) / 255.0;
      grid.cells[static_cast<std::size_t>(row) * grid.width + col] =
          p > occupied ? 100 : (p < free ? 0 : -1);
    }
  const std::string why = grid.check();
  if (!why.empty()) throw std::runtime_error(yaml_path + ": " + why);
  return grid;
}

}  // namespace wifi_map_merge
