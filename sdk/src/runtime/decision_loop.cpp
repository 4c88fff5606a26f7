#include "intentnav/runtime/decision_loop.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "intentnav/core/log.h"
#include "intentnav/core/pose.h"

namespace intentnav::runtime {

namespace {

// A target the robot cannot reach now (the follower gave up on it) is held back from the
// candidates this long, so the selector explores, the map grows, and the target is offered
// again; without it the selector re-picks the same unreachable target at every decision.
constexpr double kTargetHoldSeconds = 10.0;

}  // namespace

const char* SearchStateName(SearchState s) {
  switch (s) {
    case SearchState::kIdle:
      return "idle";
    case SearchState::kSweeping:
      return "sweeping";
    case SearchState::kDeciding:
      return "deciding";
    case SearchState::kNavigating:
      return "navigating";
    case SearchState::kStopped:
      return "stopped";
    case SearchState::kExhausted:
      return "exhausted";
  }
  return "unknown";
}

const char* SearchEventName(SearchEvent e) {
  switch (e) {
    case SearchEvent::kGoalWithSweep:
      return "goal set, panoramic sweep first";
    case SearchEvent::kGoal:
      return "goal set";
    case SearchEvent::kReset:
      return "reset";
    case SearchEvent::kSweepTurned:
      return "sweep turned far enough";
    case SearchEvent::kSweepTimedOut:
      return "sweep timed out";
    case SearchEvent::kDecisionApplied:
      return "decision applied";
    case SearchEvent::kNothingReachable:
      return "no reachable candidate";
    case SearchEvent::kArrived:
      return "arrived at the target";
    case SearchEvent::kLeftTarget:
      return "no longer at the target";
  }
  return "unknown";
}

std::optional<SearchState> NextState(SearchState from, SearchEvent event) {
  using S = SearchState;
  using E = SearchEvent;
  switch (event) {
    case E::kGoalWithSweep:
      return S::kSweeping;
    case E::kGoal:
      return S::kDeciding;
    case E::kReset:
      return S::kIdle;
    case E::kSweepTurned:
    case E::kSweepTimedOut:
      if (from == S::kSweeping) return S::kDeciding;
      return std::nullopt;
    case E::kDecisionApplied:
      // During the sweep the decision waits for the sweep's end (none is requested then).
      if (from == S::kIdle || from == S::kSweeping) return std::nullopt;
      return S::kNavigating;
    case E::kNothingReachable:
      if (from == S::kIdle || from == S::kSweeping) return std::nullopt;
      return S::kExhausted;
    case E::kArrived:
      if (from == S::kDeciding || from == S::kNavigating || from == S::kExhausted)
        return S::kStopped;
      return std::nullopt;
    case E::kLeftTarget:
      if (from == S::kStopped) return S::kNavigating;
      return std::nullopt;
  }
  return std::nullopt;
}

DecisionLoop::DecisionLoop(const NavigatorOptions& o)
    : selection_(o.selection),
      max_time_jump_(o.pose_history.max_time_jump),
      scheduler_(o.scheduler) {}

void DecisionLoop::Apply(SearchEvent event) {
  const std::optional<SearchState> next = NextState(state_, event);
  if (!next || *next == state_) return;
  if (LogEnabled(LogLevel::kInfo)) {
    Log(LogLevel::kInfo, std::string("navigator: ") + SearchStateName(state_) + " -> " +
                             SearchStateName(*next) + " (" + SearchEventName(event) + ")");
  }
  state_ = *next;
}

void DecisionLoop::OnGoal(bool has_agent, double yaw) {
  scheduler_.Reset();
  fresh_target_ = force_decision_ = hold_target_requested_ = false;
  target_hold_until_ = -1.0;
  has_update_ = false;
  swept_ = 0.0;
  has_sweep_start_ = false;
  if (has_agent) sweep_last_yaw_ = yaw;
  Apply(selection_.sweep_angle > 0.0 ? SearchEvent::kGoalWithSweep : SearchEvent::kGoal);
}

void DecisionLoop::OnReset() {
  scheduler_.Reset();
  fresh_target_ = force_decision_ = hold_target_requested_ = false;
  target_hold_until_ = -1.0;
  has_update_ = false;
  has_sweep_start_ = false;
  Apply(SearchEvent::kReset);
}

void DecisionLoop::OnPose(bool had_agent, double yaw) {
  if (state_ != SearchState::kSweeping) return;
  // The first pose of an episode (after Reset) has nothing to turn from.
  if (had_agent) swept_ += std::abs(WrapAngle(yaw - sweep_last_yaw_));
  sweep_last_yaw_ = yaw;
}

void DecisionLoop::RequestDecision(bool hold_target) {
  if (hold_target) hold_target_requested_ = true;
  force_decision_ = true;
}

void DecisionLoop::OnTargetRemoved() {
  const std::optional<Waypoint>& w = scheduler_.waypoint();
  if (w && w->is_target) force_decision_ = true;
}

Status DecisionLoop::BeginUpdate(double now) {
  if (has_update_ && now < last_update_) {
    return Status(StatusCode::kTimeBackwards, "update time " + std::to_string(now) +
                                                  " s is before the previous update (" +
                                                  std::to_string(last_update_) + " s)");
  }
  if (has_update_) {
    INTENTNAV_RETURN_IF_ERROR(update_jump_.Check(now, last_update_, max_time_jump_, "update time"));
  }
  update_jump_.Accepted();
  if (state_ == SearchState::kSweeping && !has_sweep_start_) {
    has_sweep_start_ = true;
    sweep_start_ = now;
  }
  has_update_ = true;
  last_update_ = now;
  if (hold_target_requested_) {
    hold_target_requested_ = false;
    target_hold_until_ = now + kTargetHoldSeconds;
    Log(LogLevel::kInfo, "navigator: the target is unreachable now; exploring for " +
                             std::to_string(kTargetHoldSeconds) + " s before offering it again");
  }
  return Status::Ok();
}

Status DecisionLoop::ApplyDecision(double now, const Waypoint& w) {
  INTENTNAV_RETURN_IF_ERROR(scheduler_.OnDecision(now, w));
  Apply(SearchEvent::kDecisionApplied);
  return Status::Ok();
}

void DecisionLoop::AdvanceSweep(double now) {
  if (state_ != SearchState::kSweeping) return;
  if (swept_ >= selection_.sweep_angle - selection_.sweep_tolerance) {
    Apply(SearchEvent::kSweepTurned);
  } else if (selection_.sweep_timeout > 0.0 && now - sweep_start_ >= selection_.sweep_timeout) {
    // A robot that does not turn (stuck, or a base that ignores turn commands) would sweep
    // forever: decide on the map seen so far.
    Apply(SearchEvent::kSweepTimedOut);
    char buf[1100];  // room for any double the format prints
    std::snprintf(buf, sizeof buf,
                  "navigator: panoramic sweep timed out after %.1f s (selection.sweep_timeout) "
                  "with %.2f of %.2f rad turned; deciding on the map so far",
                  now - sweep_start_, swept_, selection_.sweep_angle);
    Log(LogLevel::kWarn, buf);
  }
}

bool DecisionLoop::Arriving(const Eigen::Vector2d& agent) const {
  return state_ != SearchState::kSweeping && state_ != SearchState::kStopped &&
         scheduler_.ShouldStop(agent);
}

Status DecisionLoop::DueTrigger(double now, const Eigen::Vector2d& agent, bool in_flight,
                                Trigger* trigger) {
  *trigger = Trigger::kNone;
  if (state_ == SearchState::kSweeping || in_flight || scheduler_.ShouldStop(agent))
    return Status::Ok();
  INTENTNAV_RETURN_IF_ERROR(scheduler_.Check(now, agent, fresh_target_, trigger));
  if (force_decision_) *trigger = Trigger::kRequested;
  return Status::Ok();
}

bool DecisionLoop::Exhausts(bool queued, Trigger trigger) const {
  return !queued && (!scheduler_.waypoint() || trigger == Trigger::kRequested);
}

void DecisionLoop::OnDecisionRequested(bool queued, Trigger trigger, double now,
                                       std::vector<WaypointEvent>* events) {
  if (queued) {
    fresh_target_ = force_decision_ = false;
    return;
  }
  if (!Exhausts(queued, trigger)) return;
  // A request made while following is answered; without a waypoint it stays.
  if (scheduler_.waypoint()) force_decision_ = false;
  if (state_ != SearchState::kExhausted)
    events->push_back({WaypointEventKind::kExhausted, now, {}, 0});
  Apply(SearchEvent::kNothingReachable);
}

void DecisionLoop::Finish(double now, const Eigen::Vector2d& agent, uint64_t followed,
                          std::vector<WaypointEvent>* events) {
  if (state_ == SearchState::kSweeping || state_ == SearchState::kIdle) return;
  if (scheduler_.ShouldStop(agent)) {
    if (state_ != SearchState::kStopped)
      events->push_back({WaypointEventKind::kStop, now, *scheduler_.waypoint(), followed});
    Apply(SearchEvent::kArrived);
  } else {
    Apply(SearchEvent::kLeftTarget);
  }
}

}  // namespace intentnav::runtime
