#include "intentnav/sim/closed_loop/episode_outcome.h"

namespace intentnav::sim {
namespace {

std::string ExhaustionReason(const runtime::SearchDiagnostics& d) {
  if (d.frontiers == 0) return d.behind_bump_marks > 0 ? "behind_bump_marks" : "no_frontier";
  if (!d.agent_on_planner_mask) return "agent_blocked";
  if (d.given_up > 0 && d.unreachable > 0) return "given_up_and_unreachable";
  if (d.given_up > 0) return "given_up";
  return "unreachable";
}

}  // namespace

const char* EpisodeEndName(EpisodeEnd end) {
  switch (end) {
    case EpisodeEnd::kSuccess:
      return "success";
    case EpisodeEnd::kStopNearTarget:
      return "stop_near_target";
    case EpisodeEnd::kStopFalseTarget:
      return "stop_false_target";
    case EpisodeEnd::kFollowerStop:
      return "follower_stop";
    case EpisodeEnd::kExhausted:
      return "exhausted";
    case EpisodeEnd::kOutOfActions:
      return "out_of_actions";
    case EpisodeEnd::kNavigatorError:
      return "navigator_error";
  }
  return "unknown";
}

EpisodeOutcome ClassifyEpisodeEnd(const EpisodeEndFacts& f) {
  EpisodeOutcome o;
  o.search = f.search;
  // Success first: whatever ended the episode, the metrics count it.
  if (f.success) {
    o.end = EpisodeEnd::kSuccess;
  } else if (f.navigator_error) {
    o.end = EpisodeEnd::kNavigatorError;
  } else if (f.budget_spent) {
    o.end = EpisodeEnd::kOutOfActions;
    switch (f.final_state) {
      case runtime::NavState::kSweeping:
        o.detail = "sweeping";
        break;
      case runtime::NavState::kNavigating:
        o.detail = f.following_target ? "to_target" : "to_frontier";
        break;
      default:
        o.detail = "deciding";
        break;
    }
  } else if (f.final_state == runtime::NavState::kExhausted) {
    o.end = EpisodeEnd::kExhausted;
    o.detail = ExhaustionReason(f.search);
  } else if (f.final_state == runtime::NavState::kStop) {
    o.end = f.final_view_point_distance <= kNearTargetDistance ? EpisodeEnd::kStopNearTarget
                                                               : EpisodeEnd::kStopFalseTarget;
  } else {
    o.end = EpisodeEnd::kFollowerStop;
  }
  return o;
}

void AddToFailureTable(const std::string& goal, const EpisodeOutcome& o, FailureTable* t) {
  const int i = static_cast<int>(o.end);
  ++t->episodes;
  ++t->ends[i];
  if (!o.detail.empty()) ++t->details[std::string(EpisodeEndName(o.end)) + "/" + o.detail];
  FailureTable::Goal& g = t->goals[goal];
  ++g.episodes;
  ++g.ends[i];
}

}  // namespace intentnav::sim
