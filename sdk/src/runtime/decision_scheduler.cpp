#include "intentnav/runtime/decision_scheduler.h"

#include <cmath>

namespace intentnav::runtime {

Status DecisionScheduler::Check(double now, const Eigen::Vector2d& agent, bool fresh_target,
                                Trigger* trigger) {
  if (trigger == nullptr) return Status(StatusCode::kNullArgument, "trigger output is NULL");
  if (!std::isfinite(now) || !agent.allFinite())
    return Status(StatusCode::kNonFinite, "time or agent position is not finite");
  if (now < last_check_) return Status(StatusCode::kTimeBackwards, "scheduler time went backwards");
  last_check_ = now;
  *trigger = Trigger::kNone;
  if (!waypoint_) {
    *trigger = Trigger::kFirst;
  } else if (fresh_target && !waypoint_->is_target) {
    *trigger = Trigger::kNewTarget;
  } else if (!waypoint_->is_target &&
             (agent - waypoint_->position).norm() <= options_.reach_distance) {
    *trigger = Trigger::kReachedWaypoint;
  } else if (now - last_decision_ >= options_.period) {
    *trigger = Trigger::kPeriodic;
  }
  return Status::Ok();
}

Status DecisionScheduler::OnDecision(double now, const Waypoint& w) {
  if (!std::isfinite(now) || !w.position.allFinite())
    return Status(StatusCode::kNonFinite, "decision is not finite");
  waypoint_ = w;
  last_decision_ = now;
  return Status::Ok();
}

bool DecisionScheduler::ShouldStop(const Eigen::Vector2d& agent) const {
  return waypoint_ && waypoint_->is_target &&
         (agent - waypoint_->position).norm() <= options_.stop_distance;
}

void DecisionScheduler::Reset() {
  waypoint_.reset();
  last_decision_ = 0.0;
  last_check_ = -1e300;
}

}  // namespace intentnav::runtime
