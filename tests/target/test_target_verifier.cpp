#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "intentnav/sim/world/scene_renderer.h"
#include "intentnav/target/target_verifier.h"
#include "support/test_scenes.h"

namespace intentnav::target {
namespace {

// A 0.4 m cube-ish object (instance 5) 2 m ahead of a camera at the origin.
struct World {
  sim::BoxScene scene;
  std::vector<sim::BoxAppearance> look;
  World() {
    scene.AddBox({2.0, -0.2, 0.0}, {2.4, 0.2, 0.8}, "object");
    look.resize(1);
    look[0].instance_id = 5;
    look[0].category_id = 1;
    look[0].painted_by_room = false;
  }
  sim::RenderedFrame Render(const Pose3& body) const {
    sim::SceneRenderer r(scene, look);
    sim::RenderedFrame f;
    r.Render(testing::CameraPose(body), testing::DefaultIntrinsics(), 640, 480,
             sim::DepthClip{0.0, 20.0}, &f);
    return f;
  }
};

TargetFrame FrameOf(const sim::RenderedFrame& f, const Pose3& body, double stamp) {
  TargetFrame t;
  t.stamp = stamp;
  t.depth = f.depth.data();
  t.width = f.width;
  t.height = f.height;
  t.intrinsics = testing::DefaultIntrinsics();
  t.camera_pose = testing::CameraPose(body);
  t.agent_pose = body;
  return t;
}

// The detection of instance 5 as a detector would report it.
Detection DetectionOf(const sim::RenderedFrame& f, const std::string& label, double conf) {
  Detection d;
  d.label = label;
  d.confidence = conf;
  d.x0 = f.width;
  d.y0 = f.height;
  for (int v = 0; v < f.height; ++v) {
    for (int u = 0; u < f.width; ++u) {
      if (f.instance[v * f.width + u] != 5) continue;
      d.x0 = std::min(d.x0, u);
      d.y0 = std::min(d.y0, v);
      d.x1 = std::max(d.x1, u + 1);
      d.y1 = std::max(d.y1, v + 1);
    }
  }
  d.mask.assign(static_cast<std::size_t>(d.x1 - d.x0) * (d.y1 - d.y0), 0);
  for (int v = d.y0; v < d.y1; ++v) {
    for (int u = d.x0; u < d.x1; ++u)
      d.mask[(v - d.y0) * (d.x1 - d.x0) + (u - d.x0)] = f.instance[v * f.width + u] == 5;
  }
  return d;
}

// Navigable: everywhere on this floor except within 0.3 m of the object's footprint.
bool Reachable(double x, double y) {
  const double dx = std::max({2.0 - x, 0.0, x - 2.4}), dy = std::max({-0.2 - y, 0.0, y - 0.2});
  return std::hypot(dx, dy) > 0.3;
}

TEST(TargetVerifier, AcceptedAfterTwoOfThreeFramesAtANavigablePointInFront) {
  World w;
  const Pose3 body = testing::BodyPose(0, 0, 0);
  const sim::RenderedFrame f = w.Render(body);
  const Detection det = DetectionOf(f, "chair", 0.8);
  TargetVerifier v;
  ASSERT_TRUE(v.SetGoal("chair").ok());
  TargetEvent e;
  ASSERT_TRUE(v.Update(FrameOf(f, body, 0), {det}, Reachable, &e).ok());
  EXPECT_EQ(e, TargetEvent::kNone);  // one positive is not enough
  ASSERT_TRUE(v.Update(FrameOf(f, body, 1), {}, Reachable, &e).ok());
  EXPECT_EQ(e, TargetEvent::kNone);
  ASSERT_TRUE(v.Update(FrameOf(f, body, 2), {det}, Reachable, &e).ok());
  EXPECT_EQ(e, TargetEvent::kAccepted);  // 2 of the last 3
  ASSERT_TRUE(v.target().has_value());
  // p_tar is biased to the visible front face (x = 2.0); the waypoint retreats toward the
  // agent until it is 0.3 m clear of the object.
  EXPECT_NEAR(v.target()->object.x(), 2.0, 0.1);
  EXPECT_NEAR(v.target()->object.y(), 0.0, 0.05);
  EXPECT_TRUE(Reachable(v.target()->waypoint.x(), v.target()->waypoint.y()));
  EXPECT_GT(v.target()->waypoint.x(), 1.55);
  EXPECT_LT(v.target()->waypoint.x(), 1.75);
}

TEST(TargetVerifier, ApproachMovesTheWaypointNearerTheObjectOnTheCurrentMap) {
  // Seen from afar, only floor up to x = 1.2 is mapped: the waypoint lands there, 0.8 m from
  // the object's front. Once the floor in front of the object is mapped, Approach moves it to the
  // nearest navigable point (0.3 m clear), and a second Approach finds nothing nearer.
  World w;
  const Pose3 body = testing::BodyPose(0, 0, 0);
  const sim::RenderedFrame f = w.Render(body);
  const Detection det = DetectionOf(f, "chair", 0.8);
  const ReachableFn far_map = [](double x, double y) { return x <= 1.2 && Reachable(x, y); };
  TargetVerifier v;
  ASSERT_TRUE(v.SetGoal("chair").ok());
  ASSERT_TRUE(v.Update(FrameOf(f, body, 0), {det}, far_map).ok());
  ASSERT_TRUE(v.Update(FrameOf(f, body, 1), {det}, far_map).ok());
  ASSERT_TRUE(v.target().has_value());
  EXPECT_NEAR(v.target()->waypoint.x(), 1.2, 0.11);
  const Eigen::Vector2d agent = v.target()->waypoint;
  // Nothing nearer on the same map: unchanged.
  EXPECT_FALSE(v.Approach(agent, far_map));
  EXPECT_NEAR(v.target()->waypoint.x(), 1.2, 0.11);
  // The floor in front of the object is mapped now.
  ASSERT_TRUE(v.Approach(agent, Reachable));
  EXPECT_TRUE(Reachable(v.target()->waypoint.x(), v.target()->waypoint.y()));
  EXPECT_GT(v.target()->waypoint.x(), 1.55);
  EXPECT_LT(v.target()->waypoint.x(), 1.75);
  EXPECT_FALSE(v.Approach(v.target()->waypoint, Reachable));
  // Without a target there is nothing to approach.
  TargetVerifier none;
  ASSERT_TRUE(none.SetGoal("chair").ok());
  EXPECT_FALSE(none.Approach(agent, Reachable));
}

TEST(TargetVerifier, ConfidenceAliasesAndWrongClasses) {
  World w;
  const Pose3 body = testing::BodyPose(0, 0, 0);
  const sim::RenderedFrame f = w.Render(body);
  auto accepted = [&](const std::string& goal, const std::string& label, double conf) {
    TargetVerifier v;
    EXPECT_TRUE(v.SetGoal(goal).ok());
    for (int i = 0; i < 3; ++i)
      EXPECT_TRUE(v.Update(FrameOf(f, body, i), {DetectionOf(f, label, conf)}, Reachable).ok());
    return v.target().has_value();
  };
  EXPECT_TRUE(accepted("sofa", "couch", 0.8));     // alias
  EXPECT_FALSE(accepted("chair", "bench", 0.9));   // confusable, not the goal
  EXPECT_FALSE(accepted("chair", "chair", 0.35));  // detected but below acceptance 0.4
  EXPECT_TRUE(accepted("chair", "chair", 0.45));
}

TEST(TargetVerifier, RejectedBelowTheAgentOrFarFromANavigablePoint) {
  World w;
  // The agent 2 m above this floor (a mezzanine): the object is > 0.5 m below it.
  const Pose3 high = PoseFromXyzRpy(0, 0, 2.0, 0, 0, 0);
  const sim::RenderedFrame f = w.Render(testing::BodyPose(0, 0, 0));  // same image content
  TargetVerifier v;
  ASSERT_TRUE(v.SetGoal("chair").ok());
  TargetFrame t = FrameOf(f, testing::BodyPose(0, 0, 0), 0);
  t.agent_pose = high;
  for (int i = 0; i < 3; ++i) {
    t.stamp = i;
    ASSERT_TRUE(v.Update(t, {DetectionOf(f, "chair", 0.9)}, Reachable).ok());
  }
  EXPECT_FALSE(v.target().has_value());
  // Navigable only 1.3 m or more from the object: beyond the default 1.0 m shift, within the
  // toilet's 1.5 m.
  auto far_only = [](double x, double y) { return std::hypot(x - 2.0, y) > 1.3; };
  const Pose3 body = testing::BodyPose(0, 0, 0);
  for (const char* goal : {"chair", "toilet"}) {
    TargetVerifier u;
    ASSERT_TRUE(u.SetGoal(goal).ok());
    for (int i = 0; i < 3; ++i)
      ASSERT_TRUE(u.Update(FrameOf(f, body, i), {DetectionOf(f, goal, 0.9)}, far_only).ok());
    EXPECT_EQ(u.target().has_value(), std::string(goal) == "toilet") << goal;
  }
}

TEST(TargetVerifier, RemovedAfterNMissOnlyWhenItShouldHaveBeenSeen) {
  World w;
  const Pose3 body = testing::BodyPose(0, 0, 0);
  const sim::RenderedFrame f = w.Render(body);
  const Detection det = DetectionOf(f, "chair", 0.8);
  auto accepted = [&]() {
    TargetVerifier v;
    EXPECT_TRUE(v.SetGoal("chair").ok());
    EXPECT_TRUE(v.Update(FrameOf(f, body, 0), {det}, Reachable).ok());
    EXPECT_TRUE(v.Update(FrameOf(f, body, 1), {det}, Reachable).ok());
    EXPECT_TRUE(v.target().has_value());
    return v;
  };
  // In view, not detected: removed at the 5th miss.
  TargetVerifier v = accepted();
  TargetEvent e = TargetEvent::kNone;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(v.Update(FrameOf(f, body, 2 + i), {}, Reachable, &e).ok());
    EXPECT_TRUE(v.target().has_value());
  }
  ASSERT_TRUE(v.Update(FrameOf(f, body, 6), {}, Reachable, &e).ok());
  EXPECT_EQ(e, TargetEvent::kRemoved);
  EXPECT_FALSE(v.target().has_value());
  // Occluded by a wall in front of it: never counted.
  sim::BoxScene occluder;
  occluder.AddBox({1.0, -3, 0}, {1.1, 3, 2.6}, "wall");
  sim::SceneRenderer r(occluder);
  sim::RenderedFrame blocked;
  r.Render(testing::CameraPose(body), testing::DefaultIntrinsics(), 640, 480,
           sim::DepthClip{0.0, 20.0}, &blocked);
  TargetVerifier o = accepted();
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(o.Update(FrameOf(blocked, body, 2 + i), {}, Reachable).ok());
  EXPECT_TRUE(o.target().has_value());
  // No depth return at its pixel (a hole, or beyond the sensor's range, which the navigator
  // keeps as 0): no evidence that it could be seen, never counted.
  sim::RenderedFrame holes = f;
  std::fill(holes.depth.begin(), holes.depth.end(), 0.0f);
  TargetVerifier h = accepted();
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(h.Update(FrameOf(holes, body, 2 + i), {}, Reachable).ok());
  EXPECT_TRUE(h.target().has_value());
  // Looking away (outside the frustum): never counted.
  TargetVerifier a = accepted();
  const Pose3 away = testing::BodyPose(0, 0, M_PI);
  const sim::RenderedFrame back = w.Render(away);
  for (int i = 0; i < 10; ++i)
    ASSERT_TRUE(a.Update(FrameOf(back, away, 2 + i), {}, Reachable).ok());
  EXPECT_TRUE(a.target().has_value());
}

TEST(TargetVerifier, WaypointFormulaAndBadInput) {
  // Component of 10 points on a line x = 1..10 at y = 0, z = 0.5; agent at the origin:
  // A = median (x = 6, the upper median), B = median of the 5 nearest (x = 3).
  std::vector<Eigen::Vector3d> c;
  for (int i = 1; i <= 10; ++i) c.emplace_back(i, 0, 0.5);
  const Eigen::Vector3d p = TargetVerifier::WaypointOf(c, Eigen::Vector3d::Zero());
  EXPECT_NEAR(p.x(), 0.7 * 3 + 0.3 * 6, 1e-12);
  EXPECT_NEAR(p.z(), 0.5, 1e-12);
  TargetVerifier v;
  TargetFrame f;
  EXPECT_EQ(v.Update(f, {}, Reachable).code(), StatusCode::kNotReady);
  EXPECT_EQ(v.SetGoal("").code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(v.SetGoal("chair").ok());
  EXPECT_EQ(v.Update(f, {}, Reachable).code(), StatusCode::kNullArgument);
  std::vector<float> depth(16, 1.0f);
  f.depth = depth.data();
  f.width = f.height = 4;
  f.intrinsics = {2, 2, 1.5, 1.5};
  Detection bad;
  bad.x0 = 3;
  bad.x1 = 1;
  EXPECT_EQ(v.Update(f, {bad}, Reachable).code(), StatusCode::kInvalidArgument);
  Detection wrong_mask;
  wrong_mask.x1 = wrong_mask.y1 = 2;
  wrong_mask.mask = {1, 1, 1};
  EXPECT_EQ(v.Update(f, {wrong_mask}, Reachable).code(), StatusCode::kSizeMismatch);
  f.stamp = NAN;
  EXPECT_EQ(v.Update(f, {}, Reachable).code(), StatusCode::kNonFinite);
}

}  // namespace
}  // namespace intentnav::target
