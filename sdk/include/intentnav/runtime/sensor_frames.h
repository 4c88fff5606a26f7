// The sensor frames a Navigator ingests (world frame, metres, seconds: docs/frames.md).
// Views: the caller's buffers are read during the call and never kept.
#pragma once

#include <cstddef>
#include <cstdint>

#include "intentnav/core/pose.h"
#include "intentnav/map/depth_integrator.h"
#include "intentnav/map/lidar_integrator.h"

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

enum class PixelEncoding : int { kRgb8 = 0, kBgr8 = 1 };

struct RgbFrame {
  double stamp = 0.0;  // s
  const uint8_t* data = nullptr;
  int32_t width = 0, height = 0;
  std::size_t stride_bytes = 0;  // 0: tightly packed
  PixelEncoding encoding = PixelEncoding::kRgb8;
  // An equirectangular panorama, reprojected into options().panorama's pinhole view.
  bool panorama = false;
  // Pinhole intrinsics of a non-panoramic frame, used to ray cast detection bearings on
  // LiDAR-only robots; all zero: centred pinhole with options().camera_hfov.
  map::PinholeIntrinsics intrinsics;
};

}  // namespace intentnav::runtime
