// The engine's options for the Merger's tests: the defaults with a smaller forest, which the
// overlap decision never reads (it serves placement only).
#pragma once

#include "wifi_map_merge/core/grid_model.h"

namespace wifi_map_merge
{
namespace test
{
inline EngineOptions fastOptions()
{
  EngineOptions options;
  options.forest.trees = 60;
  return options;
}
}  // namespace test
}  // namespace wifi_map_merge
