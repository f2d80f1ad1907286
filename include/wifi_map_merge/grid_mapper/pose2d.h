// The grid mapper's pose is the package's one planar pose (core/pose2.h); MRPT converts at
// the SLAM core's boundary (conversions.h).
#pragma once

#include "wifi_map_merge/core/pose2.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
using ::wifi_map_merge::compose;
using ::wifi_map_merge::interpolate;
using ::wifi_map_merge::inverse;
using ::wifi_map_merge::Pose2D;
using ::wifi_map_merge::relative;
using ::wifi_map_merge::wrapAngle;
}  // namespace grid_mapper
}  // namespace wifi_map_merge
