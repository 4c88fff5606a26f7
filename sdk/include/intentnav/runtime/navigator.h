// Navigator: the SDK's runtime object. Validates and timestamps sensor input, looks poses
// up in the pose history, and feeds the map integrators; answers map and frontier queries.
// Every public method is thread-safe (one internal mutex) and leaves the state unchanged
// when it returns an error.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/runtime/navigator_options.h"

namespace intentnav::runtime {

struct DepthFrame {
  double stamp = 0.0;  // s
  map::DepthImageView image;
  map::PinholeIntrinsics intrinsics;
  // World <- optical frame when the source knows it (a simulator); otherwise the camera pose
  // is the interpolated body pose composed with the configured camera mount.
  bool has_camera_pose = false;
  Pose3 camera_pose = Pose3::Identity();
};

struct LidarFrame {
  double stamp = 0.0;  // s
  map::LidarScanView scan;
};

class Navigator {
 public:
  static Status Create(const NavigatorOptions& options, std::unique_ptr<Navigator>* out);

  Status PushPose(double stamp, const Pose3& body_pose);
  Status PushDepth(const DepthFrame& frame, map::DepthIntegrationStats* stats = nullptr);
  Status PushLidar(const LidarFrame& frame, map::LidarIntegrationStats* stats = nullptr);

  Status Window(MapWindow window, map::CellRect* rect) const;
  // One layer of a window as 0 / 255, row-major with `stride` bytes per row.
  Status ReadLayer(MapWindow window, map::Layer layer, uint8_t* dst, std::size_t stride) const;
  // Frontiers of the configured window; also kept for FrontierCells-style queries.
  Status ExtractFrontiers(std::vector<frontier::Frontier>* out);

  const NavigatorOptions& options() const { return options_; }
  std::size_t map_memory_bytes() const;
  double resolution() const { return options_.map.resolution; }

 private:
  explicit Navigator(const NavigatorOptions& options);
  map::CellRect WindowLocked(MapWindow window) const;
  Status CheckFrameStamp(double stamp, bool has_last, double last, const char* sensor) const;

  mutable std::mutex mutex_;
  NavigatorOptions options_;
  PoseHistory poses_;
  map::BevMap map_;
  map::DepthIntegrator depth_;
  map::LidarIntegrator lidar_;
  frontier::FrontierExtractor frontiers_;
  Pose3 camera_mount_;  // body <- optical
  Pose3 lidar_mount_;   // body <- LiDAR
  bool has_depth_ = false, has_lidar_ = false;
  double last_depth_stamp_ = 0.0, last_lidar_stamp_ = 0.0;
};

}  // namespace intentnav::runtime
