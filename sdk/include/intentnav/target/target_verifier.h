// Target proposal and verification, paper appendix C (algorithm 3): detections are filtered
// by the goal's aliases and confidence, a 3-frame buffer needs >= 2 positives, the mask's
// depth is back-projected, voxel-downsampled and reduced to its largest component, the
// waypoint is p = 0.7 B + 0.3 A (B: median of the K = min(5, N) points nearest the agent,
// A: component median), rejected when more than 0.5 m below the agent, then moved to a
// reachable point (retreat toward the agent in 0.1 m steps, then 0.1 m radial rings) within
// a category-specific shift. An accepted target is removed after N_miss frames in which it
// should have been seen (inside the frustum, not occluded) but was not detected.
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "intentnav/core/pose.h"
#include "intentnav/core/status.h"
#include "intentnav/map/depth_image.h"
#include "intentnav/target/objectnav_categories.h"

namespace intentnav::target {

struct Detection {
  std::string label;
  double confidence = 0.0;
  int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // box, inclusive-exclusive pixels
  std::vector<uint8_t> mask;  // (x1 - x0) * (y1 - y0) bytes inside the box; empty = whole box
};

struct TargetOptions {
  // Goals a navigator accepts (HM3D's 6 and MP3D's 21 ObjectNav categories); anything else
  // is kUnknownCategory.
  std::vector<std::string> categories = ObjectNavCategoryNames();
  double detection_threshold = 0.3;   // proposals below are ignored
  double acceptance_threshold = 0.4;  // a positive frame needs one matching proposal above
  // Detector labels accepted for a goal category (the goal's own name always is).
  std::map<std::string, std::vector<std::string>> aliases = {
      {"sofa", {"couch"}}, {"plant", {"potted_plant"}}, {"tv_monitor", {"tv"}}};
  int buffer_frames = 3;
  int min_positives = 2;
  double voxel = 0.05;  // m
  int min_component_voxels = 3;
  double max_below_agent = 0.5;  // m
  double step = 0.1;             // m, retreat and ring spacing
  double max_shift = 1.0;        // m
  std::map<std::string, double> category_max_shift = {
      {"toilet", 1.5}, {"plant", 2.0}, {"tv_monitor", 2.0}};
  int n_miss = 5;                 // expected-but-missed frames before removal
  double occlusion_margin = 0.3;  // m: depth this much in front of the target occludes it
  // m: at the target's waypoint, an agent farther than this from the object looks for a
  // navigable point nearer it before it stops (the waypoint was placed on the map as seen from
  // afar, which may not reach the object's surroundings yet). 0: stop at the first waypoint.
  double approach_distance = 0.9;
};

struct TargetHypothesis {
  Eigen::Vector3d object = Eigen::Vector3d::Zero();    // p_tar before the navigable shift
  Eigen::Vector2d waypoint = Eigen::Vector2d::Zero();  // reachable point (m)
  double accepted_at = 0.0;
  int missed = 0;
};

struct TargetFrame {
  double stamp = 0.0;
  const float* depth = nullptr;  // z-depth in metres, width x height, 0 = no return
  int32_t width = 0, height = 0;
  map::PinholeIntrinsics intrinsics;
  Pose3 camera_pose = Pose3::Identity();  // world <- optical
  Pose3 agent_pose = Pose3::Identity();   // world <- body
};

// True when (x, y) is navigable and on the agent's navigation island.
using ReachableFn = std::function<bool(double x, double y)>;

// LiDAR-only localisation (appendix D): the camera geometry of the RGB frame the boxes are in;
// `locate` ray casts the bearing of image column u in the obstacle map and returns the hit.
struct RayCastFrame {
  double stamp = 0.0;
  int32_t width = 0;  // px of the RGB frame
  map::PinholeIntrinsics intrinsics;
  Pose3 camera_pose = Pose3::Identity();  // world <- optical
  Pose3 agent_pose = Pose3::Identity();   // world <- body
};
using RayCastFn = std::function<bool(double u, Eigen::Vector2d* hit)>;

enum class TargetEvent { kNone, kAccepted, kRemoved };

class TargetVerifier {
 public:
  explicit TargetVerifier(const TargetOptions& options = {}) : options_(options) {}

  Status SetGoal(const std::string& category);
  Status Update(const TargetFrame& frame, const std::vector<Detection>& detections,
                const ReachableFn& reachable, TargetEvent* event = nullptr);

  // The same buffer, thresholds and persistence for robots without metric depth: the target
  // is the ray-cast hit of the best box's centre column (no height, so no below-agent test);
  // it should be visible when it projects inside the image and the ray along its bearing is
  // not blocked more than occlusion_margin before it.
  Status UpdateByRayCast(const RayCastFrame& frame, const std::vector<Detection>& detections,
                         const RayCastFn& locate, const ReachableFn& reachable,
                         TargetEvent* event = nullptr);

  const std::optional<TargetHypothesis>& target() const { return target_; }
  void Reset();

  // The held target's waypoint moves to a navigable point nearer the object on the current
  // map (the same retreat-then-rings search, toward `agent`), when one is nearer by more than
  // `step`. True when it moved.
  bool Approach(const Eigen::Vector2d& agent, const ReachableFn& reachable);

  // Exposed for tests: p = 0.7 B + 0.3 A over a point set (the largest component).
  static Eigen::Vector3d WaypointOf(const std::vector<Eigen::Vector3d>& component,
                                    const Eigen::Vector3d& agent);

 private:
  bool Matches(const std::string& label) const;
  bool ExpectedVisible(const TargetFrame& frame, const Eigen::Vector3d& p) const;
  static Status CheckFrame(double stamp, const Pose3& camera, const Pose3& agent,
                           const map::PinholeIntrinsics& intrinsics);
  Status CheckDetections(const std::vector<Detection>& detections) const;
  const Detection* Best(const std::vector<Detection>& detections) const;
  // Buffer push; true when this positive frame completes 2 of 3 and no target is held.
  bool Confirmed(int positive);
  std::optional<Eigen::Vector2d> NavigablePoint(const Eigen::Vector2d& p,
                                                const Eigen::Vector2d& agent,
                                                const ReachableFn& reachable) const;
  Status Localise(const TargetFrame& frame, const Detection& d, const ReachableFn& reachable,
                  std::optional<TargetHypothesis>* out) const;

  TargetOptions options_;
  std::string goal_;
  std::deque<int> buffer_;
  std::optional<TargetHypothesis> target_;
};

}  // namespace intentnav::target
