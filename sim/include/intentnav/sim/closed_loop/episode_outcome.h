// How a closed-loop episode ended, as a failure taxonomy: the benchmark classifies every
// episode (results.json, the table after the results, per goal category) so that a change to
// the navigator can be judged by which failures it removes, not only by SR.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "intentnav/runtime/navigator.h"

namespace intentnav::sim {

enum class EpisodeEnd : int {
  kSuccess = 0,
  kStopNearTarget = 1,   // the navigator's STOP at a verified target, 0.1-1.5 m from a view point
  kStopFalseTarget = 2,  // the navigator's STOP more than 1.5 m from every view point
  kFollowerStop = 3,     // the follower ended its path with STOP while the navigator navigated
  kExhausted = 4,        // EXHAUSTED: no reachable candidate left (detail: why)
  kOutOfActions = 5,     // the action budget ran out (detail: what the navigator was doing)
  kNavigatorError = 6,   // a navigator or follower call failed mid-episode
};
constexpr int kEpisodeEndCount = 7;

// "success", "stop_near_target", "stop_false_target", "follower_stop", "exhausted",
// "out_of_actions", "navigator_error".
const char* EpisodeEndName(EpisodeEnd end);

// A STOP within this distance of a view point (and outside the success radius) is "near".
constexpr double kNearTargetDistance = 1.5;  // m

struct EpisodeOutcome {
  EpisodeEnd end = EpisodeEnd::kSuccess;
  // Exhausted: "no_frontier" (the map has none left: everything reachable on it was seen and
  // no target was verified), "behind_bump_marks" (none left, but bump marks cut some off the
  // agent's explored component), "agent_blocked" (the agent's own cell is not traversable),
  // "unreachable" (frontiers left, none reachable on the planner's mask), "given_up" (every
  // frontier left was given up by the follower), "given_up_and_unreachable".
  // Out of actions: "sweeping", "deciding", "to_frontier", "to_target".
  std::string detail;
  runtime::SearchDiagnostics search;  // at the end of the episode
};

// What the closed loop knows when an episode ends.
struct EpisodeEndFacts {
  bool success = false;
  bool navigator_error = false;
  // The loop ran out of actions. Otherwise the last action was a STOP: the navigator's, or
  // the follower's at the end of its path while the navigator was still navigating.
  bool budget_spent = false;
  runtime::NavState final_state = runtime::NavState::kIdle;
  bool following_target = false;           // the followed waypoint is the verified target
  double final_view_point_distance = 0.0;  // m
  runtime::SearchDiagnostics search;
};

EpisodeOutcome ClassifyEpisodeEnd(const EpisodeEndFacts& facts);

// Counts per end (and per "end/detail" for the ends that have one), overall and per goal.
struct FailureTable {
  int32_t episodes = 0;
  std::array<int32_t, kEpisodeEndCount> ends{};
  std::map<std::string, int32_t> details;  // "exhausted/unreachable" -> count
  struct Goal {
    int32_t episodes = 0;
    std::array<int32_t, kEpisodeEndCount> ends{};
  };
  std::map<std::string, Goal> goals;
};

void AddToFailureTable(const std::string& goal, const EpisodeOutcome& outcome, FailureTable* t);

}  // namespace intentnav::sim
