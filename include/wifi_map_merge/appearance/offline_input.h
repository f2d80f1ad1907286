// Inputs of `wmm appearance`: a folder of stamped images and a WiFi log CSV
// (`stamp,bssid,rssi`, one row per access point heard). Bad input raises
// wifi_map_merge::InputError naming the file, the line and the reason. No ROS here.
#pragma once

#include <string>
#include <vector>

#include "wifi_map_merge/appearance/graph_builder.h"
#include "wifi_map_merge/appearance/wifi_assigner.h"

namespace wifi_map_merge
{
namespace appearance
{
struct StampedImageFile
{
  double stamp = 0.0;
  std::string path;
};

/// The images of `directory`, by increasing stamp: from `stamps.csv` (`file,stamp`) when it
/// exists, otherwise from names `<stamp>.png|jpg|jpeg`. Two images with one stamp are refused.
std::vector<StampedImageFile> listStampedImages(const std::string& directory);

/// Scans of a `stamp,bssid,rssi` file: consecutive rows of one stamp form one scan; a row
/// `stamp,,` is a scan that heard nothing. Stamps must not decrease.
std::vector<WifiScanSample> readWifiScanCsv(const std::string& path);

/// Feeds images (read with cv::imread) and scans to `builder` in time order (a scan before an
/// image of the same stamp), then finishes it. An unreadable image raises InputError.
void buildFromFiles(const std::vector<StampedImageFile>& images,
                    const std::vector<WifiScanSample>& scans, AppearanceGraphBuilder& builder);

}  // namespace appearance
}  // namespace wifi_map_merge
