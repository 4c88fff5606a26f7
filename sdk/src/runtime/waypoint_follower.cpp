#include "intentnav/runtime/waypoint_follower.h"

#include <cmath>

namespace intentnav::runtime {

WaypointFollower::WaypointFollower(Navigator* navigator, const WaypointFollowerOptions& options)
    : navigator_(navigator), options_(options), follower_(options.follower) {}

void WaypointFollower::Reset() {
  follower_ = planning::PathFollower(options_.follower);
  path_.clear();
  decision_ = 0;
  has_path_ = false;
  since_plan_ = replans_ = stuck_events_ = failed_plans_ = 0;
  last_forward_ = false;
  collisions_ = blocked_ = 0;
  forward_commands_ = 0;
}

Status WaypointFollower::Prepare(const UpdateResult& u, const Eigen::Vector2d& position, double yaw,
                                 FollowOutcome* outcome) {
  if (navigator_ == nullptr) return Status(StatusCode::kNullArgument, "navigator is NULL");
  if (!position.allFinite()) return Status(StatusCode::kNonFinite, "agent position is not finite");
  // The previous forward command did not move the agent: something the map does not show is
  // in the way (closer than the depth's minimum range, or too low for the camera).
  bool collided = false;
  if (last_forward_ && (position - last_position_).norm() < options_.blocked_distance) {
    INTENTNAV_RETURN_IF_ERROR(navigator_->MarkCollision(last_position_, last_yaw_));
    ++collisions_;
    ++blocked_;
    collided = true;
  }
  last_forward_ = false;
  last_position_ = position;
  last_yaw_ = yaw;
  switch (u.state) {
    case NavState::kSweeping:
    case NavState::kDeciding:
      *outcome = FollowOutcome::kTurning;
      return Status::Ok();
    case NavState::kIdle:
    case NavState::kStop:
    case NavState::kExhausted:
      *outcome = FollowOutcome::kStopped;
      return Status::Ok();
    case NavState::kNavigating:
      break;
  }
  if (!u.has_waypoint) {
    *outcome = FollowOutcome::kTurning;
    return Status::Ok();
  }
  const bool new_waypoint = u.decision != decision_;
  if (new_waypoint) {
    decision_ = u.decision;
    failed_plans_ = 0;
    stuck_events_ = 0;
    blocked_ = 0;
  }
  const bool stuck = has_path_ && follower_.stuck();
  if (stuck) ++stuck_events_;
  if (new_waypoint || !has_path_ || stuck || collided || ++since_plan_ >= options_.replan_period) {
    std::vector<Eigen::Vector2d> path;
    const Status s = navigator_->PlanPath(u.waypoint.position, &path);
    since_plan_ = 0;
    if (!s.ok() || path.size() < 2) {
      ++failed_plans_;
      has_path_ = false;
      *outcome = FollowOutcome::kUnreachable;
      return s.code() == StatusCode::kNotReady || s.ok() ? Status::Ok() : s;
    }
    failed_plans_ = 0;
    path_ = std::move(path);
    INTENTNAV_RETURN_IF_ERROR(follower_.SetPath(path_));
    has_path_ = true;
    ++replans_;
  }
  // Repeatedly stuck on the same waypoint counts as unreachable.
  if (stuck_events_ >= options_.max_failed_plans || blocked_ >= options_.max_blocked)
    failed_plans_ = options_.max_failed_plans;
  *outcome = FollowOutcome::kMoving;
  return Status::Ok();
}

Status WaypointFollower::NextAction(const UpdateResult& u, const Eigen::Vector2d& position,
                                    double yaw, planning::DiscreteAction* action,
                                    FollowOutcome* outcome) {
  if (action == nullptr) return Status(StatusCode::kNullArgument, "action output is NULL");
  if (!std::isfinite(yaw)) return Status(StatusCode::kNonFinite, "agent yaw is not finite");
  FollowOutcome o = FollowOutcome::kMoving;
  INTENTNAV_RETURN_IF_ERROR(Prepare(u, position, yaw, &o));
  planning::DiscreteAction a = planning::DiscreteAction::kTurnLeft;
  if (o == FollowOutcome::kStopped) {
    a = planning::DiscreteAction::kStop;
  } else if (o == FollowOutcome::kMoving) {
    INTENTNAV_RETURN_IF_ERROR(follower_.NextAction(position, yaw, &a));
    if (a == planning::DiscreteAction::kStop && !u.waypoint.is_target) {
      // The path ends short of a frontier (snapped goal): look around and ask again.
      INTENTNAV_RETURN_IF_ERROR(navigator_->RequestDecision(false));
      a = planning::DiscreteAction::kTurnLeft;
      o = FollowOutcome::kTurning;
      has_path_ = false;
    } else if (a == planning::DiscreteAction::kStop) {
      o = FollowOutcome::kStopped;
    }
  }
  *action = a;
  last_forward_ = a == planning::DiscreteAction::kMoveForward;
  if (outcome) *outcome = o;
  return Status::Ok();
}

Status WaypointFollower::NextVelocity(const UpdateResult& u, const Eigen::Vector2d& position,
                                      double yaw, planning::VelocityCommand* command,
                                      FollowOutcome* outcome) {
  if (command == nullptr) return Status(StatusCode::kNullArgument, "command output is NULL");
  if (!std::isfinite(yaw)) return Status(StatusCode::kNonFinite, "agent yaw is not finite");
  FollowOutcome o = FollowOutcome::kMoving;
  INTENTNAV_RETURN_IF_ERROR(Prepare(u, position, yaw, &o));
  planning::VelocityCommand c;
  if (o == FollowOutcome::kTurning || o == FollowOutcome::kUnreachable) {
    c.wz = options_.sweep_turn_rate;
  } else if (o == FollowOutcome::kMoving) {
    INTENTNAV_RETURN_IF_ERROR(follower_.NextVelocity(position, yaw, &c));
    if (follower_.reached()) {
      if (!u.waypoint.is_target) {
        INTENTNAV_RETURN_IF_ERROR(navigator_->RequestDecision(false));
        has_path_ = false;
        o = FollowOutcome::kTurning;
        c.wz = options_.sweep_turn_rate;
      } else {
        o = FollowOutcome::kStopped;
      }
    }
  }
  // A base pushing against something the map does not show keeps getting forward commands
  // and does not move: mark it once per run of commands, replan, and count it toward giving
  // the waypoint up, as a blocked discrete move is.
  if (o == FollowOutcome::kMoving && c.vx > 0.25 * options_.follower.max_speed) {
    if (forward_commands_++ == 0) probe_position_ = position;
    if (forward_commands_ >= options_.velocity_blocked_commands) {
      if ((position - probe_position_).norm() < options_.blocked_distance) {
        INTENTNAV_RETURN_IF_ERROR(navigator_->MarkCollision(position, yaw));
        ++collisions_;
        ++blocked_;
        has_path_ = false;
        if (blocked_ >= options_.max_blocked) failed_plans_ = options_.max_failed_plans;
      }
      forward_commands_ = 0;
    }
  } else {
    forward_commands_ = 0;
  }
  *command = c;
  if (outcome) *outcome = o;
  return Status::Ok();
}

}  // namespace intentnav::runtime
