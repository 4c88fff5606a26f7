// The failure taxonomy: each end of an episode is classified by the rules written in
// sim/episode_outcome.h, and the table counts each episode once, overall and per goal.
#include <gtest/gtest.h>

#include <string>

#include "intentnav/sim/benchmark/benchmark_report.h"
#include "intentnav/sim/closed_loop/episode_outcome.h"

namespace intentnav::sim {
namespace {

using runtime::NavState;

EpisodeEndFacts Stopped(NavState state, double view_point_distance) {
  EpisodeEndFacts f;
  f.final_state = state;
  f.final_view_point_distance = view_point_distance;
  return f;
}

TEST(EpisodeOutcome, SuccessWinsWhateverEndedTheEpisode) {
  EpisodeEndFacts f = Stopped(NavState::kExhausted, 0.05);
  f.success = true;
  EXPECT_EQ(ClassifyEpisodeEnd(f).end, EpisodeEnd::kSuccess);
  f.budget_spent = true;
  EXPECT_EQ(ClassifyEpisodeEnd(f).end, EpisodeEnd::kSuccess);
}

TEST(EpisodeOutcome, AStopIsNearUpToOnePointFiveMetresAndFalseBeyond) {
  EXPECT_EQ(ClassifyEpisodeEnd(Stopped(NavState::kStop, 0.11)).end, EpisodeEnd::kStopNearTarget);
  EXPECT_EQ(ClassifyEpisodeEnd(Stopped(NavState::kStop, kNearTargetDistance)).end,
            EpisodeEnd::kStopNearTarget);
  EXPECT_EQ(ClassifyEpisodeEnd(Stopped(NavState::kStop, 1.51)).end, EpisodeEnd::kStopFalseTarget);
  // The follower's own STOP while the navigator is still navigating is its own class.
  EXPECT_EQ(ClassifyEpisodeEnd(Stopped(NavState::kNavigating, 0.3)).end, EpisodeEnd::kFollowerStop);
}

TEST(EpisodeOutcome, ExhaustionNamesWhyNothingWasLeft) {
  const auto reason = [](const runtime::SearchDiagnostics& d) {
    EpisodeEndFacts f = Stopped(NavState::kExhausted, 5.0);
    f.search = d;
    const EpisodeOutcome o = ClassifyEpisodeEnd(f);
    EXPECT_EQ(o.end, EpisodeEnd::kExhausted);
    return o.detail;
  };
  runtime::SearchDiagnostics d;
  EXPECT_EQ(reason(d), "no_frontier");
  d.behind_bump_marks = 2;
  EXPECT_EQ(reason(d), "behind_bump_marks");
  d.frontiers = 3;
  d.agent_on_planner_mask = false;
  EXPECT_EQ(reason(d), "agent_blocked");
  d.agent_on_planner_mask = true;
  d.unreachable = 3;
  EXPECT_EQ(reason(d), "unreachable");
  d.unreachable = 0;
  d.given_up = 3;
  EXPECT_EQ(reason(d), "given_up");
  d.given_up = 1;
  d.unreachable = 2;
  EXPECT_EQ(reason(d), "given_up_and_unreachable");
}

TEST(EpisodeOutcome, OutOfActionsSaysWhatTheNavigatorWasDoing) {
  EpisodeEndFacts f = Stopped(NavState::kNavigating, 3.0);
  f.budget_spent = true;
  EXPECT_EQ(ClassifyEpisodeEnd(f).detail, "to_frontier");
  f.following_target = true;
  EXPECT_EQ(ClassifyEpisodeEnd(f).detail, "to_target");
  f.final_state = NavState::kSweeping;
  EXPECT_EQ(ClassifyEpisodeEnd(f).detail, "sweeping");
  f.final_state = NavState::kDeciding;
  EXPECT_EQ(ClassifyEpisodeEnd(f).detail, "deciding");
  EXPECT_EQ(ClassifyEpisodeEnd(f).end, EpisodeEnd::kOutOfActions);
  f.navigator_error = true;
  EXPECT_EQ(ClassifyEpisodeEnd(f).end, EpisodeEnd::kNavigatorError);
}

TEST(EpisodeOutcome, TheTableCountsEachEpisodeOncePerGoalAndShowsShares) {
  FailureTable t;
  EpisodeOutcome success, exhausted;
  exhausted.end = EpisodeEnd::kExhausted;
  exhausted.detail = "unreachable";
  AddToFailureTable("chair", success, &t);
  AddToFailureTable("chair", exhausted, &t);
  AddToFailureTable("toilet", exhausted, &t);
  AddToFailureTable("toilet", success, &t);
  EXPECT_EQ(t.episodes, 4);
  EXPECT_EQ(t.ends[static_cast<int>(EpisodeEnd::kSuccess)], 2);
  EXPECT_EQ(t.ends[static_cast<int>(EpisodeEnd::kExhausted)], 2);
  EXPECT_EQ(t.details.at("exhausted/unreachable"), 2);
  EXPECT_EQ(t.goals.at("chair").episodes, 2);
  EXPECT_EQ(t.goals.at("toilet").ends[static_cast<int>(EpisodeEnd::kExhausted)], 1);
  const std::string s = FormatFailureTable(t);
  EXPECT_NE(s.find("| exhausted | 2 | 50.0 |"), std::string::npos) << s;
  EXPECT_NE(s.find("unreachable | 2 | 50.0 |"), std::string::npos) << s;
  EXPECT_NE(s.find("| chair | 2 | 50.0 |"), std::string::npos) << s;
}

}  // namespace
}  // namespace intentnav::sim
