// Typed options of a Navigator: one struct per module, aggregated here. Defaults are the
// paper's; config/ fills them from YAML and validates them.
#pragma once

#include "intentnav/core/pose.h"
#include "intentnav/frontier/frontier_extractor.h"
#include "intentnav/map/bev_map.h"
#include "intentnav/map/depth_integrator.h"
#include "intentnav/map/lidar_integrator.h"
#include "intentnav/runtime/pose_history.h"

namespace intentnav::runtime {

// Rigid mount of a sensor on the body, as x, y, z (m) and roll, pitch, yaw (rad). For a
// camera this is its body frame (x forward, y left, z up); the optical rotation is added.
struct SensorMount {
  double x = 0.0, y = 0.0, z = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  Pose3 ToPose() const { return PoseFromXyzRpy(x, y, z, roll, pitch, yaw); }
};

enum class MapWindow : int { kLocal = 0, kGlobal = 1 };

struct NavigatorOptions {
  map::BevMapOptions map;
  map::DepthIntegratorOptions depth;
  map::LidarIntegratorOptions lidar;
  frontier::FrontierOptions frontier;
  PoseHistoryOptions pose_history;
  SensorMount camera_mount{0.0, 0.0, 0.88, 0.0, 0.0, 0.0};  // Habitat ObjectNav camera height
  SensorMount lidar_mount{};
  MapWindow frontier_window = MapWindow::kGlobal;  // paper appendix D: global avoids crop flicker
};

}  // namespace intentnav::runtime
