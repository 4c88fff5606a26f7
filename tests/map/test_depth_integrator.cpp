#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "intentnav/map/depth_integrator.h"
#include "support/test_scenes.h"

namespace intentnav::map {
namespace {

using testing::AddRoom;
using testing::BodyPose;
using testing::Explored;
using testing::FaceOccupied;
using testing::IntegrateView;
using testing::Occupied;

// Box room: inner faces x in [-2, 4], y in [-2, 2]; camera at the origin looking +x.
sim::BoxScene BoxRoom() {
  sim::BoxScene s;
  AddRoom(&s, -2, -2, 4, 2);
  return s;
}

TEST(DepthIntegrator, BoxRoomOccupiedExploredUnknown) {
  BevMap m;
  DepthIntegrator d;
  const DepthIntegrationStats st = IntegrateView(BoxRoom(), BodyPose(0, 0, 0), &d, &m);
  EXPECT_GT(st.obstacle_points, 10000u);
  EXPECT_GT(st.floor_points, 10000u);
  // Far wall: its face lies in the cells of x in [4.0, 4.05) for every visible y.
  for (double y = -1.9; y <= 1.9; y += 0.05) EXPECT_TRUE(FaceOccupied(m, 4.0, y)) << y;
  // Side walls are visible from x = 2 / tan(39.5 deg) = 2.43 m on.
  for (double x = 2.6; x < 4.0; x += 0.05) {
    EXPECT_TRUE(FaceOccupied(m, x, 2.0)) << x;
    EXPECT_TRUE(FaceOccupied(m, x, -2.0)) << x;
  }
  // No false obstacles inside the room, and the floor in view is explored.
  for (double x = 0.3; x < 3.9; x += 0.05) {
    for (double y = -1.9; y < 1.9; y += 0.05) EXPECT_FALSE(Occupied(m, x, y)) << x << "," << y;
  }
  for (double x = 1.6; x < 3.9; x += 0.1) EXPECT_TRUE(Explored(m, x, 0.0)) << x;
  // Behind the camera and beyond the walls: unknown.
  EXPECT_FALSE(Explored(m, -1.0, 0.0));
  EXPECT_FALSE(Explored(m, 5.0, 0.0));
  EXPECT_FALSE(Explored(m, 2.0, 3.0));
  // Outside the field of view (bearing 60 deg at 1.5 m): unknown.
  EXPECT_FALSE(Explored(m, 0.75, 1.3));
}

TEST(DepthIntegrator, NearFieldFillCoversTheBlindRegionOnlyInsideTheFov) {
  // d_blind = 0.88 / tan(vfov / 2) = 1.42 m for 640x480, 79 deg.
  BevMap with, without;
  DepthIntegrator d;
  DepthIntegratorOptions off;
  off.near_field.enabled = false;
  DepthIntegrator d_off(off);
  IntegrateView(BoxRoom(), BodyPose(0, 0, 0), &d, &with);
  IntegrateView(BoxRoom(), BodyPose(0, 0, 0), &d_off, &without);
  for (double x = 0.3; x < 1.35; x += 0.05) {
    EXPECT_FALSE(Explored(without, x, 0.0)) << x;
    EXPECT_TRUE(Explored(with, x, 0.0)) << x;
  }
  EXPECT_TRUE(Explored(without, 1.5, 0.0));
  // Bearing 30 deg, 1 m out: inside the 39.5 deg half-FOV, filled.
  EXPECT_TRUE(Explored(with, std::cos(M_PI / 6), std::sin(M_PI / 6)));
  // Bearing 60 deg: outside the FOV, still unknown.
  EXPECT_FALSE(Explored(with, 0.5, 0.866));
  // The fill only touches the explored layer.
  for (double x = 0.3; x < 1.4; x += 0.05) EXPECT_FALSE(Occupied(with, x, 0.0));
}

TEST(DepthIntegrator, TableLegsMissedBySensorDoNotLeaveFreeSpaceUnderTheTable) {
  // Table top 0.8 x 0.8 m at 0.72-0.76 m, x in [2.0, 2.8]; the thin legs are missed by
  // the sensor (as real depth sensors do), so without completion the floor under the top
  // is seen as explored free space the robot cannot actually use.
  sim::BoxScene s = BoxRoom();
  s.AddBox({2.0, -0.4, 0.72}, {2.8, 0.4, 0.76}, "table");
  BevMap with, without;
  DepthIntegrator d;
  DepthIntegratorOptions off;
  off.filter.column_completion = false;
  DepthIntegrator d_off(off);
  IntegrateView(s, BodyPose(0, 0, 0), &d, &with);
  IntegrateView(s, BodyPose(0, 0, 0), &d_off, &without);
  int free_without = 0, free_with = 0, cells = 0;
  for (double x = 2.12; x < 2.75; x += 0.05) {
    for (double y = -0.3; y < 0.3; y += 0.05) {
      ++cells;
      free_without += Explored(without, x, y) && !Occupied(without, x, y);
      free_with += Explored(with, x, y) && !Occupied(with, x, y);
    }
  }
  EXPECT_GT(free_without, cells * 6 / 10);
  EXPECT_LT(free_with, cells / 20);
  // The completed columns become a solid face at the table's front edge.
  for (double y = -0.3; y < 0.3; y += 0.05) EXPECT_TRUE(Occupied(with, 2.01, y)) << y;
}

TEST(DepthIntegrator, HeightBandsDropCeilingAndLowFloorNoise) {
  // A box hanging from 1.6 m to the ceiling (above the obstacle band) is not an obstacle; a
  // box from 0.3 m to 1.0 m is.
  sim::BoxScene s = BoxRoom();
  s.AddBox({2.5, 0.8, 1.6}, {3.0, 1.4, 2.6}, "shelf");
  s.AddBox({2.5, -1.4, 0.3}, {3.0, -0.8, 1.0}, "counter");
  BevMap m;
  DepthIntegrator d;
  IntegrateView(s, BodyPose(0, 0, 0), &d, &m);
  EXPECT_FALSE(Occupied(m, 2.51, 1.1));
  EXPECT_TRUE(Occupied(m, 2.51, -1.1));
}

TEST(DepthIntegrator, FloatAndMillimetreEncodingsAgree) {
  sim::BoxScene s = BoxRoom();
  std::vector<float> depth;
  const Pose3 body = BodyPose(0.3, -0.2, 0.4);
  const Pose3 cam = testing::CameraPose(body);
  s.RenderDepth(cam, testing::DefaultIntrinsics(), 640, 480, 10.0, &depth);
  std::vector<uint16_t> mm(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    depth[i] = std::round(depth[i] * 1000.0f) / 1000.0f;  // same quantisation on both sides
    mm[i] = static_cast<uint16_t>(std::lround(depth[i] * 1000.0f));
  }
  BevMap a, b;
  DepthIntegrator da, db;
  ASSERT_TRUE(da.Integrate({depth.data(), 640, 480, 0, DepthEncoding::kFloat32Metres},
                           testing::DefaultIntrinsics(), cam, body, &a)
                  .ok());
  ASSERT_TRUE(db.Integrate({mm.data(), 640, 480, 0, DepthEncoding::kUint16Millimetres},
                           testing::DefaultIntrinsics(), cam, body, &b)
                  .ok());
  const CellRect w = CenteredWindow({0, 0}, 300);
  std::vector<uint8_t> fa(w.area()), fb(w.area());
  a.ReadFlags(w, fa.data(), w.cols);
  b.ReadFlags(w, fb.data(), w.cols);
  int differ = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) differ += fa[i] != fb[i];
  EXPECT_LE(differ, 3);  // float vs uint16 conversions may flip a cell on a boundary
}

TEST(DepthIntegrator, NanInfNegativeDepthChangeNothing) {
  const float nan = std::nanf("");
  for (float bad : {nan, INFINITY, -INFINITY, -2.0f, 0.0f, 0.3f, 7.0f}) {
    std::vector<float> depth(640 * 480, bad);
    BevMap m;
    DepthIntegrator d;
    DepthIntegrationStats st;
    const Pose3 body = BodyPose(0, 0, 0);
    ASSERT_TRUE(d.Integrate({depth.data(), 640, 480, 0, DepthEncoding::kFloat32Metres},
                            testing::DefaultIntrinsics(), testing::CameraPose(body), body, &m, &st)
                    .ok());
    EXPECT_EQ(st.valid_pixels, 0u) << bad;
    EXPECT_EQ(m.grid().tile_count(), 0u) << bad;
  }
}

TEST(DepthIntegrator, RejectsBadImagesWithoutTouchingTheMap) {
  std::vector<float> depth(640 * 480, 2.0f);
  const Pose3 body = BodyPose(0, 0, 0);
  const Pose3 cam = testing::CameraPose(body);
  const PinholeIntrinsics k = testing::DefaultIntrinsics();
  BevMap m;
  DepthIntegrator d;
  auto run = [&](DepthImageView v, PinholeIntrinsics kk, Pose3 c) {
    return d.Integrate(v, kk, c, body, &m).code();
  };
  const DepthImageView good{depth.data(), 640, 480, 0, DepthEncoding::kFloat32Metres};
  DepthImageView v = good;
  v.data = nullptr;
  EXPECT_EQ(run(v, k, cam), StatusCode::kNullArgument);
  v = good;
  v.width = 0;
  EXPECT_EQ(run(v, k, cam), StatusCode::kSizeMismatch);
  v = good;
  v.stride_bytes = 100;
  EXPECT_EQ(run(v, k, cam), StatusCode::kSizeMismatch);
  v = good;
  v.encoding = static_cast<DepthEncoding>(9);
  EXPECT_EQ(run(v, k, cam), StatusCode::kUnsupportedEncoding);
  PinholeIntrinsics kk = k;
  kk.fx = -1;
  EXPECT_EQ(run(good, kk, cam), StatusCode::kInvalidArgument);
  kk = k;
  kk.cy = NAN;
  EXPECT_EQ(run(good, kk, cam), StatusCode::kNonFinite);
  Pose3 bad = cam;
  bad.translation().x() = NAN;
  EXPECT_EQ(run(good, k, bad), StatusCode::kNonFinite);
  EXPECT_EQ(m.grid().tile_count(), 0u);
}

TEST(DepthIntegrator, FarFromOriginGivesTheSameMapShifted) {
  // 200 m east, 150 m south of the origin: the room and the map must be identical up to the
  // whole-cell shift.
  const double ox = 200.0, oy = -150.0;
  sim::BoxScene near_scene, far_scene;
  AddRoom(&near_scene, -2, -2, 4, 2);
  AddRoom(&far_scene, ox - 2, oy - 2, ox + 4, oy + 2);
  BevMap a, b;
  DepthIntegrator da, db;
  IntegrateView(near_scene, BodyPose(0, 0, 0.3), &da, &a);
  IntegrateView(far_scene, BodyPose(ox, oy, 0.3), &db, &b);
  const CellRect wa = CenteredWindow(a.agent_cell(), 220);
  const CellRect wb = CenteredWindow(b.agent_cell(), 220);
  std::vector<uint8_t> fa(wa.area()), fb(wb.area());
  a.ReadFlags(wa, fa.data(), wa.cols);
  b.ReadFlags(wb, fb.data(), wb.cols);
  int differ = 0, occupied = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) {
    differ += fa[i] != fb[i];
    occupied += (fa[i] & kOccupied) != 0;
  }
  EXPECT_GT(occupied, 120);
  EXPECT_LE(differ, fa.size() / 500);  // float rounding at cell edges only
}

}  // namespace
}  // namespace intentnav::map
