#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "intentnav/map/lidar_integrator.h"
#include "support/test_scenes.h"

namespace intentnav::map {
namespace {

using testing::Explored;
using testing::Occupied;

// Body 0.5 m above the floor (the LiDAR sits at the body origin), heading +x.
const Pose3 kBody = PoseFromXyzRpy(0, 0, 0.5, 0, 0, 0);

void AddPoint(std::vector<float>* pts, double x, double y, double z) {
  pts->push_back(static_cast<float>(x));
  pts->push_back(static_cast<float>(y));
  pts->push_back(static_cast<float>(z));
}

// A dense patch of a vertical wall at x = wx, |y| <= half, heights z0..z1 (sensor frame).
void AddWallPatch(std::vector<float>* pts, double wx, double half, double z0, double z1) {
  for (double y = -half; y <= half + 1e-9; y += 0.02) {
    for (double z = z0; z <= z1 + 1e-9; z += 0.05) AddPoint(pts, wx, y, z);
  }
}

LidarScanView View(const std::vector<float>& pts, PointFrame f = PointFrame::kSensor) {
  return LidarScanView{pts.data(), pts.size() / 3, 3, f};
}

TEST(LidarIntegrator, WallBlocksRaysSoNothingBehindItIsExplored) {
  std::vector<float> pts;
  AddWallPatch(&pts, 3.0, 0.5, -0.2, 1.0);
  // Returns registered from beyond the wall (floor at x = 5, 0.5 m below the sensor) on the
  // same bearings: their rays must stop at the wall.
  for (double y = -0.5; y <= 0.5; y += 0.02) {
    AddPoint(&pts, 5.0, y, -0.5);
    AddPoint(&pts, 5.0, y + 0.01, -0.5);
  }
  BevMap m;
  LidarIntegrator li;
  LidarIntegrationStats st;
  ASSERT_TRUE(li.Integrate(View(pts), kBody, kBody, &m, &st).ok());
  EXPECT_GT(st.rays, 20u);
  for (double y = -0.45; y <= 0.45; y += 0.05) {
    EXPECT_TRUE(Occupied(m, 3.01, y)) << y;
    // Rays start at the sensor's cell centre, half a cell off the exact origin: test inside
    // the wedge by that margin.
    for (double x = 0.3; x < 2.95; x += 0.1) {
      EXPECT_TRUE(Explored(m, x, 0.75 * y * x / 3.0)) << x << "," << y;
    }
    for (double x = 3.1; x <= 5.0; x += 0.05) EXPECT_FALSE(Explored(m, x, y)) << x << "," << y;
  }
}

TEST(LidarIntegrator, OldWallsStopNewRays) {
  BevMap m;
  LidarIntegrator li;
  std::vector<float> wall;
  AddWallPatch(&wall, 3.0, 0.5, 0.0, 0.5);
  ASSERT_TRUE(li.Integrate(View(wall), kBody, kBody, &m).ok());
  // Next scan only has floor returns beyond the (now mapped) wall.
  std::vector<float> floor;
  for (double y = -0.4; y <= 0.4; y += 0.01) AddPoint(&floor, 6.0, y, -0.5);
  ASSERT_TRUE(li.Integrate(View(floor), kBody, kBody, &m).ok());
  EXPECT_FALSE(Explored(m, 4.0, 0.0));
  EXPECT_FALSE(Explored(m, 6.0, 0.0));
}

TEST(LidarIntegrator, CameraFacingSectorAnd360) {
  std::vector<float> pts;
  AddWallPatch(&pts, 3.0, 0.3, 0.0, 0.5);   // ahead
  AddWallPatch(&pts, -3.0, 0.3, 0.0, 0.5);  // behind
  BevMap sector, full;
  LidarIntegrator li;
  LidarIntegratorOptions o;
  o.sector = 2.0 * M_PI;
  LidarIntegrator li_full(o);
  ASSERT_TRUE(li.Integrate(View(pts), kBody, kBody, &sector).ok());
  ASSERT_TRUE(li_full.Integrate(View(pts), kBody, kBody, &full).ok());
  EXPECT_TRUE(Occupied(sector, 3.01, 0.0));
  EXPECT_FALSE(Occupied(sector, -2.99, 0.0));
  EXPECT_FALSE(Explored(sector, -1.5, 0.0));
  EXPECT_TRUE(Occupied(full, -2.99, 0.0));
  EXPECT_TRUE(Explored(full, -1.5, 0.0));
  // The sector follows the body heading: turned 180 deg, the other wall is seen.
  BevMap turned;
  const Pose3 back = PoseFromXyzRpy(0, 0, 0.5, 0, 0, M_PI);
  ASSERT_TRUE(li.Integrate(View(pts), back, back, &turned).ok());
  // Sensor frame turned too: its +x points to world -x, so the "ahead" patch is now behind.
  EXPECT_TRUE(Occupied(turned, -2.99, 0.0));
  // 79 deg sector edge: a wall point at bearing 35 deg is in, 45 deg is out.
  std::vector<float> edge;
  for (double deg : {35.0, 45.0}) {
    const double a = deg * M_PI / 180.0;
    for (int i = 0; i < 4; ++i) AddPoint(&edge, 2.0 * std::cos(a), 2.0 * std::sin(a), 0.01 * i);
  }
  BevMap e;
  ASSERT_TRUE(li.Integrate(View(edge), kBody, kBody, &e).ok());
  EXPECT_TRUE(Occupied(e, 2.0 * std::cos(0.6109), 2.0 * std::sin(0.6109)));
  EXPECT_FALSE(Occupied(e, 2.0 * std::cos(0.7854), 2.0 * std::sin(0.7854)));
}

TEST(LidarIntegrator, HeightBandIsRelativeToTheBody) {
  std::vector<float> pts;
  AddWallPatch(&pts, 2.0, 0.2, 1.3, 1.5);     // 1.3-1.5 m above the sensor: above the band
  AddWallPatch(&pts, 2.5, 0.2, -0.3, 0.2);    // inside the band
  AddWallPatch(&pts, 3.0, 0.2, -0.5, -0.45);  // below the band: ground, explored only
  BevMap m;
  LidarIntegrator li;
  ASSERT_TRUE(li.Integrate(View(pts), kBody, kBody, &m).ok());
  EXPECT_FALSE(Occupied(m, 2.01, 0.0));
  EXPECT_TRUE(Occupied(m, 2.51, 0.0));
  EXPECT_FALSE(Occupied(m, 3.01, 0.0));
  // The same scan from a body 10 m higher (a second floor) gives the same occupancy.
  const Pose3 up = PoseFromXyzRpy(0, 0, 10.5, 0, 0, 0);
  BevMap m2;
  ASSERT_TRUE(li.Integrate(View(pts), up, up, &m2).ok());
  EXPECT_TRUE(Occupied(m2, 2.51, 0.0));
  EXPECT_FALSE(Occupied(m2, 2.01, 0.0));
}

TEST(LidarIntegrator, NearBodyAndSpeckleRemoval) {
  std::vector<float> pts;
  for (int i = 0; i < 5; ++i) AddPoint(&pts, 0.05, 0.0, 0.01 * i);  // < 0.1 m: the robot itself
  AddPoint(&pts, 2.0, 0.5, 0.2);                                    // lone speckle
  AddPoint(&pts, 2.01, -0.55, 0.25);                                // a pair in one voxel
  AddPoint(&pts, 2.03, -0.56, 0.26);
  BevMap m;
  LidarIntegrator li;
  LidarIntegrationStats st;
  ASSERT_TRUE(li.Integrate(View(pts), kBody, kBody, &m, &st).ok());
  EXPECT_EQ(st.input_points, 8u);
  EXPECT_EQ(st.removed_speckle, 1u);
  EXPECT_EQ(st.kept_points, 2u);
  EXPECT_FALSE(Occupied(m, 0.05, 0.0));
  EXPECT_FALSE(Occupied(m, 2.0, 0.5));
  EXPECT_TRUE(Occupied(m, 2.01, -0.55));
}

TEST(LidarIntegrator, WorldRegisteredPointsEqualSensorFramePoints) {
  const Pose3 body = PoseFromXyzRpy(1.0, 2.0, 0.5, 0, 0, 0.7);
  std::vector<float> sensor;
  AddWallPatch(&sensor, 3.0, 1.0, -0.3, 1.0);
  std::vector<float> world;
  for (std::size_t i = 0; i < sensor.size(); i += 3) {
    const Eigen::Vector3d p = body * Eigen::Vector3d(sensor[i], sensor[i + 1], sensor[i + 2]);
    AddPoint(&world, p.x(), p.y(), p.z());
  }
  BevMap a, b;
  LidarIntegrator li;
  ASSERT_TRUE(li.Integrate(View(sensor), body, body, &a).ok());
  ASSERT_TRUE(li.Integrate(View(world, PointFrame::kWorld), body, body, &b).ok());
  const CellRect w = CenteredWindow(a.geometry().WorldToCell(1, 2), 200);
  std::vector<uint8_t> fa(w.area()), fb(w.area());
  a.ReadFlags(w, fa.data(), w.cols);
  b.ReadFlags(w, fb.data(), w.cols);
  int differ = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) differ += fa[i] != fb[i];
  EXPECT_LE(differ, 4);  // float rounding on cell boundaries
}

TEST(LidarIntegrator, SimulatedSpinningLidarInABoxRoom) {
  // The analytic scene's LiDAR: every wall cell in the sector is hit and nothing outside the
  // room is explored.
  sim::BoxScene s;
  testing::AddRoom(&s, -3, -3, 3, 3);
  std::vector<float> pts;
  sim::LidarModel model;
  s.RenderLidar(kBody, model, &pts);
  LidarIntegratorOptions o;
  o.sector = 2.0 * M_PI;
  LidarIntegrator li(o);
  BevMap m;
  ASSERT_TRUE(li.Integrate(View(pts), kBody, kBody, &m).ok());
  for (double t = -2.9; t <= 2.9; t += 0.1) {
    EXPECT_TRUE(Occupied(m, 3.01, t)) << t;
    EXPECT_TRUE(Occupied(m, t, -3.01)) << t;
  }
  for (double t = -4.0; t <= 4.0; t += 0.25) {
    EXPECT_FALSE(Explored(m, 3.3, t)) << t;
    EXPECT_FALSE(Explored(m, t, -3.3)) << t;
  }
  EXPECT_TRUE(Explored(m, 1.5, 1.5));
}

TEST(LidarIntegrator, BadInputIsRejectedAndNothingChanges) {
  BevMap m;
  LidarIntegrator li;
  std::vector<float> pts = {1, 0, 0};
  EXPECT_EQ(li.Integrate({nullptr, 3, 3, PointFrame::kSensor}, kBody, kBody, &m).code(),
            StatusCode::kNullArgument);
  EXPECT_EQ(li.Integrate({pts.data(), 1, 2, PointFrame::kSensor}, kBody, kBody, &m).code(),
            StatusCode::kSizeMismatch);
  EXPECT_EQ(li.Integrate({pts.data(), LidarIntegrator::kMaxPoints + 1, 3, PointFrame::kSensor},
                         kBody, kBody, &m)
                .code(),
            StatusCode::kSizeMismatch);
  EXPECT_EQ(li.Integrate({pts.data(), 1, 3, static_cast<PointFrame>(4)}, kBody, kBody, &m).code(),
            StatusCode::kInvalidArgument);
  Pose3 bad = kBody;
  bad.translation().z() = INFINITY;
  EXPECT_EQ(li.Integrate(View(pts), bad, kBody, &m).code(), StatusCode::kNonFinite);
  EXPECT_EQ(m.grid().tile_count(), 0u);
  // NaN points are dropped, not errors.
  std::vector<float> nan_pts(300, NAN);
  LidarIntegrationStats st;
  EXPECT_TRUE(li.Integrate(View(nan_pts), kBody, kBody, &m, &st).ok());
  EXPECT_EQ(st.kept_points, 0u);
}

}  // namespace
}  // namespace intentnav::map
