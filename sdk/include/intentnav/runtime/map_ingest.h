// MapIngest: what the Navigator makes of its sensor streams. It validates and timestamps each
// frame (finite, not backwards, no far-future jump per stream), looks its pose up in the pose
// history, feeds the BEV map's depth and LiDAR integrators, keeps the latest RGB frame (the
// birth frame of new frontiers' visual memories) and the latest depth frame (to localise
// target detections), and records the agent's trajectory. Every method leaves the state as it
// was when it returns an error (a stream's jump guard excepted: it remembers a refused stamp,
// see StampJumpGuard). Called with the navigator's state lock held.
#pragma once

#include <deque>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "intentnav/core/status.h"
#include "intentnav/map/bev_map.h"
#include "intentnav/runtime/latency_stats.h"
#include "intentnav/runtime/navigator_options.h"
#include "intentnav/runtime/panorama_reprojection.h"
#include "intentnav/runtime/pose_history.h"
#include "intentnav/runtime/sensor_frames.h"
#include "intentnav/target/target_verifier.h"

namespace intentnav::runtime {

// Cell indices are int32; positions farther than this (m) from the origin are refused, which
// keeps every window computation far from overflow.
inline constexpr double kMaxAbsPosition = 1e6;

class MapIngest {
 public:
  explicit MapIngest(const NavigatorOptions& options);

  // Forgets the map, poses, frames and trajectory (a new episode in a new place).
  void Reset();

  Status PushPose(double stamp, const Pose3& body_pose);
  Status PushDepth(const DepthFrame& frame, map::DepthIntegrationStats* stats,
                   LatencyStats* latency);
  Status PushLidar(const LidarFrame& frame, map::LidarIntegrationStats* stats,
                   LatencyStats* latency);
  // The frame's own checks (size, encoding, stride, intrinsics), which need no state.
  static Status CheckRgb(const RgbFrame& frame);
  // After CheckRgb: converted (or reprojected from a panorama) into a buffer of its own.
  Status PushRgb(const RgbFrame& frame);
  // Detections of the frame at `stamp`, localised with the depth frame nearest in time
  // (within selection.detection_sync) or, on LiDAR-only robots, by ray casting the box's
  // bearing in the map, and given to `verifier`. `has_goal`: detections need a goal
  // (kNotReady). Call DetectionsAccepted(stamp) once the caller has handled `event`.
  Status LocateDetections(double stamp, bool has_goal,
                          const std::vector<target::Detection>& detections,
                          const target::ReachableFn& reachable, target::TargetVerifier* verifier,
                          target::TargetEvent* event);
  void DetectionsAccepted(double stamp) {
    has_detections_ = true;
    last_detection_stamp_ = stamp;
  }

  map::BevMap& map() { return map_; }
  const map::BevMap& map() const { return map_; }
  Eigen::Vector2d agent() const { return map_.agent_pose().translation().head<2>(); }
  double agent_yaw() const;
  const std::deque<Eigen::Vector2d>& trajectory() const { return trajectory_; }
  // The latest RGB frame (RGB order; empty before the first) and its stamp.
  bool has_rgb() const { return has_rgb_; }
  const cv::Mat& rgb() const { return rgb_; }
  double rgb_stamp() const { return last_rgb_stamp_; }
  // Pose history, trajectory, kept depth and RGB frames (the map is counted by the caller).
  std::size_t frame_bytes() const;

 private:
  void RecordTrajectory(const Eigen::Vector2d& p);
  void KeepDepth(const DepthFrame& frame, const Pose3& camera);

  const NavigatorOptions& options_;
  PoseHistory poses_;
  map::BevMap map_;
  map::DepthIntegrator depth_;
  map::LidarIntegrator lidar_;
  Pose3 camera_mount_;  // body <- optical
  Pose3 lidar_mount_;   // body <- LiDAR
  bool has_depth_ = false, has_lidar_ = false, has_rgb_ = false, has_detections_ = false;
  double last_depth_stamp_ = 0.0, last_lidar_stamp_ = 0.0, last_rgb_stamp_ = 0.0;
  double last_detection_stamp_ = 0.0;
  // Far-future stamps of each stream (pose_history.max_time_jump).
  StampJumpGuard depth_jump_, lidar_jump_, rgb_jump_, detection_jump_;
  // Latest RGB (RGB order), its intrinsics, and the reprojection of panoramas.
  cv::Mat rgb_;
  map::PinholeIntrinsics rgb_k_;
  PanoramaReprojector panorama_;
  int32_t panorama_w_ = 0, panorama_h_ = 0;
  // The depth frame kept for localising detections (metres, 0 where invalid).
  std::vector<float> depth_m_;
  int32_t depth_w_ = 0, depth_h_ = 0;
  map::PinholeIntrinsics depth_k_;
  Pose3 depth_camera_ = Pose3::Identity();
  std::deque<Eigen::Vector2d> trajectory_;
};

}  // namespace intentnav::runtime
