#include "intentnav/planning/path_follower.h"

#include <algorithm>
#include <cmath>

#include "intentnav/core/pose.h"

namespace intentnav::planning {

Status PathFollower::SetPath(const std::vector<Eigen::Vector2d>& path) {
  if (path.empty()) return Status(StatusCode::kInvalidArgument, "path is empty");
  for (const auto& p : path) {
    if (!p.allFinite()) return Status(StatusCode::kNonFinite, "path point is not finite");
  }
  path_ = path;
  progress_ = 0;
  reached_ = stuck_ = false;
  last_position_ = Eigen::Vector2d::Constant(1e300);
  still_ = 0;
  return Status::Ok();
}

Status PathFollower::Advance(const Eigen::Vector2d& position, double yaw, double* heading_error) {
  if (path_.empty()) return Status(StatusCode::kNotReady, "no path to follow");
  if (!position.allFinite() || !std::isfinite(yaw))
    return Status(StatusCode::kNonFinite, "agent pose is not finite");
  // Progress: nearest path point at or after the previous one (never backwards).
  double best = (path_[progress_] - position).norm();
  for (std::size_t i = progress_ + 1; i < path_.size(); ++i) {
    const double d = (path_[i] - position).norm();
    if (d < best) {
      best = d;
      progress_ = i;
    }
  }
  // Stuck: no movement beyond stuck_distance for stuck_steps updates.
  if ((position - last_position_).norm() > options_.stuck_distance) {
    last_position_ = position;
    still_ = 0;
  } else if (++still_ >= options_.stuck_steps) {
    stuck_ = true;
  }
  reached_ = (path_.back() - position).norm() <= options_.goal_tolerance;
  // Look-ahead: first point at least `lookahead` from the agent beyond progress, else the end.
  Eigen::Vector2d target = path_.back();
  for (std::size_t i = progress_; i < path_.size(); ++i) {
    if ((path_[i] - position).norm() >= options_.lookahead) {
      target = path_[i];
      break;
    }
  }
  const Eigen::Vector2d d = target - position;
  *heading_error = d.norm() < 1e-9 ? 0.0 : WrapAngle(std::atan2(d.y(), d.x()) - yaw);
  return Status::Ok();
}

Status PathFollower::NextAction(const Eigen::Vector2d& position, double yaw,
                                DiscreteAction* action) {
  if (action == nullptr) return Status(StatusCode::kNullArgument, "action output is NULL");
  double err = 0.0;
  INTENTNAV_RETURN_IF_ERROR(Advance(position, yaw, &err));
  if (reached_) {
    *action = DiscreteAction::kStop;
  } else if (std::fabs(err) > 0.5 * options_.turn_angle) {
    *action = err > 0 ? DiscreteAction::kTurnLeft : DiscreteAction::kTurnRight;
  } else {
    *action = DiscreteAction::kMoveForward;
  }
  return Status::Ok();
}

Status PathFollower::NextVelocity(const Eigen::Vector2d& position, double yaw,
                                  VelocityCommand* command) {
  if (command == nullptr) return Status(StatusCode::kNullArgument, "command output is NULL");
  double err = 0.0;
  INTENTNAV_RETURN_IF_ERROR(Advance(position, yaw, &err));
  VelocityCommand c;
  if (!reached_) {
    c.wz = std::clamp(options_.heading_gain * err, -options_.max_turn_rate, options_.max_turn_rate);
    // Slow down while turning; no forward motion when facing away.
    c.vx = options_.max_speed * std::max(0.0, std::cos(err));
  }
  *command = c;
  return Status::Ok();
}

}  // namespace intentnav::planning
