#include <gtest/gtest.h>

#include <vector>

#include "intentnav/runtime/navigator.h"
#include "support/test_scenes.h"

namespace intentnav::runtime {
namespace {

std::unique_ptr<Navigator> Make(NavigatorOptions o = {}) {
  std::unique_ptr<Navigator> n;
  EXPECT_TRUE(Navigator::Create(o, &n).ok());
  return n;
}

std::vector<uint8_t> Layer(const Navigator& n, MapWindow w, map::Layer l) {
  map::CellRect r;
  EXPECT_TRUE(n.Window(w, &r).ok());
  std::vector<uint8_t> img(r.area());
  EXPECT_TRUE(n.ReadLayer(w, l, img.data(), r.cols).ok());
  return img;
}

TEST(Navigator, DepthFrameUsesTheInterpolatedPose) {
  // Poses at t = 0 (x = 0) and t = 1 (x = 2): a frame stamped 0.5 must be projected from
  // x = 1. The wall at x = 4 then sits 3 m ahead, so depth 3.0 everywhere marks x = 4.
  auto n = Make();
  ASSERT_TRUE(n->PushPose(0.0, testing::BodyPose(0, 0, 0)).ok());
  ASSERT_TRUE(n->PushPose(1.0, testing::BodyPose(2, 0, 0)).ok());
  sim::BoxScene s;
  s.AddBox({4.0, -3, 0}, {4.1, 3, 2.6});
  std::vector<float> depth;
  const Pose3 at_half = testing::CameraPose(testing::BodyPose(1, 0, 0));
  s.RenderDepth(at_half, testing::DefaultIntrinsics(), 640, 480, 10.0, &depth);
  DepthFrame f;
  f.stamp = 0.5;
  f.image = {depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres};
  f.intrinsics = testing::DefaultIntrinsics();
  ASSERT_TRUE(n->PushDepth(f).ok());
  const auto occ = Layer(*n, MapWindow::kLocal, map::Layer::kOccupancy);
  map::CellRect r;
  ASSERT_TRUE(n->Window(MapWindow::kLocal, &r).ok());
  const map::GridGeometry g(0.05);
  auto at = [&](double x, double y) {
    const map::CellIndex c = g.WorldToCell(x, y);
    return occ[(c.row - r.row0) * r.cols + (c.col - r.col0)];
  };
  EXPECT_EQ(at(4.01, 0.0), 255);
  EXPECT_EQ(at(3.01, 0.0), 0);  // where the newest pose (x = 2) would have put it
  EXPECT_EQ(at(5.01, 0.0), 0);
}

TEST(Navigator, RejectedInputLeavesTheMapUnchanged) {
  auto n = Make();
  ASSERT_TRUE(n->PushPose(0.0, testing::BodyPose(0, 0, 0)).ok());
  ASSERT_TRUE(n->PushPose(1.0, testing::BodyPose(0, 0, 0)).ok());
  std::vector<float> depth(640 * 480, 2.0f);
  DepthFrame f;
  f.stamp = 0.8;
  f.image = {depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres};
  f.intrinsics = testing::DefaultIntrinsics();
  ASSERT_TRUE(n->PushDepth(f).ok());
  const auto before = Layer(*n, MapWindow::kGlobal, map::Layer::kExplored);
  const std::size_t bytes = n->map_memory_bytes();
  f.stamp = 0.7;  // backwards
  EXPECT_EQ(n->PushDepth(f).code(), StatusCode::kTimeBackwards);
  f.stamp = 5.0;  // beyond the pose history
  EXPECT_EQ(n->PushDepth(f).code(), StatusCode::kPoseUnavailable);
  f.stamp = 0.9;
  f.has_camera_pose = true;
  f.camera_pose.translation().x() = NAN;
  EXPECT_EQ(n->PushDepth(f).code(), StatusCode::kNonFinite);
  f.camera_pose = testing::CameraPose(testing::BodyPose(100, 0, 0));  // not on this robot
  EXPECT_EQ(n->PushDepth(f).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(n->PushPose(0.5, testing::BodyPose(9, 9, 0)).code(), StatusCode::kTimeBackwards);
  // Beyond the grid's range (cell indices are int32): refused, not overflowed.
  EXPECT_EQ(n->PushPose(2.0, testing::BodyPose(2e6, 0, 0)).code(), StatusCode::kInvalidArgument);
  LidarFrame l;
  l.stamp = 0.5;
  l.scan.stride_floats = 1;
  EXPECT_EQ(n->PushLidar(l).code(), StatusCode::kSizeMismatch);
  EXPECT_EQ(before, Layer(*n, MapWindow::kGlobal, map::Layer::kExplored));
  EXPECT_EQ(bytes, n->map_memory_bytes());
}

TEST(Navigator, NotReadyBeforeTheFirstPose) {
  auto n = Make();
  map::CellRect r;
  EXPECT_EQ(n->Window(MapWindow::kLocal, &r).code(), StatusCode::kNotReady);
  std::vector<frontier::Frontier> f;
  EXPECT_EQ(n->ExtractFrontiers(&f).code(), StatusCode::kNotReady);
  uint8_t buf[4];
  EXPECT_EQ(n->ReadLayer(MapWindow::kGlobal, map::Layer::kExplored, buf, 4).code(),
            StatusCode::kNotReady);
}

TEST(Navigator, InvalidOptionsAreRefused) {
  NavigatorOptions o;
  o.frontier.max_count = 40;
  std::unique_ptr<Navigator> n;
  EXPECT_EQ(Navigator::Create(o, &n).code(), StatusCode::kConfigInvalidValue);
  EXPECT_EQ(n, nullptr);
}

TEST(Navigator, RobotFarFromTheOriginMapsAndFindsFrontiers) {
  // 200 m from the origin, far outside the paper's fixed +-33.6 m map: the tiles follow.
  const double ox = 141.0, oy = 141.0;  // |p| = 199.4 m
  sim::BoxScene s;
  testing::AddRoom(&s, ox - 2, oy - 2, ox + 4, oy + 2);
  auto n = Make();
  const map::PinholeIntrinsics k = testing::DefaultIntrinsics();
  std::vector<float> depth;
  for (int i = 0; i < 12; ++i) {
    const Pose3 body = testing::BodyPose(ox, oy, i * M_PI / 6);
    ASSERT_TRUE(n->PushPose(i, body).ok());
    s.RenderDepth(testing::CameraPose(body), k, 640, 480, 10.0, &depth);
    DepthFrame f;
    f.stamp = i;
    f.image = {depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres};
    f.intrinsics = k;
    ASSERT_TRUE(n->PushDepth(f).ok());
  }
  const auto occ = Layer(*n, MapWindow::kLocal, map::Layer::kOccupancy);
  int occupied = 0;
  for (uint8_t v : occ) occupied += v != 0;
  // The room's wall perimeter inside the depth range: 2 * (6 + 4) m = 400 cells at least.
  EXPECT_GT(occupied, 380);
  std::vector<frontier::Frontier> f;
  ASSERT_TRUE(n->ExtractFrontiers(&f).ok());
  EXPECT_TRUE(f.empty());                         // a closed room
  EXPECT_LT(n->map_memory_bytes(), 40u * 4096u);  // ~12 m x 12 m of tiles at most
}

}  // namespace
}  // namespace intentnav::runtime
