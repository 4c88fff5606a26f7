// Navigator::Diagnose on the analytic room-with-corridor scene: each way of running out of
// candidates is counted as what it is (the benchmark's failure table depends on it).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "intentnav/runtime/navigator.h"
#include "support/navigator_rig.h"
#include "support/test_scenes.h"

namespace intentnav::runtime {
namespace {

using testing::FirstCorridorDecision;
using testing::Rig;

// The corridor's first decision, then whatever `before` does to the map, then a request for a
// new decision (blacklisting the followed frontier or not) that finds nothing: EXHAUSTED.
template <typename Before>
SearchDiagnostics DiagnoseAfterExhausting(bool blacklist, Before before) {
  NavigatorOptions o;
  o.selection.recoveries = 0;
  Rig rig(o);
  FirstCorridorDecision(&rig);
  before(rig.nav());
  EXPECT_TRUE(rig.nav().RequestDecision(blacklist).ok());
  rig.Observe(0, 0, 0);
  EXPECT_EQ(rig.Step().state, NavState::kExhausted);
  SearchDiagnostics d;
  EXPECT_TRUE(rig.nav().Diagnose(&d).ok());
  // The marks are still there after the diagnosis.
  std::vector<Eigen::Vector2d> path;
  EXPECT_EQ(rig.nav().PlanPath({4.0, 0.0}, &path).ok(), d.bump_cells == 0);
  return d;
}

TEST(SearchDiagnostics, NotReadyBeforeAPoseAndNullIsRefused) {
  Rig rig;
  SearchDiagnostics d;
  EXPECT_EQ(rig.nav().Diagnose(&d).code(), StatusCode::kNotReady);
  EXPECT_EQ(rig.nav().Diagnose(nullptr).code(), StatusCode::kNullArgument);
}

TEST(SearchDiagnostics, TheCorridorsEndIsOneReachableFrontier) {
  Rig rig;
  const DecisionRecord first = FirstCorridorDecision(&rig);
  ASSERT_EQ(first.candidates.size(), 1u);
  SearchDiagnostics d;
  ASSERT_TRUE(rig.nav().Diagnose(&d).ok());
  EXPECT_EQ(d.frontiers, 1);
  EXPECT_EQ(d.reachable, 1);
  EXPECT_EQ(d.given_up, 0);
  EXPECT_EQ(d.unreachable, 0);
  EXPECT_TRUE(d.agent_on_planner_mask);
  EXPECT_EQ(d.bump_cells, 0);
  EXPECT_FALSE(d.target);
  // Diagnosing changes nothing: the next decision offers the same frontier.
  ASSERT_TRUE(rig.nav().RequestDecision(false).ok());
  rig.Observe(0, 0, 0);
  EXPECT_EQ(rig.Step().state, NavState::kNavigating);
  DecisionRecord next;
  ASSERT_TRUE(rig.nav().LastDecision(&next).ok());
  ASSERT_EQ(next.candidates.size(), 1u);
  EXPECT_LT((next.candidates[0].world - first.candidates[0].world).norm(), 0.3);
}

TEST(SearchDiagnostics, AGivenUpFrontierIsCountedAsGivenUpNotAsMissing) {
  const SearchDiagnostics d = DiagnoseAfterExhausting(true, [](Navigator&) {});
  EXPECT_EQ(d.frontiers, 1);
  EXPECT_EQ(d.given_up, 1);
  EXPECT_EQ(d.reachable, 0);
  EXPECT_EQ(d.unreachable, 0);
}

TEST(SearchDiagnostics, BumpMarksAcrossTheCorridorHideItsFrontier) {
  // Not given up: a plain request for a new decision finds nothing, because the marks cut the
  // corridor off the agent's explored component, so its frontier is not even extracted: it
  // is counted as behind the bump marks.
  const SearchDiagnostics d = DiagnoseAfterExhausting(false, [](Navigator& nav) {
    for (double y = -0.5; y <= 0.5 + 1e-9; y += 0.1) {
      ASSERT_TRUE(nav.MarkCollision({2.8, y}, 0.0).ok());
    }
  });
  EXPECT_EQ(d.frontiers, 0);
  EXPECT_EQ(d.behind_bump_marks, 1);
  EXPECT_EQ(d.given_up, 0);
  EXPECT_EQ(d.reachable, 0);
  EXPECT_GT(d.bump_cells, 0);
  EXPECT_TRUE(d.agent_on_planner_mask);
}

}  // namespace
}  // namespace intentnav::runtime
