#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/scene_renderer.h"
#include "support/test_scenes.h"

namespace intentnav::sim {
namespace {

using testing::CameraPose;
using testing::DefaultIntrinsics;

RenderedFrame RenderAt(SceneRenderer* r, const Pose3& cam, DepthClip clip = {0.0, 100.0}) {
  RenderedFrame f;
  r->Render(cam, DefaultIntrinsics(), 640, 480, clip, &f);
  return f;
}

TEST(SceneRenderer, FloorAndCeilingDepthPerRow) {
  BoxScene empty(2.6);
  SceneRenderer r(empty);
  const RenderedFrame f = RenderAt(&r, CameraPose(testing::BodyPose(0, 0, 0.7)));
  const map::PinholeIntrinsics k = DefaultIntrinsics();
  for (int v : {0, 100, 200, 280, 300, 479}) {  // all within the 100 m clip
    const double s = (v - k.cy) / k.fy;
    const double expect = s > 0 ? 0.88 / s : (2.6 - 0.88) / -s;
    for (int u : {0, 320, 639}) EXPECT_NEAR(f.depth[v * 640 + u], expect, 1e-4 * expect) << v;
  }
}

TEST(SceneRenderer, WallAtKnownDistanceAndAngle) {
  BoxScene s(2.6);
  s.AddBox({3.0, -50, 0}, {3.1, 50, 2.6}, "wall");
  SceneRenderer r(s);
  const map::PinholeIntrinsics k = DefaultIntrinsics();
  // Facing the wall: z-depth 3 on the horizon row, for every column.
  RenderedFrame f = RenderAt(&r, CameraPose(testing::BodyPose(0, 0, 0)));
  for (int u = 0; u < 640; u += 7) EXPECT_NEAR(f.depth[240 * 640 + u], 3.0, 1e-4);
  // Turned by 30 deg: the horizontal range along column u is 3 / cos(30 deg - theta_u).
  const double yaw = M_PI / 6;
  f = RenderAt(&r, CameraPose(testing::BodyPose(0, 0, yaw)));
  for (int u = 0; u < 640; u += 7) {
    const double a = (u - k.cx) / k.fx;
    const double theta = yaw - std::atan(a);  // column bearing in the world
    const double range = 3.0 / std::cos(theta);
    EXPECT_NEAR(f.depth[239 * 640 + u], range / std::sqrt(1 + a * a), 1e-3) << u;
  }
}

TEST(SceneRenderer, OcclusionAndSemanticIds) {
  BoxScene s(2.6);
  s.AddBox({4.0, -5, 0}, {4.1, 5, 2.6}, "wall");
  s.AddBox({2.0, -0.3, 0}, {2.6, 0.3, 1.0}, "cabinet");
  std::vector<BoxAppearance> look(2);
  look[1].instance_id = 7;
  look[1].category_id = 4;
  look[1].material.rgb = {200, 30, 30};
  look[1].painted_by_room = false;
  SceneRenderer r(s, look);
  const RenderedFrame f = RenderAt(&r, CameraPose(testing::BodyPose(0, 0, 0)));
  const int centre = 240 * 640 + 320;
  EXPECT_EQ(f.instance[centre], 7);
  EXPECT_EQ(f.category[centre], 4);
  EXPECT_NEAR(f.depth[centre], 2.0, 1e-4);
  EXPECT_GT(f.rgb[3 * centre], 2 * f.rgb[3 * centre + 1]);  // red object
  // Above the cabinet (row 100 looks up): the wall behind, structure ids.
  EXPECT_EQ(f.instance[100 * 640 + 320], 0);
  EXPECT_NEAR(f.depth[100 * 640 + 320], 4.0, 1e-4);
  // The cabinet's top face is seen from above only if the camera is higher: at 0.88 m,
  // rows just below the horizon hit the cabinet's front face at 2.0 m.
  EXPECT_NEAR(f.depth[250 * 640 + 320], 2.0, 1e-4);
}

TEST(SceneRenderer, MatchesPerPixelRayCastingOnTheApartment) {
  const BoxScene s = MakeApartmentScene();
  SceneRenderer r(s);
  for (const Pose3& body : {testing::BodyPose(-1, -1, 0.3), testing::BodyPose(4.6, -0.5, 2.0),
                            testing::BodyPose(0.5, 2.0, -1.4)}) {
    const Pose3 cam = CameraPose(body);
    const RenderedFrame f = RenderAt(&r, cam);
    std::vector<float> truth;
    s.RenderDepth(cam, DefaultIntrinsics(), 640, 480, 100.0, &truth);
    int differ = 0;
    for (std::size_t i = 0; i < truth.size(); ++i)
      differ += std::fabs(truth[i] - f.depth[i]) > 1e-3f;
    EXPECT_LT(differ, static_cast<int>(truth.size() / 1000)) << "pixels off: " << differ;
  }
}

TEST(SceneRenderer, MatchesPerPixelRayCastingInAProceduralHouse) {
  // Furniture with tops, legs and shelves: the column rasteriser must pick the nearest face
  // on every row, as the per-pixel caster does.
  const House house = GenerateHouse(100003);
  SceneRenderer r(house.scene);
  int checked = 0;
  for (double yaw = -3.0; yaw < 3.1; yaw += 1.0) {
    const Pose3 cam = CameraPose(testing::BodyPose(10.6, 5.0, yaw));
    const RenderedFrame f = RenderAt(&r, cam);
    std::vector<float> truth;
    house.scene.RenderDepth(cam, DefaultIntrinsics(), 640, 480, 100.0, &truth);
    int differ = 0;
    for (std::size_t i = 0; i < truth.size(); ++i)
      differ += std::fabs(truth[i] - f.depth[i]) > 1e-3f;
    EXPECT_LT(differ, static_cast<int>(truth.size() / 500))
        << "yaw " << yaw << ": pixels off " << differ;
    ++checked;
  }
  EXPECT_EQ(checked, 7);
}

TEST(SceneRenderer, TiltedCameraUsesTheGenericPathWithTheSameResult) {
  const BoxScene s = MakeApartmentScene();
  SceneRenderer r(s);
  Pose3 cam = CameraPose(testing::BodyPose(-1, -1, 0.3));
  cam.linear() = cam.linear() * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const RenderedFrame f = RenderAt(&r, cam);
  std::vector<float> truth;
  s.RenderDepth(cam, DefaultIntrinsics(), 640, 480, 100.0, &truth);
  int differ = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) differ += std::fabs(truth[i] - f.depth[i]) > 1e-3f;
  EXPECT_LT(differ, static_cast<int>(truth.size() / 1000));
}

TEST(BoxSceneLidar, RangesMatchTheGeometry) {
  // Sensor 0.5 m up at (1, 0.5) in a room with inner faces x in [-2, 4], y in [-2, 2]: every
  // return lies on a wall, the floor or the ceiling, and the horizontal beam straight ahead
  // measures 3 m.
  BoxScene s(2.6);
  testing::AddRoom(&s, -2, -2, 4, 2);
  LidarModel m;
  m.channels = 9;
  m.min_elevation = -0.4;
  m.max_elevation = 0.4;  // channel 4 is horizontal
  m.azimuth_steps = 720;
  std::vector<float> pts;
  const Pose3 sensor = PoseFromXyzRpy(1.0, 0.5, 0.5, 0, 0, 0);
  s.RenderLidar(sensor, m, &pts);
  ASSERT_EQ(pts.size(), 3u * 9 * 720);  // a closed room: every beam returns
  bool ahead = false;
  for (std::size_t i = 0; i < pts.size(); i += 3) {
    const Eigen::Vector3d w = sensor * Eigen::Vector3d(pts[i], pts[i + 1], pts[i + 2]);
    const bool on_wall = std::fabs(w.x() + 2) < 1e-6 || std::fabs(w.x() - 4) < 1e-6 ||
                         std::fabs(w.y() + 2) < 1e-6 || std::fabs(w.y() - 2) < 1e-6;
    const bool on_floor_or_ceiling = std::fabs(w.z()) < 1e-6 || std::fabs(w.z() - 2.6) < 1e-6;
    EXPECT_TRUE(on_wall || on_floor_or_ceiling) << w.transpose();
    if (std::fabs(pts[i + 1]) < 1e-9 && std::fabs(pts[i + 2]) < 1e-9 && pts[i] > 0) {
      EXPECT_NEAR(pts[i], 3.0, 1e-6);
      ahead = true;
    }
  }
  EXPECT_TRUE(ahead);
}

TEST(SceneRenderer, DepthIsClippedLikeHabitat) {
  BoxScene s(2.6);
  s.AddBox({8.0, -50, 0}, {8.1, 50, 2.6}, "wall");
  s.AddBox({0.3, 0.1, 0}, {0.4, 3.0, 2.6}, "pillar");  // 0.3 m ahead, left part of the view
  SceneRenderer r(s);
  const RenderedFrame f = RenderAt(&r, CameraPose(testing::BodyPose(0, 0, 0)), DepthClip{});
  EXPECT_FLOAT_EQ(f.depth[240 * 640 + 320], 5.0f);  // 8 m -> max
  EXPECT_FLOAT_EQ(f.depth[240 * 640 + 5], 0.5f);    // 0.3 m -> min
  const double s_bottom = (479 - DefaultIntrinsics().cy) / DefaultIntrinsics().fy;
  EXPECT_NEAR(f.depth[479 * 640 + 320], 0.88 / s_bottom, 1e-4);  // 1.42 m, unclipped
}

}  // namespace
}  // namespace intentnav::sim
