// When to ask the selector (paper appendices C and D): at the first update, when the agent is
// within 0.5 m of the followed frontier waypoint (a reached frontier triggers a new decision,
// never a stop), every 5 s, and as soon as a target is freshly accepted. STOP only when the
// followed waypoint is the verified target and the agent has reached it.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "intentnav/core/status.h"

namespace intentnav::runtime {

struct SchedulerOptions {
  double reach_distance = 0.5;  // m: frontier waypoint "reached" -> re-query
  double period = 5.0;          // s between queries otherwise
  double stop_distance = 0.25;  // m: target waypoint reached -> STOP
};

// kRequested: forced by the caller (RequestDecision), e.g. the waypoint proved unreachable.
enum class Trigger { kNone = 0, kFirst, kReachedWaypoint, kPeriodic, kNewTarget, kRequested };

struct Waypoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  bool is_target = false;
};

class DecisionScheduler {
 public:
  explicit DecisionScheduler(const SchedulerOptions& options = {}) : options_(options) {}

  // Whether a decision is due now. `fresh_target`: a target was accepted since the last call.
  Status Check(double now, const Eigen::Vector2d& agent, bool fresh_target, Trigger* trigger);
  // Records the decision taken at `now`.
  Status OnDecision(double now, const Waypoint& waypoint);
  // Moves the followed waypoint (the target's, refined) without counting a decision.
  void MoveWaypoint(const Eigen::Vector2d& position) {
    if (waypoint_) waypoint_->position = position;
  }
  // True once the followed waypoint is the target and the agent is within stop_distance.
  bool ShouldStop(const Eigen::Vector2d& agent) const;

  const std::optional<Waypoint>& waypoint() const { return waypoint_; }
  void Reset();

 private:
  SchedulerOptions options_;
  std::optional<Waypoint> waypoint_;
  double last_decision_ = 0.0;
  double last_check_ = -1e300;
};

}  // namespace intentnav::runtime
