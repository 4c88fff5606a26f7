// The search's state machine: the transition table against the documented diagram
// (decision_loop.h), and the loop's stages on hand-made situations.
#include <map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "intentnav/runtime/decision_loop.h"

namespace intentnav::runtime {
namespace {

using S = SearchState;
using E = SearchEvent;

const std::vector<S> kStates = {S::kIdle,       S::kSweeping, S::kDeciding,
                                S::kNavigating, S::kStopped,  S::kExhausted};
const std::vector<E> kEvents = {E::kGoalWithSweep,    E::kGoal,          E::kReset,
                                E::kSweepTurned,      E::kSweepTimedOut, E::kDecisionApplied,
                                E::kNothingReachable, E::kArrived,       E::kLeftTarget};

TEST(SearchStateMachine, TableIsTheDocumentedDiagram) {
  // Written from the diagram in decision_loop.h; every pair not listed keeps its state.
  std::map<std::pair<S, E>, S> want;
  for (S s : kStates) {
    want[{s, E::kGoalWithSweep}] = S::kSweeping;
    want[{s, E::kGoal}] = S::kDeciding;
    want[{s, E::kReset}] = S::kIdle;
  }
  want[{S::kSweeping, E::kSweepTurned}] = S::kDeciding;
  want[{S::kSweeping, E::kSweepTimedOut}] = S::kDeciding;
  for (S s : {S::kDeciding, S::kNavigating, S::kExhausted, S::kStopped})
    want[{s, E::kDecisionApplied}] = S::kNavigating;
  for (S s : {S::kDeciding, S::kNavigating, S::kStopped, S::kExhausted})
    want[{s, E::kNothingReachable}] = S::kExhausted;
  for (S s : {S::kDeciding, S::kNavigating, S::kExhausted}) want[{s, E::kArrived}] = S::kStopped;
  want[{S::kStopped, E::kLeftTarget}] = S::kNavigating;
  for (S s : kStates) {
    for (E e : kEvents) {
      const auto it = want.find({s, e});
      const std::optional<S> got = NextState(s, e);
      const S after = got ? *got : s;
      const S expected = it == want.end() ? s : it->second;
      EXPECT_EQ(after, expected) << SearchStateName(s) << " + " << SearchEventName(e);
    }
  }
}

NavigatorOptions Options(double sweep_angle) {
  NavigatorOptions o;
  o.selection.sweep_angle = sweep_angle;
  o.selection.sweep_tolerance = 0.1;
  o.selection.sweep_timeout = 30.0;
  return o;
}

TEST(DecisionLoop, SweepEndsWhenTurnedOrTimedOut) {
  DecisionLoop loop(Options(6.0));
  loop.OnGoal(true, 0.0);
  EXPECT_EQ(loop.state(), S::kSweeping);
  ASSERT_TRUE(loop.BeginUpdate(0.0).ok());
  // 5.9 rad (the tolerance) in steps of 0.5 rad; no decision is due while sweeping.
  for (int i = 1; i <= 11; ++i) loop.OnPose(true, WrapAngle(0.5 * i));
  loop.AdvanceSweep(1.0);
  EXPECT_EQ(loop.state(), S::kSweeping);  // 5.5 rad turned
  Trigger t = Trigger::kFirst;
  ASSERT_TRUE(loop.DueTrigger(1.0, Eigen::Vector2d::Zero(), false, &t).ok());
  EXPECT_EQ(t, Trigger::kNone);
  loop.OnPose(true, WrapAngle(0.5 * 12));
  loop.AdvanceSweep(1.0);
  EXPECT_EQ(loop.state(), S::kDeciding);
  // A robot that does not turn: the timeout ends the sweep, counted from its first Update.
  loop.OnGoal(true, 0.0);
  ASSERT_TRUE(loop.BeginUpdate(10.0).ok());
  loop.AdvanceSweep(39.9);
  EXPECT_EQ(loop.state(), S::kSweeping);
  loop.AdvanceSweep(40.0);
  EXPECT_EQ(loop.state(), S::kDeciding);
}

TEST(DecisionLoop, UpdateTimeGoingBackwardsChangesNothing) {
  DecisionLoop loop(Options(0.0));
  loop.OnGoal(true, 0.0);
  ASSERT_TRUE(loop.BeginUpdate(5.0).ok());
  EXPECT_EQ(loop.BeginUpdate(4.0).code(), StatusCode::kTimeBackwards);
  EXPECT_TRUE(loop.BeginUpdate(5.0).ok());
  EXPECT_EQ(loop.BeginUpdate(1e12).code(), StatusCode::kTimeJump);
  EXPECT_EQ(loop.state(), S::kDeciding);
}

TEST(DecisionLoop, ExhaustedOnceThenNavigatingThenStoppedAtTheTarget) {
  DecisionLoop loop(Options(0.0));
  loop.OnGoal(true, 0.0);
  std::vector<WaypointEvent> events;
  ASSERT_TRUE(loop.BeginUpdate(0.0).ok());
  Trigger t = Trigger::kNone;
  ASSERT_TRUE(loop.DueTrigger(0.0, Eigen::Vector2d::Zero(), false, &t).ok());
  EXPECT_EQ(t, Trigger::kFirst);
  // Nothing queued without a waypoint: exhausted, announced once.
  loop.OnDecisionRequested(false, t, 0.0, &events);
  loop.OnDecisionRequested(false, Trigger::kPeriodic, 5.0, &events);
  EXPECT_EQ(loop.state(), S::kExhausted);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, WaypointEventKind::kExhausted);
  // A decision for the target 2 m ahead.
  Waypoint w;
  w.position = {2.0, 0.0};
  w.is_target = true;
  ASSERT_TRUE(loop.ApplyDecision(6.0, w).ok());
  EXPECT_EQ(loop.state(), S::kNavigating);
  events.clear();
  loop.Finish(6.0, {0.0, 0.0}, 7, &events);
  EXPECT_EQ(loop.state(), S::kNavigating);
  EXPECT_TRUE(loop.Arriving({1.9, 0.0}));
  loop.Finish(6.5, {1.9, 0.0}, 7, &events);
  EXPECT_EQ(loop.state(), S::kStopped);
  EXPECT_FALSE(loop.Arriving({1.9, 0.0}));  // once per arrival
  loop.Finish(7.0, {1.9, 0.0}, 7, &events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, WaypointEventKind::kStop);
  EXPECT_EQ(events[0].decision, 7u);
  // Pushed away from the target: navigating again, no decision while at the target.
  ASSERT_TRUE(loop.DueTrigger(7.0, {1.9, 0.0}, false, &t).ok());
  EXPECT_EQ(t, Trigger::kNone);
  loop.Finish(8.0, {1.0, 0.0}, 7, &events);
  EXPECT_EQ(loop.state(), S::kNavigating);
  loop.OnReset();
  EXPECT_EQ(loop.state(), S::kIdle);
  EXPECT_FALSE(loop.waypoint().has_value());
}

TEST(DecisionLoop, RequestsReachTheNextTrigger) {
  DecisionLoop loop(Options(0.0));
  loop.OnGoal(true, 0.0);
  Waypoint w;
  w.position = {5.0, 0.0};
  ASSERT_TRUE(loop.ApplyDecision(0.0, w).ok());
  Trigger t = Trigger::kNone;
  ASSERT_TRUE(loop.DueTrigger(1.0, Eigen::Vector2d::Zero(), false, &t).ok());
  EXPECT_EQ(t, Trigger::kNone);
  loop.RequestDecision(false);
  ASSERT_TRUE(loop.DueTrigger(1.1, Eigen::Vector2d::Zero(), true, &t).ok());
  EXPECT_EQ(t, Trigger::kNone);  // a selection is in flight: wait for it
  ASSERT_TRUE(loop.DueTrigger(1.2, Eigen::Vector2d::Zero(), false, &t).ok());
  EXPECT_EQ(t, Trigger::kRequested);
  std::vector<WaypointEvent> events;
  loop.OnDecisionRequested(true, t, 1.2, &events);
  ASSERT_TRUE(loop.DueTrigger(1.3, Eigen::Vector2d::Zero(), false, &t).ok());
  EXPECT_EQ(t, Trigger::kNone);  // answered
  // A target the robot cannot reach now is held back for a while from the next Update.
  loop.RequestDecision(true);
  EXPECT_FALSE(loop.TargetHeldBack(2.0));
  ASSERT_TRUE(loop.BeginUpdate(2.0).ok());
  EXPECT_TRUE(loop.TargetHeldBack(2.0));
  EXPECT_TRUE(loop.TargetHeldBack(11.9));
  EXPECT_FALSE(loop.TargetHeldBack(12.0));
  EXPECT_TRUE(events.empty());
}

}  // namespace
}  // namespace intentnav::runtime
