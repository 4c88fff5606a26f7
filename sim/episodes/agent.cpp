#include "intentnav/sim/episodes/agent.h"

#include <algorithm>
#include <cmath>

#include "intentnav/core/pose.h"

namespace intentnav::sim {

MotionProfile WheeledMecanumProfile() {
  return MotionProfile{"wheeled_mecanum", 0.8, 0.8, 1.5, 50.0, true};
}
MotionProfile QuadrupedGo2Profile() {
  return MotionProfile{"quadruped_go2", 1.0, 0.5, 1.5, 50.0, true};
}
MotionProfile HumanoidG1Profile() {
  return MotionProfile{"humanoid_g1", 0.6, 0.3, 1.0, 50.0, true};
}

Agent::Agent(const WorldGrid* grid, DiscreteActionSpace actions) : grid_(grid), actions_(actions) {}

bool Agent::SegmentFree(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  const double step = 0.5 * grid_->navigable.resolution;
  const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm() / step)));
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = from + (to - from) * (static_cast<double>(i) / n);
    if (!grid_->Navigable(p.x(), p.y())) return false;
  }
  return true;
}

Status Agent::Step(Action action, AgentState* s, bool* collided) const {
  if (s == nullptr) return Status(StatusCode::kNullArgument, "agent state is NULL");
  if (!s->position.allFinite() || !std::isfinite(s->yaw)) {
    return Status(StatusCode::kNonFinite, "agent state is not finite");
  }
  if (collided) *collided = false;
  switch (action) {
    case Action::kStop:
      return Status::Ok();
    case Action::kTurnLeft:
      s->yaw = WrapAngle(s->yaw + actions_.turn_angle);
      return Status::Ok();
    case Action::kTurnRight:
      s->yaw = WrapAngle(s->yaw - actions_.turn_angle);
      return Status::Ok();
    case Action::kMoveForward: {
      const Eigen::Vector2d to =
          s->position + actions_.forward_step * Eigen::Vector2d(std::cos(s->yaw), std::sin(s->yaw));
      if (SegmentFree(s->position, to)) {
        s->position = to;
      } else if (collided) {
        *collided = true;
      }
      return Status::Ok();
    }
    default:
      return Status(StatusCode::kInvalidArgument,
                    "action is not STOP, MOVE_FORWARD, TURN_LEFT or TURN_RIGHT");
  }
}

Status Agent::StepVelocity(const MotionProfile& p, double vx, double vy, double wz, double duration,
                           AgentState* s, bool* collided) const {
  if (s == nullptr) return Status(StatusCode::kNullArgument, "agent state is NULL");
  if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(wz) || !std::isfinite(duration)) {
    return Status(StatusCode::kNonFinite, "velocity command is not finite");
  }
  if (duration < 0.0 || duration > 60.0) {
    return Status(StatusCode::kInvalidArgument, "duration must be in [0, 60] s");
  }
  if (!(p.rate_hz > 0.0))
    return Status(StatusCode::kInvalidArgument, "profile rate must be positive");
  if (collided) *collided = false;
  vx = std::clamp(vx, p.reverse ? -p.max_vx : 0.0, p.max_vx);
  vy = std::clamp(vy, -p.max_vy, p.max_vy);
  wz = std::clamp(wz, -p.max_wz, p.max_wz);
  const double dt = 1.0 / p.rate_hz;
  const int steps = static_cast<int>(std::lround(duration * p.rate_hz));
  for (int i = 0; i < steps; ++i) {
    // Midpoint heading for the translation of this sub-step.
    const double mid = s->yaw + 0.5 * wz * dt;
    const Eigen::Vector2d v(vx * std::cos(mid) - vy * std::sin(mid),
                            vx * std::sin(mid) + vy * std::cos(mid));
    const Eigen::Vector2d to = s->position + v * dt;
    // Blocked translation is lost (no sliding along the wall); the round body still turns.
    if (SegmentFree(s->position, to)) {
      s->position = to;
    } else if (collided) {
      *collided = true;
    }
    s->yaw = WrapAngle(s->yaw + wz * dt);
  }
  return Status::Ok();
}

}  // namespace intentnav::sim
