// Target localisation without metric depth (paper appendix D, LiDAR robots): cast a ray in
// the BEV obstacle map along the bearing of the detection box's centre column, starting at
// the camera's optical centre; the first occupied cell is the target. No hit, no target.
#pragma once

#include "intentnav/core/pose.h"
#include "intentnav/core/status.h"
#include "intentnav/map/bev_map.h"
#include "intentnav/map/depth_image.h"

namespace intentnav::target {

struct LidarLocatorOptions {
  double max_range = 10.0;  // m along the ray
};

// box_centre_u: pixel column of the detection box centre. camera_pose: world <- optical.
// *hit is set and *found true when an occupied cell is met within max_range.
Status LocateByRayCast(const map::BevMap& map, const map::PinholeIntrinsics& k,
                       const Pose3& camera_pose, double box_centre_u,
                       const LidarLocatorOptions& options, Eigen::Vector2d* hit, bool* found);

}  // namespace intentnav::target
