// Turns the Navigator's decisions into motion: plans a path to the followed waypoint on the
// current map (Navigator::PlanPath: inflated A*, FCL footprint check), follows it with the
// PathFollower and replans when the waypoint changes, every `replan_period` commands (the
// map grows) and when the follower reports it is stuck. During the panoramic sweep and
// while the first decision is pending it turns in place; on STOP or when no candidate is
// left it stops.
#pragma once

#include <vector>

#include "intentnav/planning/path_follower.h"
#include "intentnav/runtime/navigator.h"

namespace intentnav::runtime {

struct WaypointFollowerOptions {
  planning::FollowerOptions follower;
  int replan_period = 8;  // commands between replans of an unchanged waypoint
  // A forward command after which the agent moved less than this is a collision: the
  // obstacle is marked on the map (Navigator::MarkCollision) and the path replanned.
  double blocked_distance = 0.05;  // m
  int max_blocked = 6;             // collisions on one waypoint before it is given up
  int max_failed_plans = 3;        // consecutive planning failures before a decision is forced
  double sweep_turn_rate = 0.8;    // rad/s while sweeping (velocity mode)
  // Velocity mode: this many consecutive forward commands (vx above a quarter of the
  // follower's max speed) with less than blocked_distance of motion is a collision, marked
  // like a blocked discrete move (50 commands = 1 s at the usual 50 Hz control rate).
  int velocity_blocked_commands = 50;
};

enum class FollowOutcome : int {
  kMoving = 0,       // a command toward the waypoint
  kTurning = 1,      // sweeping or waiting for a decision
  kStopped = 2,      // STOP (target reached) or nothing left to explore
  kUnreachable = 3,  // no path to the waypoint now: the command is a turn in place
};

class WaypointFollower {
 public:
  WaypointFollower(Navigator* navigator, const WaypointFollowerOptions& options = {});

  // Next discrete action for the agent at (position, yaw) given the latest Update() result.
  Status NextAction(const UpdateResult& update, const Eigen::Vector2d& position, double yaw,
                    planning::DiscreteAction* action, FollowOutcome* outcome = nullptr);
  // Same as body velocities (pure pursuit with limits).
  Status NextVelocity(const UpdateResult& update, const Eigen::Vector2d& position, double yaw,
                      planning::VelocityCommand* command, FollowOutcome* outcome = nullptr);

  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  int replans() const { return replans_; }
  int stuck_events() const { return stuck_events_; }
  int collisions() const { return collisions_; }
  // True when the navigator should be asked for a new decision (the waypoint stayed
  // unreachable max_failed_plans times); cleared by the next new decision.
  bool wants_new_decision() const { return failed_plans_ >= options_.max_failed_plans; }
  void Reset();

 private:
  Status Prepare(const UpdateResult& update, const Eigen::Vector2d& position, double yaw,
                 FollowOutcome* outcome);

  Navigator* navigator_;
  WaypointFollowerOptions options_;
  planning::PathFollower follower_;
  std::vector<Eigen::Vector2d> path_;
  uint64_t decision_ = 0;
  bool has_path_ = false;
  int since_plan_ = 0, replans_ = 0, stuck_events_ = 0, failed_plans_ = 0;
  // Odometry check of the previous command.
  bool last_forward_ = false;
  Eigen::Vector2d last_position_ = Eigen::Vector2d::Zero();
  double last_yaw_ = 0.0;
  int collisions_ = 0, blocked_ = 0;
  // Velocity-mode stall probe: where the current run of forward commands started.
  int forward_commands_ = 0;
  Eigen::Vector2d probe_position_ = Eigen::Vector2d::Zero();
};

}  // namespace intentnav::runtime
