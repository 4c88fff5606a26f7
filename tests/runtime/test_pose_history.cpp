#include <gtest/gtest.h>

#include <cmath>

#include "intentnav/runtime/pose_history.h"

namespace intentnav::runtime {
namespace {

TEST(PoseHistory, InterpolatesPositionAndRotation) {
  PoseHistory h;
  ASSERT_TRUE(h.Push(1.0, PoseFromXyzRpy(0, 0, 0, 0, 0, 0)).ok());
  ASSERT_TRUE(h.Push(2.0, PoseFromXyzRpy(2, -4, 1, 0, 0, M_PI / 2)).ok());
  Pose3 p;
  ASSERT_TRUE(h.Lookup(1.25, &p).ok());
  EXPECT_NEAR(p.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(p.translation().y(), -1.0, 1e-12);
  EXPECT_NEAR(p.translation().z(), 0.25, 1e-12);
  EXPECT_NEAR(YawOf(p), M_PI / 8, 1e-9);  // slerp: a quarter of the way
  ASSERT_TRUE(h.Lookup(2.0, &p).ok());
  EXPECT_NEAR(YawOf(p), M_PI / 2, 1e-9);
  ASSERT_TRUE(h.Lookup(1.0, &p).ok());
  EXPECT_NEAR(p.translation().norm(), 0.0, 1e-12);
}

TEST(PoseHistory, SlerpTakesTheShortWayAcrossPi) {
  PoseHistory h;
  ASSERT_TRUE(h.Push(0.0, PoseFromXyzRpy(0, 0, 0, 0, 0, 170.0 * M_PI / 180)).ok());
  ASSERT_TRUE(h.Push(1.0, PoseFromXyzRpy(0, 0, 0, 0, 0, -170.0 * M_PI / 180)).ok());
  Pose3 p;
  ASSERT_TRUE(h.Lookup(0.5, &p).ok());
  EXPECT_NEAR(std::fabs(YawOf(p)), M_PI, 1e-9);
}

TEST(PoseHistory, RejectsBackwardsNonFiniteAndImproperRotations) {
  PoseHistory h;
  ASSERT_TRUE(h.Push(1.0, Pose3::Identity()).ok());
  EXPECT_EQ(h.Push(1.0, Pose3::Identity()).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(h.Push(0.5, Pose3::Identity()).code(), StatusCode::kTimeBackwards);
  EXPECT_EQ(h.Push(NAN, Pose3::Identity()).code(), StatusCode::kNonFinite);
  Pose3 bad = Pose3::Identity();
  bad.translation().y() = INFINITY;
  EXPECT_EQ(h.Push(2.0, bad).code(), StatusCode::kNonFinite);
  Pose3 scaled = Pose3::Identity();
  scaled.linear() *= 2.0;
  EXPECT_EQ(h.Push(2.0, scaled).code(), StatusCode::kInvalidArgument);
  Pose3 mirrored = Pose3::Identity();
  mirrored.linear()(0, 0) = -1.0;
  EXPECT_EQ(h.Push(2.0, mirrored).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(h.size(), 1u);  // nothing was added by the failures
}

TEST(PoseHistory, LookupOutsideTheHistory) {
  PoseHistoryOptions o;
  o.capacity = 3;
  o.max_extrapolation = 0.1;
  PoseHistory h(o);
  Pose3 p;
  EXPECT_EQ(h.Lookup(0.0, &p).code(), StatusCode::kPoseUnavailable);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(h.Push(i, PoseFromXyzRpy(i, 0, 0, 0, 0, 0)).ok());
  EXPECT_EQ(h.size(), 3u);
  EXPECT_EQ(h.oldest().stamp, 2.0);
  EXPECT_EQ(h.Lookup(1.5, &p).code(), StatusCode::kPoseUnavailable);  // dropped
  ASSERT_TRUE(h.Lookup(4.05, &p).ok());  // held within max_extrapolation
  EXPECT_NEAR(p.translation().x(), 4.0, 1e-12);
  EXPECT_EQ(h.Lookup(4.2, &p).code(), StatusCode::kPoseUnavailable);
  EXPECT_EQ(h.Lookup(NAN, &p).code(), StatusCode::kNonFinite);
}

TEST(PoseHistory, FarFutureStampIsRefusedAndTheStreamGoesOn) {
  PoseHistoryOptions o;
  o.max_time_jump = 60.0;
  PoseHistory h(o);
  ASSERT_TRUE(h.Push(1.0, Pose3::Identity()).ok());
  EXPECT_EQ(h.Push(1e12, Pose3::Identity()).code(), StatusCode::kTimeJump);
  EXPECT_EQ(h.size(), 1u);
  EXPECT_TRUE(h.Push(1.1, Pose3::Identity()).ok());   // not TIME_BACKWARDS
  EXPECT_TRUE(h.Push(61.1, Pose3::Identity()).ok());  // exactly the limit
}

TEST(PoseHistory, ARealPauseCostsOneRefusedStamp) {
  PoseHistory h;  // max_time_jump 60 s
  ASSERT_TRUE(h.Push(0.0, Pose3::Identity()).ok());
  EXPECT_EQ(h.Push(100.0, Pose3::Identity()).code(), StatusCode::kTimeJump);
  // A second stamp within the limit after the refused one confirms the new time base.
  EXPECT_TRUE(h.Push(100.1, Pose3::Identity()).ok());
  EXPECT_EQ(h.newest().stamp, 100.1);
  // An isolated jump followed by one far beyond it is not a confirmation.
  EXPECT_EQ(h.Push(1e9, Pose3::Identity()).code(), StatusCode::kTimeJump);
  EXPECT_EQ(h.Push(2e9, Pose3::Identity()).code(), StatusCode::kTimeJump);
}

TEST(PoseHistory, StampInAGapOfThePoseStreamIsUnavailable) {
  PoseHistoryOptions o;
  o.max_interpolation_gap = 1.0;
  PoseHistory h(o);
  ASSERT_TRUE(h.Push(0.0, PoseFromXyzRpy(0, 0, 0, 0, 0, 0)).ok());
  ASSERT_TRUE(h.Push(30.0, PoseFromXyzRpy(3, 0, 0, 0, 0, 0)).ok());
  Pose3 p;
  EXPECT_EQ(h.Lookup(15.0, &p).code(), StatusCode::kPoseUnavailable);
  ASSERT_TRUE(h.Lookup(0.5, &p).ok());  // near the first pose: interpolated as before
  EXPECT_NEAR(p.translation().x(), 0.05, 1e-12);
  ASSERT_TRUE(h.Lookup(29.0, &p).ok());
  EXPECT_NEAR(p.translation().x(), 2.9, 1e-12);
}

}  // namespace
}  // namespace intentnav::runtime
