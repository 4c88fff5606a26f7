// The simulated external local planner of a ROS 2 robot (what a CMU-autonomy-stack robot
// does with /way_point): it knows the house's true navigable grid, snaps a waypoint onto
// it, computes the geodesic field toward it and steers along the field with a look-ahead,
// within speed limits. It only computes twists; the episode moves the robot.
#pragma once

#include <Eigen/Core>

#include "intentnav/planning/geodesic_field.h"
#include "intentnav/sim/episodes/agent.h"
#include "intentnav/sim/episodes/world_grid.h"

namespace intentnav::sim::dds_robots {

struct LocalPlannerOptions {
  double max_speed = 0.5;         // m/s
  double max_turn_rate = 1.0;     // rad/s
  double heading_gain = 2.0;      // 1/s
  double turn_in_place = 0.7;     // rad of heading error above which it only turns
  double lookahead = 0.6;         // m along the field
  double arrive_distance = 0.05;  // m from the (snapped) waypoint: stop
  // Turn in place at max_turn_rate / 2 while no waypoint has arrived (a look-around).
  bool spin_without_waypoint = true;
  double snap_radius = 1.0;  // m: a waypoint off the navigable grid moves to the nearest cell
};

struct PlannerTwist {
  double vx = 0.0, wz = 0.0;  // m/s forward, rad/s
};

class LocalPlanner {
 public:
  // Plans on its own copy of `grid`.
  LocalPlanner(const WorldGrid& grid, const LocalPlannerOptions& options);
  LocalPlanner(const LocalPlanner&) = delete;
  LocalPlanner& operator=(const LocalPlanner&) = delete;

  // New waypoint: snap it onto the navigable grid and compute the field toward it.
  // False when it cannot be reached (no navigable cell within snap_radius, no field).
  bool SetWaypoint(const Eigen::Vector2d& waypoint);
  // The target was reached (or the host gave up): hold still from now on.
  void ClearWaypoint() { has_goal_ = false; }
  bool has_waypoint() const { return has_goal_; }

  // Twist toward the goal from `position`, `yaw`: follow the field downhill up to the
  // look-ahead, keep the farthest point in straight-line sight, steer at it.
  PlannerTwist Command(const Eigen::Vector2d& position, double yaw) const;

  // The body was stopped moving from `position` along `yaw` (its bumper): the cells just
  // ahead become obstacles of this planner's grid and the field toward the waypoint is
  // recomputed, so it steers around what it could not see in the map.
  void Blocked(const Eigen::Vector2d& position, double yaw);

 private:
  WorldGrid grid_;
  Agent agent_;  // for straight-line sight checks on grid_ only
  Eigen::Vector2d waypoint_ = Eigen::Vector2d::Zero();  // as received
  LocalPlannerOptions o_;
  bool has_goal_ = false, had_goal_ = false;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();
  planning::GeodesicField field_{planning::NoCornerCutting()};
};

}  // namespace intentnav::sim::dds_robots
