#include <gtest/gtest.h>

#include <cmath>

#include "intentnav/runtime/decision_scheduler.h"

namespace intentnav::runtime {
namespace {

TEST(DecisionScheduler, TriggersOfAppendixCAndD) {
  DecisionScheduler s;
  Trigger t;
  ASSERT_TRUE(s.Check(0.0, {0, 0}, false, &t).ok());
  EXPECT_EQ(t, Trigger::kFirst);
  ASSERT_TRUE(s.OnDecision(0.0, {{3, 0}, false}).ok());
  ASSERT_TRUE(s.Check(1.0, {1, 0}, false, &t).ok());
  EXPECT_EQ(t, Trigger::kNone);
  ASSERT_TRUE(s.Check(2.0, {2.6, 0}, false, &t).ok());  // 0.4 m from the frontier: re-query
  EXPECT_EQ(t, Trigger::kReachedWaypoint);
  EXPECT_FALSE(s.ShouldStop({3, 0}));  // a frontier never stops the robot
  ASSERT_TRUE(s.Check(4.9, {1, 0}, false, &t).ok());
  EXPECT_EQ(t, Trigger::kNone);
  ASSERT_TRUE(s.Check(5.0, {1, 0}, false, &t).ok());  // 5 s since the last decision
  EXPECT_EQ(t, Trigger::kPeriodic);
  ASSERT_TRUE(s.OnDecision(5.0, {{0, 4}, false}).ok());
  ASSERT_TRUE(s.Check(5.5, {1, 0}, true, &t).ok());  // a target was just accepted
  EXPECT_EQ(t, Trigger::kNewTarget);
  ASSERT_TRUE(s.OnDecision(5.5, {{2, 2}, true}).ok());
  ASSERT_TRUE(s.Check(6.0, {1.9, 1.9}, true, &t).ok());  // already following the target
  EXPECT_EQ(t, Trigger::kNone);
  EXPECT_TRUE(s.ShouldStop({2.1, 2.1}));
  EXPECT_FALSE(s.ShouldStop({2.5, 2.0}));
}

TEST(DecisionScheduler, BadInput) {
  DecisionScheduler s;
  Trigger t;
  EXPECT_EQ(s.Check(NAN, {0, 0}, false, &t).code(), StatusCode::kNonFinite);
  ASSERT_TRUE(s.Check(2.0, {0, 0}, false, &t).ok());
  EXPECT_EQ(s.Check(1.0, {0, 0}, false, &t).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(s.Check(3.0, {0, 0}, false, nullptr).code(), StatusCode::kNullArgument);
  EXPECT_EQ(s.OnDecision(3.0, {{NAN, 0}, false}).code(), StatusCode::kNonFinite);
}

}  // namespace
}  // namespace intentnav::runtime
