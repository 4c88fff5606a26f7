#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "intentnav/map/cell_flags.h"
#include "intentnav/render/bev_renderer.h"

namespace intentnav::render {
namespace {

cv::Vec3b At(const cv::Mat& img, int r, int c) { return img.at<cv::Vec3b>(r, c); }
cv::Vec3b Rgb(int r, int g, int b) { return cv::Vec3b(r, g, b); }

TEST(BevRenderer, DrawsEveryElementInItsPromptColour) {
  const int n = 448;
  std::vector<uint8_t> flags(n * n, 0);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < 300; ++c) flags[r * n + c] = map::kExplored;
    flags[r * n + 300] = map::kExplored | map::kOccupied;
  }
  BevScene s;
  s.flags = flags.data();
  s.agent = {224, 224};
  s.agent_yaw = 0.0;  // east
  s.trajectory = {{224, 100}, {224, 200}};
  s.frontiers = {{100, 100}};
  s.target = PixelPosition{224, 350};
  BevRenderer r;
  cv::Mat img;
  ASSERT_TRUE(r.Render(s, &img).ok());
  ASSERT_EQ(img.rows, n);
  EXPECT_EQ(At(img, 10, 10), Rgb(255, 255, 255));   // free
  EXPECT_EQ(At(img, 10, 300), Rgb(0, 0, 0));        // occupied
  EXPECT_EQ(At(img, 10, 400), Rgb(128, 128, 128));  // unexplored
  EXPECT_EQ(At(img, 100, 100), Rgb(0, 200, 0));     // frontier dot
  EXPECT_EQ(At(img, 103, 100), Rgb(0, 200, 0));     // radius 4
  EXPECT_EQ(At(img, 224, 350), Rgb(255, 140, 0));   // target dot
  EXPECT_EQ(At(img, 224, 150), Rgb(0, 0, 255));     // trajectory
  EXPECT_EQ(At(img, 224, 230), Rgb(255, 0, 0));     // heading arrow points east
  EXPECT_NE(At(img, 224, 218), Rgb(255, 0, 0));     // ... not west
  // Field-of-view edge at +39.5 deg, 30 px out.
  const double e = 0.5 * 1.3788101;
  const int er = static_cast<int>(std::lround(224 - 30 * std::sin(e)));
  const int ec = static_cast<int>(std::lround(224 + 30 * std::cos(e)));
  bool yellow = false;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) yellow |= At(img, er + dr, ec + dc) == Rgb(255, 255, 0);
  }
  EXPECT_TRUE(yellow);
  // Nothing yellow behind the robot.
  EXPECT_NE(At(img, 224, 194), Rgb(255, 255, 0));
  ASSERT_TRUE(SaveBevPng(img, "/tmp/intentnav_bev_test.png").ok());
  std::remove("/tmp/intentnav_bev_test.png");
}

TEST(BevRenderer, BadInput) {
  BevRenderer r;
  cv::Mat img;
  BevScene s;
  EXPECT_EQ(r.Render(s, &img).code(), StatusCode::kNullArgument);
  std::vector<uint8_t> flags(16, 0);
  s.flags = flags.data();
  s.size = 4;
  s.agent = {NAN, 0};
  EXPECT_EQ(r.Render(s, &img).code(), StatusCode::kNonFinite);
  s.agent = {1, 1};
  s.frontiers = {{INFINITY, 0}};
  EXPECT_EQ(r.Render(s, &img).code(), StatusCode::kNonFinite);
  s.frontiers.clear();
  s.size = 0;
  EXPECT_EQ(r.Render(s, &img).code(), StatusCode::kSizeMismatch);
  EXPECT_EQ(SaveBevPng(cv::Mat(), "/tmp/x.png").code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace intentnav::render
