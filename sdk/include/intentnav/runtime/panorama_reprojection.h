// Equirectangular panorama -> pinhole view (paper appendix D: the robot's panoramic camera is
// reprojected into the 640 x 480, 79 deg view the policy was trained on). The view looks
// along `yaw_offset` (rad, CCW) from the panorama's forward direction with `pitch` (rad, up
// positive); only rotation enters the remap, the camera-to-body translation belongs to the
// virtual camera's pose. The remap tables are built once per geometry (cv::remap).
#pragma once

#include <opencv2/core.hpp>

#include "intentnav/core/status.h"
#include "intentnav/map/depth_image.h"

namespace intentnav::runtime {

struct PanoramaViewOptions {
  int32_t width = 640;
  int32_t height = 480;
  double hfov = 79.0 * M_PI / 180.0;
  double yaw_offset = 0.0;
  double pitch = 0.0;
};

class PanoramaReprojector {
 public:
  // Panorama convention: column 0 is azimuth +pi (behind, seen from above turning CCW),
  // the centre column is forward (azimuth 0), azimuth grows to the left (CCW); row 0 is
  // elevation +pi/2.
  Status Configure(int32_t panorama_width, int32_t panorama_height,
                   const PanoramaViewOptions& view);
  // panorama: CV_8UC3 of the configured size; out: width x height, same type.
  Status Reproject(const cv::Mat& panorama, cv::Mat* out) const;
  map::PinholeIntrinsics intrinsics() const { return intrinsics_; }

 private:
  cv::Mat map_x_, map_y_;
  int32_t pano_w_ = 0, pano_h_ = 0;
  map::PinholeIntrinsics intrinsics_;
};

}  // namespace intentnav::runtime
