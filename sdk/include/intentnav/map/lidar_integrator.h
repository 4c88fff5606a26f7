// LiDAR map update (paper appendix D): near-body and range filtering, the camera-facing
// sector, a robot-relative obstacle band, speckle removal on a voxel grid, then explored
// cells by ray casting that stops at occupied cells so free space never leaks through walls.
#pragma once

#include <cstdint>
#include <vector>

#include "intentnav/core/pose.h"
#include "intentnav/core/status.h"
#include "intentnav/map/bev_map.h"

namespace intentnav::map {

enum class PointFrame : int { kSensor = 0, kWorld = 1 };

struct LidarScanView {
  const float* points = nullptr;  // x, y, z per point (metres)
  std::size_t count = 0;
  std::size_t stride_floats = 3;  // floats from one point to the next (>= 3)
  PointFrame frame = PointFrame::kSensor;
};

struct LidarIntegratorOptions {
  double sector = 79.0 * M_PI / 180.0;  // rad, centred on the camera heading; >= 2 pi keeps all
  double sector_yaw_offset = 0.0;       // rad, camera heading relative to the body heading
  double band_min = -0.4;               // m, obstacle band relative to the body pose z
  double band_max = 1.2;
  double min_range = 0.1;       // m, near-body returns removed
  double max_range = 10.0;      // m, farther returns ignored
  double speckle_voxel = 0.10;  // m
  int32_t speckle_min_points = 2;
};

struct LidarIntegrationStats {
  std::size_t input_points = 0;
  std::size_t kept_points = 0;  // after every filter
  std::size_t obstacle_points = 0;
  std::size_t removed_speckle = 0;
  std::size_t rays = 0;
};

class LidarIntegrator {
 public:
  static constexpr std::size_t kMaxPoints = 4u << 20;

  explicit LidarIntegrator(const LidarIntegratorOptions& options = {});

  // sensor_pose: world <- LiDAR frame (ray origin; transforms kSensor points).
  // agent_pose: world <- body (heading of the sector, reference of the height band).
  Status Integrate(const LidarScanView& scan, const Pose3& sensor_pose, const Pose3& agent_pose,
                   BevMap* map, LidarIntegrationStats* stats = nullptr);

 private:
  struct Point {
    float x, y, z;
    uint8_t obstacle;
  };
  // The stages of Integrate, in order; each works on the buffers below.
  void FilterPoints(const LidarScanView& scan, const Pose3& sensor_pose, const Pose3& agent_pose);
  std::size_t RemoveSpeckle();
  CellRect ReadWindow(const BevMap& map, const Eigen::Vector3f& origin);
  std::size_t MarkObstacles(const CellRect& rect, float inv_res);
  void BinFarthestReturns(const Eigen::Vector3f& origin, const CellRect& rect, float inv_res,
                          int32_t nbins);
  std::size_t CastRays(const CellRect& rect, const CellIndex& origin_cell);

  LidarIntegratorOptions options_;
  std::vector<Point> points_;
  std::vector<uint64_t> voxel_keys_;
  std::vector<uint32_t> voxel_counts_;
  std::vector<uint8_t> window_;
  std::vector<float> bin_range2_;
  std::vector<CellIndex> bin_cell_;
};

}  // namespace intentnav::map
