// The SDK as a waypoint source for an external planner (the CMU autonomy stack interface),
// as a sim RobotLink over real DDS on one loopback domain:
//  host side (the SDK's integration): the Navigator's waypoint -> Ros2WaypointPublisher
//    (/way_point, geometry_msgs/PointStamped, map frame) when it changes and again every
//    `republish_s`; STOP at the target -> /vlm_target_reached; the SDK's pose from
//    /state_estimation (nav_msgs/Odometry) through Ros2OdometrySubscriber.
//  robot side (a simulated external local planner on a second participant): takes the
//    newest /way_point, drives toward it over the world's true navigable grid (geodesic
//    field from the waypoint, followed downhill with a look-ahead, limited speeds) and
//    publishes /state_estimation every control tick (50 Hz).
#pragma once

#include <cstdint>
#include <memory>

#include "intentnav/dds/domain_options.h"
#include "intentnav/sim/closed_loop/house_world.h"
#include "intentnav/sim/closed_loop/velocity_loop.h"
#include "intentnav/sim/episodes/agent.h"

namespace intentnav::samples {

struct LocalPlannerOptions {
  double max_speed = 0.5;         // m/s
  double max_turn_rate = 1.0;     // rad/s
  double heading_gain = 2.0;      // 1/s
  double turn_in_place = 0.7;     // rad of heading error above which it only turns
  double lookahead = 0.6;         // m along the field
  double arrive_distance = 0.05;  // m from the (snapped) waypoint: stop
  // Turn in place at max_turn_rate / 2 while no waypoint has arrived (a look-around).
  bool spin_without_waypoint = false;
  double snap_radius = 1.0;  // m: a waypoint off the navigable grid moves to the nearest cell
};

struct Ros2WaypointLinkOptions {
  dds::DomainOptions domain;
  double republish_s = 1.0;
  double delivery_wait_s = 0.005;
  double match_timeout_s = 5.0;
  LocalPlannerOptions planner;
};

struct Ros2WaypointLinkStats {  // per episode
  uint64_t waypoints_published = 0;
  uint64_t waypoint_changes = 0;
  uint64_t waypoints_received = 0;  // by the planner
  uint64_t target_reached_published = 0;
  uint64_t target_reached_received = 0;
  uint64_t odometry_published = 0;
  uint64_t odometry_accepted = 0;  // by the SDK side
  uint64_t odometry_rejected = 0;
  uint64_t late_deliveries = 0;
  uint64_t unreachable_waypoints = 0;  // no navigable cell near, or no path
  int blocked_ticks = 0;
};

class Ros2WaypointLink : public sim::RobotLink {
 public:
  static Status Create(const sim::HouseWorld* world, const sim::MotionProfile& profile,
                       const Ros2WaypointLinkOptions& options,
                       std::unique_ptr<Ros2WaypointLink>* out);
  ~Ros2WaypointLink() override;

  Status Begin(const sim::AgentState& start, double now) override;
  Status Control(const runtime::UpdateResult& update, bool fresh, const sim::AgentState& believed,
                 double now) override;
  Status Advance(double now, double dt, sim::BodyVelocity* executed) override;
  bool PoseEstimate(sim::AgentState* pose) const override;
  void Blocked() override;

  Ros2WaypointLinkStats stats() const;

 private:
  struct Impl;
  explicit Ros2WaypointLink(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace intentnav::samples
