#include <gtest/gtest.h>

#include <cmath>

#include "intentnav/runtime/panorama_reprojection.h"

namespace intentnav::runtime {
namespace {

// Panorama whose colour encodes direction: red = azimuth bin (CCW from forward, 10 deg bins),
// green = elevation bin (10 deg bins, 0 at the horizon = 100).
cv::Mat DirectionPanorama(int w, int h) {
  cv::Mat p(h, w, CV_8UC3);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double az = (0.5 - (c + 0.5) / w) * 2.0 * M_PI;  // centre column = 0
      const double el = (0.5 - (r + 0.5) / h) * M_PI;
      const int az_bin = static_cast<int>(std::floor(az * 180.0 / M_PI / 10.0)) + 18;  // 0..35
      const int el_bin = static_cast<int>(std::floor(el * 180.0 / M_PI / 10.0)) + 9;   // 0..17
      p.at<cv::Vec3b>(r, c) =
          cv::Vec3b(static_cast<uint8_t>(az_bin * 7), static_cast<uint8_t>(el_bin * 14), 0);
    }
  }
  return p;
}

int AzBin(double deg) { return static_cast<int>(std::floor(deg / 10.0)) + 18; }

TEST(PanoramaReprojection, LooksWhereTheYawOffsetPoints) {
  const cv::Mat pano = DirectionPanorama(2048, 1024);
  for (double yaw_deg : {0.0, 90.0, -135.0}) {
    PanoramaReprojector r;
    PanoramaViewOptions o;
    o.yaw_offset = yaw_deg * M_PI / 180.0;
    ASSERT_TRUE(r.Configure(2048, 1024, o).ok());
    cv::Mat view;
    ASSERT_TRUE(r.Reproject(pano, &view).ok());
    ASSERT_EQ(view.cols, 640);
    ASSERT_EQ(view.rows, 480);
    // 5 deg left of and 5 deg above the optical axis (pixel (205, 285)): azimuth yaw + 5,
    // elevation + 5, both in the middle of their 10 deg bins.
    const cv::Vec3b p = view.at<cv::Vec3b>(205, 285);
    EXPECT_EQ(p[0], AzBin(yaw_deg + 5.0) * 7) << yaw_deg;
    EXPECT_EQ(p[1], 9 * 14);
    // The left edge looks 39.5 deg further CCW, the right edge 39.5 deg clockwise.
    EXPECT_EQ(view.at<cv::Vec3b>(205, 2)[0], AzBin(yaw_deg + 38.0) * 7) << yaw_deg;
    EXPECT_EQ(view.at<cv::Vec3b>(205, 637)[0], AzBin(yaw_deg - 38.0) * 7) << yaw_deg;
  }
}

TEST(PanoramaReprojection, PitchAndBadInput) {
  const cv::Mat pano = DirectionPanorama(1024, 512);
  PanoramaReprojector r;
  PanoramaViewOptions o;
  o.pitch = 25.0 * M_PI / 180.0;  // looking up: the centre sees elevation 25 deg
  ASSERT_TRUE(r.Configure(1024, 512, o).ok());
  cv::Mat view;
  ASSERT_TRUE(r.Reproject(pano, &view).ok());
  EXPECT_EQ(view.at<cv::Vec3b>(171, 300)[1], (3 + 9) * 14);  // 10 deg above the axis: 35 deg up
  EXPECT_EQ(r.Reproject(cv::Mat(10, 10, CV_8UC3), &view).code(), StatusCode::kSizeMismatch);
  EXPECT_EQ(r.Reproject(cv::Mat(512, 1024, CV_8UC1), &view).code(),
            StatusCode::kUnsupportedEncoding);
  PanoramaReprojector unconfigured;
  EXPECT_EQ(unconfigured.Reproject(pano, &view).code(), StatusCode::kNotReady);
  o.hfov = 4.0;
  EXPECT_EQ(r.Configure(1024, 512, o).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace intentnav::runtime
