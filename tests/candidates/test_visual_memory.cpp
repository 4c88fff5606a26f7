#include <gtest/gtest.h>

#include <cmath>

#include "intentnav/candidates/visual_memory.h"

namespace intentnav::candidates {
namespace {

cv::Mat Frame(uint8_t r, uint8_t g, uint8_t b, int w = 640, int h = 480) {
  return cv::Mat(h, w, CV_8UC3, cv::Scalar(r, g, b));
}

TEST(VisualMemory, KeyedByHalfMetreCellsAndNeverOverwritten) {
  VisualMemory m;
  bool stored = false;
  ASSERT_TRUE(m.RememberFrontier(1.10, 2.20, Frame(200, 0, 0), 0.0, &stored).ok());
  EXPECT_TRUE(stored);
  // Same 0.5 m cell ([1.0, 1.5) x [2.0, 2.5)): the birth frame stays.
  ASSERT_TRUE(m.RememberFrontier(1.45, 2.01, Frame(0, 200, 0), 1.0, &stored).ok());
  EXPECT_FALSE(stored);
  // Next cell: a new entry.
  ASSERT_TRUE(m.RememberFrontier(1.55, 2.20, Frame(0, 0, 200), 2.0, &stored).ok());
  EXPECT_TRUE(stored);
  EXPECT_EQ(m.entries(), 2u);
  cv::Mat img;
  ASSERT_TRUE(m.FrontierImage(1.2, 2.4, &img).ok());
  EXPECT_EQ(img.cols, 224);  // downsized, aspect kept
  EXPECT_EQ(img.rows, 168);
  const cv::Vec3b px = img.at<cv::Vec3b>(80, 100);
  EXPECT_GT(px[0], 180);  // the first (red) frame, RGB order preserved through JPEG
  EXPECT_LT(px[1], 30);
  EXPECT_EQ(m.FrontierImage(5.0, 5.0, &img).code(), StatusCode::kIndexOutOfRange);
  // Negative coordinates quantise by floor: -0.1 and -0.4 share a cell, 0.1 does not.
  EXPECT_EQ(m.KeyOf(-0.1, 0.0), m.KeyOf(-0.4, 0.0));
  EXPECT_FALSE(m.KeyOf(-0.1, 0.0) == m.KeyOf(0.1, 0.0));
}

TEST(VisualMemory, BoundedByEntriesAndBytesWithLeastRecentlyUsedEviction) {
  VisualMemoryOptions o;
  o.max_entries = 3;
  VisualMemory m(o);
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(m.RememberFrontier(i * 1.0, 0, Frame(10 * i, 0, 0), i).ok());
  cv::Mat img;
  ASSERT_TRUE(m.FrontierImage(0.0, 0.0, &img).ok());  // touch the oldest
  ASSERT_TRUE(m.RememberFrontier(9.0, 0, Frame(0, 0, 0), 9).ok());
  EXPECT_EQ(m.entries(), 3u);
  EXPECT_TRUE(m.HasFrontier(0.0, 0.0));   // recently used: kept
  EXPECT_FALSE(m.HasFrontier(1.0, 0.0));  // least recently used: evicted
  // Bytes cap on a long run: memory stays under the cap whatever is pushed.
  VisualMemoryOptions b;
  b.max_bytes = 20000;
  VisualMemory small(b);
  for (int i = 0; i < 200; ++i) {
    cv::Mat noise(480, 640, CV_8UC3);
    cv::randu(noise, 0, 255);
    ASSERT_TRUE(small.RememberFrontier(i * 0.5, 0, noise, i).ok());
    EXPECT_LE(small.bytes(), b.max_bytes);
  }
  EXPECT_GT(small.entries(), 0u);
}

TEST(VisualMemory, TargetFrameIsTheFirstAndIsKept) {
  VisualMemoryOptions o;
  o.max_entries = 1;
  VisualMemory m(o);
  ASSERT_TRUE(m.RememberTarget(Frame(0, 200, 0), 1.0).ok());
  ASSERT_TRUE(m.RememberTarget(Frame(200, 0, 0), 2.0).ok());  // ignored: first frame kept
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(m.RememberFrontier(i, 0, Frame(0, 0, 0), i).ok());
  cv::Mat img;
  ASSERT_TRUE(m.TargetImage(&img).ok());
  EXPECT_GT(img.at<cv::Vec3b>(10, 10)[1], 180);
  m.ClearTarget();
  EXPECT_EQ(m.TargetImage(&img).code(), StatusCode::kIndexOutOfRange);
}

TEST(VisualMemory, BadInput) {
  VisualMemory m;
  EXPECT_EQ(m.RememberFrontier(NAN, 0, Frame(0, 0, 0), 0).code(), StatusCode::kNonFinite);
  EXPECT_EQ(m.RememberFrontier(0, 0, cv::Mat(), 0).code(), StatusCode::kUnsupportedEncoding);
  EXPECT_EQ(m.RememberFrontier(0, 0, cv::Mat(4, 4, CV_8UC1), 0).code(),
            StatusCode::kUnsupportedEncoding);
  EXPECT_EQ(m.entries(), 0u);
  EXPECT_EQ(m.FrontierImage(0, 0, nullptr).code(), StatusCode::kNullArgument);
}

}  // namespace
}  // namespace intentnav::candidates
