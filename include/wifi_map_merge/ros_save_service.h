// How the package's nodes answer `save_map` (wifi_map_merge/SaveMap): the directory asked for,
// or the node's default; a failure answered (not thrown) and logged with the node's name.
#pragma once

#include <ros/console.h>

#include <exception>
#include <string>

#include "wifi_map_merge/SaveMap.h"

namespace wifi_map_merge
{
/// Calls save(directory) and fills `response`; always returns true (the call was served).
template <typename Save>
bool answerSaveMap(const std::string& node, const SaveMap::Request& request,
                   const std::string& default_directory, SaveMap::Response& response, Save&& save)
{
  const std::string directory = request.directory.empty() ? default_directory : request.directory;
  try
  {
    save(directory);
    response.success = true;
    response.message = "saved to " + directory;
  }
  catch (const std::exception& error)
  {
    response.success = false;
    response.message = "saving to " + directory + " failed: " + error.what();
    ROS_ERROR_STREAM(node << ": " << response.message);
  }
  return true;
}

}  // namespace wifi_map_merge
