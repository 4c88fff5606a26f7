// Follows a planned path: picks a look-ahead point on the path and turns it into Habitat
// discrete actions (turn while the heading error exceeds half a turn step, else forward) or
// velocity commands (pure pursuit with limits). Reports "stuck" when the agent has not moved
// for a number of steps, so the caller replans.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "intentnav/core/status.h"

namespace intentnav::planning {

enum class DiscreteAction { kStop = 0, kMoveForward = 1, kTurnLeft = 2, kTurnRight = 3 };

struct FollowerOptions {
  double lookahead = 0.5;                 // m along the path
  double turn_angle = 30.0 * M_PI / 180;  // rad, the discrete turn step
  double goal_tolerance = 0.25;           // m: path end reached
  double max_speed = 0.5;                 // m/s (velocity mode)
  double max_turn_rate = 1.0;             // rad/s
  double heading_gain = 1.5;              // 1/s
  int stuck_steps = 8;                    // updates without progress -> stuck
  double stuck_distance = 0.05;           // m of progress that counts
};

struct VelocityCommand {
  double vx = 0.0, vy = 0.0, wz = 0.0;
};

class PathFollower {
 public:
  explicit PathFollower(const FollowerOptions& options = {}) : options_(options) {}

  // World points (m), first near the agent. Resets progress tracking.
  Status SetPath(const std::vector<Eigen::Vector2d>& path);

  Status NextAction(const Eigen::Vector2d& position, double yaw, DiscreteAction* action);
  Status NextVelocity(const Eigen::Vector2d& position, double yaw, VelocityCommand* command);

  bool reached() const { return reached_; }
  bool stuck() const { return stuck_; }

 private:
  Status Advance(const Eigen::Vector2d& position, double yaw, double* heading_error);

  FollowerOptions options_;
  std::vector<Eigen::Vector2d> path_;
  std::size_t progress_ = 0;  // index of the path point nearest the agent so far
  bool reached_ = false, stuck_ = false;
  Eigen::Vector2d last_position_ = Eigen::Vector2d::Constant(1e300);
  int still_ = 0;
};

}  // namespace intentnav::planning
