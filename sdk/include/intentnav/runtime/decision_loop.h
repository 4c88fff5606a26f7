// DecisionLoop: the Navigator's search as an explicit state machine. Every state the search can
// be in is a SearchState, every change a SearchEvent, and NextState() below is the whole
// transition table; each transition is logged (info) with its event as the reason.
//
//   idle --goal (sweep)--> sweeping --turned / sweep timed out--> deciding
//   idle --goal (no sweep)--> deciding
//   deciding | navigating | exhausted --decision applied--> navigating
//   deciding | navigating --nothing reachable--> exhausted
//   deciding | navigating | exhausted --arrived at the target--> stopped
//   stopped --left the target--> navigating          (any --reset--> idle, --goal--> as above)
//
// Recovery (forgetting given-up frontiers and bump marks when nothing is reachable) and holding
// an unreachable target back are not states: both happen within one decision request and
// change what the next candidate set holds, not what the robot is doing.
//
// Besides the state the loop keeps what the next decision depends on: the sweep's progress,
// the DecisionScheduler (periodic / reached / new-target triggers), requests waiting for the
// next Update (a forced decision, a freshly accepted target, a target to hold back) and the
// time checks of Update. Called with the navigator's state lock held.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "intentnav/core/status.h"
#include "intentnav/runtime/decision_scheduler.h"
#include "intentnav/runtime/navigator_options.h"
#include "intentnav/runtime/pose_history.h"

namespace intentnav::runtime {

enum class SearchState : int {
  kIdle = 0,        // no goal
  kSweeping = 1,    // the panoramic start: turning in place, no decision yet
  kDeciding = 2,    // waiting for the first decision of the goal
  kNavigating = 3,  // following a waypoint
  kStopped = 4,     // at the verified target's waypoint
  kExhausted = 5,   // no reachable candidate is left
};

enum class SearchEvent : int {
  kGoalWithSweep = 0,     // SetGoal with selection.sweep_angle > 0
  kGoal = 1,              // SetGoal without a sweep
  kReset = 2,             // Reset
  kSweepTurned = 3,       // the sweep turned selection.sweep_angle (within sweep_tolerance)
  kSweepTimedOut = 4,     // selection.sweep_timeout passed first
  kDecisionApplied = 5,   // a selection (or its fallback) gave a waypoint
  kNothingReachable = 6,  // a decision found no reachable candidate
  kArrived = 7,           // within scheduler.stop_distance of the target waypoint
  kLeftTarget = 8,        // no longer there (the waypoint moved, or the robot did)
};

const char* SearchStateName(SearchState state);
const char* SearchEventName(SearchEvent event);

// The transition table: the state after `event` in `from`, or nullopt when the event leaves
// `from` as it is.
std::optional<SearchState> NextState(SearchState from, SearchEvent event);

// Events of one Update, in order, for the waypoint callback (navigator.h).
enum class WaypointEventKind : int {
  kNewWaypoint = 0,
  kTargetAccepted = 1,
  kTargetLost = 2,
  kStop = 3,
  kExhausted = 4
};

struct WaypointEvent {
  WaypointEventKind kind = WaypointEventKind::kNewWaypoint;
  double stamp = 0.0;
  Waypoint waypoint;
  uint64_t decision = 0;
};

class DecisionLoop {
 public:
  explicit DecisionLoop(const NavigatorOptions& options);

  SearchState state() const { return state_; }
  DecisionScheduler& scheduler() { return scheduler_; }
  const DecisionScheduler& scheduler() const { return scheduler_; }
  const std::optional<Waypoint>& waypoint() const { return scheduler_.waypoint(); }

  // --- from the navigator's public methods ---------------------------------------------
  // A new goal: the sweep (when configured) starts from `yaw` (when the agent has a pose).
  void OnGoal(bool has_agent, double yaw);
  void OnReset();
  // A body pose: the sweep counts how far the robot turned (not on the episode's first pose).
  void OnPose(bool had_agent, double yaw);
  // RequestDecision: a decision at the next Update; `hold_target`: the target could not be
  // reached now and is held back for a while (see TargetHeldBack).
  void RequestDecision(bool hold_target);
  // A target was accepted (a decision is due) or the followed one was removed.
  void OnTargetAccepted() { fresh_target_ = true; }
  void OnTargetRemoved();

  // --- the stages of Update, in order --------------------------------------------------
  // Time checks (finite, not backwards, no far jump: kTimeBackwards / kTimeJump, nothing
  // changed), then the sweep's start time and a requested target hold.
  Status BeginUpdate(double now);
  // A selection was applied: `w` is followed from `now`. Fails as the scheduler does.
  Status ApplyDecision(double now, const Waypoint& w);
  // Ends the sweep once it turned far enough or timed out.
  void AdvanceSweep(double now);
  // Whether to try moving the target's waypoint nearer before stopping: at the target's
  // waypoint and not stopped there yet (once per arrival).
  bool Arriving(const Eigen::Vector2d& agent) const;
  // The trigger of a decision due now (kNone: none). Only while deciding, navigating or
  // exhausted, with no selection in flight and not at the target.
  Status DueTrigger(double now, const Eigen::Vector2d& agent, bool in_flight, Trigger* trigger);
  // A decision was requested for `trigger`; `queued`: a candidate set went to the selector.
  // A request that queued nothing exhausts the search when nothing is followed or the
  // follower asked for it (then kExhausted is announced once); otherwise the waypoint stays.
  void OnDecisionRequested(bool queued, Trigger trigger, double now,
                           std::vector<WaypointEvent>* events);
  bool Exhausts(bool queued, Trigger trigger) const;
  // Arrival and departure at the target (kStop is announced on arrival); the waypoint is
  // reported unless the search is exhausted.
  void Finish(double now, const Eigen::Vector2d& agent, uint64_t followed,
              std::vector<WaypointEvent>* events);

  // Whether the target is held back from the candidates at `now` (it is still offered when
  // nothing else is left).
  bool TargetHeldBack(double now) const { return now < target_hold_until_; }
  bool has_update() const { return has_update_; }

 private:
  void Apply(SearchEvent event);

  SelectionOptions selection_;
  double max_time_jump_;
  SearchState state_ = SearchState::kIdle;
  DecisionScheduler scheduler_;
  // The sweep (valid while sweeping): radians turned, the last yaw, and its first Update.
  double swept_ = 0.0, sweep_last_yaw_ = 0.0;
  bool has_sweep_start_ = false;
  double sweep_start_ = 0.0;
  // Requests for the next Update.
  bool force_decision_ = false;         // RequestDecision, or the followed target was lost
  bool fresh_target_ = false;           // a target was accepted since the last decision
  bool hold_target_requested_ = false;  // RequestDecision(true) while following the target
  double target_hold_until_ = -1.0;     // navigator time; the target is offered from then on
  // Update's clock since SetGoal / Reset.
  bool has_update_ = false;
  double last_update_ = 0.0;
  StampJumpGuard update_jump_;
};

}  // namespace intentnav::runtime
