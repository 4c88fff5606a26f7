// The C API's output-buffer convention (capi/src/output_buffer.h) on its own: size queries,
// NULL with a capacity, too small (with both sizes in the message and nothing written),
// struct-size-limited copies and tightly packed images.
#include "output_buffer.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <vector>

#include "intentnav/intentnav.h"

namespace intentnav::capi {
namespace {

TEST(OutputBuffer, NullWithCapacityIsRefusedNullWithZeroIsASizeQuery) {
  EXPECT_TRUE(CheckOutputBuffer(nullptr, 0, "xy").ok());
  const Status s = CheckOutputBuffer(nullptr, 4, "xy");
  EXPECT_EQ(s.code(), StatusCode::kNullArgument);
  EXPECT_EQ(s.message(), "xy is NULL with a non-zero capacity");
  int32_t buffer[2];
  EXPECT_TRUE(CheckOutputBuffer(buffer, 2, "xy").ok());
  EXPECT_TRUE(CheckOutputBuffer(buffer, 0, "xy").ok());  // too small is the copy's business
}

TEST(OutputBuffer, CapacityMessageNamesBothSizes) {
  EXPECT_TRUE(CheckCapacity(5, 5, "cells").ok());
  EXPECT_TRUE(CheckCapacity(6, 5, "cells").ok());
  const Status s = CheckCapacity(4, 5, "cells");
  EXPECT_EQ(s.code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(s.message(), "capacity 4 is below the 5 cells");
  EXPECT_EQ(CheckCapacity(9, 12, "of the 2 x 2 RGB BEV", " bytes").message(),
            "capacity 9 bytes is below the 12 of the 2 x 2 RGB BEV");
}

TEST(OutputBuffer, CopyToCallerCopiesOnlyWhenTheBufferFits) {
  int calls = 0;
  const auto copy = [&] { ++calls; };
  int32_t buffer[4] = {7, 7, 7, 7};
  EXPECT_TRUE(CopyToCaller(nullptr, 0, 3, "points", copy).ok());  // size query
  EXPECT_EQ(calls, 0);
  const Status small = CopyToCaller(buffer, 2, 3, "points", copy);
  EXPECT_EQ(small.code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(small.message(), "capacity 2 is below the 3 points");
  EXPECT_EQ(calls, 0);
  EXPECT_TRUE(CopyToCaller(buffer, 3, 3, "points", copy).ok());
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(CopyToCaller(buffer, 4, 0, "points", copy).ok());  // nothing to copy is fine
  EXPECT_EQ(calls, 2);
}

TEST(OutputBuffer, CopyOutWritesAtMostTheCallersStructSize) {
  struct {
    intentnav_map_stats stats;
    unsigned char future[8];
  } bigger;
  std::memset(&bigger, 0x77, sizeof bigger);
  bigger.stats.struct_size = sizeof bigger;
  intentnav_map_stats v{};
  v.struct_size = 1234;  // ours is replaced by the caller's
  v.memory_bytes = 42;
  v.tiles = 3;
  CopyOut(&bigger.stats, v);
  EXPECT_EQ(bigger.stats.struct_size, sizeof bigger);
  EXPECT_EQ(bigger.stats.memory_bytes, 42u);
  EXPECT_EQ(bigger.stats.tiles, 3u);
  EXPECT_EQ(bigger.future[7], 0x77);  // beyond our struct: untouched

  // A caller whose struct ends after tiles gets only that prefix.
  intentnav_map_stats older;
  std::memset(&older, 0x5a, sizeof older);
  older.struct_size =
      static_cast<uint32_t>(offsetof(intentnav_map_stats, tiles) + sizeof(older.tiles));
  CopyOut(&older, v);
  EXPECT_EQ(older.struct_size, offsetof(intentnav_map_stats, tiles) + sizeof(older.tiles));
  EXPECT_EQ(older.tiles, 3u);
  EXPECT_EQ(older.memory_bytes, UINT64_C(0x5a5a5a5a5a5a5a5a));
}

TEST(OutputBuffer, CopyOutArrayUsesTheCallersElementSize) {
  struct Wider {
    intentnav_frontier f;
    unsigned char future[8];
  };
  std::vector<Wider> out(3);
  std::memset(out.data(), 0x77, out.size() * sizeof(Wider));
  out[0].f.struct_size = sizeof(Wider);
  std::vector<intentnav_frontier> values(2);
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] = intentnav_frontier{};
    values[i].x = static_cast<double>(i) + 0.5;
    values[i].size_cells = static_cast<uint32_t>(10 + i);
  }
  CopyOutArray(&out[0].f, values);
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(out[i].f.struct_size, sizeof(Wider));
    EXPECT_EQ(out[i].f.x, static_cast<double>(i) + 0.5);
    EXPECT_EQ(out[i].f.size_cells, 10 + i);
    EXPECT_EQ(out[i].future[0], 0x77);
  }
  EXPECT_EQ(out[2].f.struct_size, 0x77777777u);  // one past the values: untouched
}

TEST(OutputBuffer, ImagesAreSizedThenCopiedTightlyPacked) {
  int32_t w = 0, h = 0;
  EXPECT_EQ(CheckImageOutput(nullptr, 0, nullptr, &h).code(), StatusCode::kNullArgument);
  EXPECT_EQ(CheckImageOutput(nullptr, 0, &w, nullptr).code(), StatusCode::kNullArgument);
  EXPECT_EQ(CheckImageOutput(nullptr, 10, &w, &h).message(),
            "rgb is NULL with a non-zero capacity");
  EXPECT_TRUE(CheckImageOutput(nullptr, 0, &w, &h).ok());

  // A 3 x 2 view into a wider image, so its rows are not contiguous.
  cv::Mat wide(2, 5, CV_8UC3);
  for (int r = 0; r < wide.rows; ++r) {
    for (int c = 0; c < wide.cols; ++c) {
      wide.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uint8_t>(r), static_cast<uint8_t>(c), 9);
    }
  }
  const cv::Mat image = wide(cv::Rect(1, 0, 3, 2));
  EXPECT_TRUE(CopyImageToCaller(image, "BEV", nullptr, 0, &w, &h).ok());
  EXPECT_EQ(w, 3);
  EXPECT_EQ(h, 2);
  std::vector<uint8_t> rgb(18, 0xee);
  w = h = 0;
  const Status small = CopyImageToCaller(image, "BEV", rgb.data(), 17, &w, &h);
  EXPECT_EQ(small.code(), StatusCode::kBufferTooSmall);
  EXPECT_EQ(small.message(), "capacity 17 bytes is below the 18 of the 3 x 2 RGB BEV");
  EXPECT_EQ(w, 3);  // the size is reported even when the buffer is too small
  EXPECT_EQ(rgb[0], 0xee);
  ASSERT_TRUE(CopyImageToCaller(image, "BEV", rgb.data(), rgb.size(), &w, &h).ok());
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) {
      const uint8_t* p = &rgb[static_cast<std::size_t>((r * 3 + c) * 3)];
      EXPECT_EQ(p[0], r);
      EXPECT_EQ(p[1], c + 1);
      EXPECT_EQ(p[2], 9);
    }
  }
  const cv::Mat gray(2, 2, CV_8UC1);
  EXPECT_EQ(CopyImageToCaller(gray, "BEV", rgb.data(), rgb.size(), &w, &h).code(),
            StatusCode::kInternal);
}

}  // namespace
}  // namespace intentnav::capi
