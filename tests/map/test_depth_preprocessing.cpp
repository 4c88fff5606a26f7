#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "intentnav/map/depth_preprocessing.h"

namespace intentnav::map {
namespace {

TEST(DepthPreprocessing, RangeFilterDropsInvalidValues) {
  DepthFilterOptions o;
  o.max_hole_px = 0;
  o.column_completion = false;
  DepthPreprocessor p(o);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> in = {nan, inf, -inf, -1.0f, 0.0f, 0.50f, 0.51f, 2.0f, 4.9f, 4.95f};
  DepthImageView v{in.data(), static_cast<int32_t>(in.size()), 1, 0, DepthEncoding::kFloat32Metres};
  std::vector<float> out;
  p.Run(v, &out);
  const std::vector<float> expect = {0, 0, 0, 0, 0, 0, 0.51f, 2.0f, 4.9f, 0};
  EXPECT_EQ(out, expect);
}

TEST(DepthPreprocessing, Uint16MillimetresAndRowStride) {
  DepthFilterOptions o;
  o.max_hole_px = 0;
  o.column_completion = false;
  DepthPreprocessor p(o);
  // Two rows of three pixels with one padding pixel per row (stride 8 bytes).
  std::vector<uint16_t> in = {0, 510, 2000, 65535, 4900, 5000, 1234, 9};
  DepthImageView v{in.data(), 3, 2, 8, DepthEncoding::kUint16Millimetres};
  std::vector<float> out;
  p.Run(v, &out);
  ASSERT_EQ(out.size(), 6u);
  EXPECT_FLOAT_EQ(out[0], 0.0f);
  EXPECT_FLOAT_EQ(out[1], 0.51f);
  EXPECT_FLOAT_EQ(out[2], 2.0f);
  EXPECT_FLOAT_EQ(out[3], 4.9f);
  EXPECT_FLOAT_EQ(out[4], 0.0f);
  EXPECT_FLOAT_EQ(out[5], 1.234f);
}

TEST(DepthPreprocessing, FillsOnlyShortInteriorHolesWithTheNearerSide) {
  DepthFilterOptions o;
  o.max_hole_px = 2;
  DepthPreprocessor p(o);
  std::vector<float> row = {0, 2, 0, 0, 3, 0, 0, 0, 1, 0};
  p.FillSmallHoles(row.data(), 10, 1);
  const std::vector<float> expect = {0, 2, 2, 2, 3, 0, 0, 0, 1, 0};
  EXPECT_EQ(row, expect);  // edge runs and the 3-pixel run stay empty
}

// Column layout (top to bottom, rows 0..9; midpoint 5): the completion scans rows 9..5.
std::vector<float> Column(std::initializer_list<float> v) { return std::vector<float>(v); }

TEST(DepthPreprocessing, ColumnCompletionOverwritesBackgroundBelowForeground) {
  DepthPreprocessor p;
  // Rows 0-5 sky/wall, row 6 foreground leg at 2.0 m, rows 7-8 background (3.5 m, missing),
  // row 9 floor in front at 1.9 m.
  std::vector<float> c = Column({4, 4, 4, 4, 4, 4, 2.0f, 3.5f, 0.0f, 1.9f});
  p.CompleteColumns(c.data(), 1, 10);
  EXPECT_FLOAT_EQ(c[7], 2.0f);
  EXPECT_FLOAT_EQ(c[8], 2.0f);
  EXPECT_FLOAT_EQ(c[9], 1.9f);
  EXPECT_FLOAT_EQ(c[6], 2.0f);
}

TEST(DepthPreprocessing, ColumnCompletionThresholds) {
  DepthPreprocessor p;
  // Foreground too near (0.5 m <= 0.58 m): untouched.
  std::vector<float> a = Column({4, 4, 4, 4, 4, 4, 0.5f, 3.5f, 3.5f, 0.4f});
  const auto a0 = a;
  p.CompleteColumns(a.data(), 1, 10);
  EXPECT_EQ(a, a0);
  // Jump below 0.08 m: untouched.
  std::vector<float> b = Column({4, 4, 4, 4, 4, 4, 2.0f, 2.05f, 2.05f, 1.9f});
  const auto b0 = b;
  p.CompleteColumns(b.data(), 1, 10);
  EXPECT_EQ(b, b0);
  // No row below returns to the foreground depth: nothing to close, untouched.
  std::vector<float> d = Column({4, 4, 4, 4, 4, 4, 2.0f, 3.5f, 3.0f, 2.5f});
  const auto d0 = d;
  p.CompleteColumns(d.data(), 1, 10);
  EXPECT_EQ(d, d0);
  // Discontinuities in the upper half are ignored.
  std::vector<float> e = Column({4, 2.0f, 3.5f, 1.9f, 4, 4, 4, 4, 4, 4});
  const auto e0 = e;
  p.CompleteColumns(e.data(), 1, 10);
  EXPECT_EQ(e, e0);
}

TEST(DepthPreprocessing, ColumnCompletionMatchesBruteForceOnRandomColumns) {
  // The monotonic-stack search must equal the literal rule applied row by row.
  DepthPreprocessor p;
  uint32_t seed = 12345;
  auto rnd = [&seed]() {
    seed = seed * 1664525u + 1013904223u;
    return (seed >> 8) / static_cast<float>(1u << 24);
  };
  for (int trial = 0; trial < 200; ++trial) {
    const int h = 40;
    std::vector<float> col(h);
    for (float& v : col) v = rnd() < 0.15f ? 0.0f : 0.6f + 4.0f * rnd();
    std::vector<float> fast = col;
    p.CompleteColumns(fast.data(), 1, h);
    std::vector<float> slow = col;
    for (int j = h - 1; j >= h / 2; --j) {
      const float above = slow[j - 1], here = slow[j];
      if (above > 0.58f && (here <= 0.0f || above < here - 0.08f)) {
        int k = j + 1;
        while (k < h && !(slow[k] > 0.0f && slow[k] <= above)) ++k;
        if (k < h) {
          for (int r = j; r < k; ++r) slow[r] = above;
        }
      }
    }
    ASSERT_EQ(fast, slow) << "trial " << trial;
  }
}

// Straightforward references of hole filling and column completion, for images wide and
// tall enough to reach every path of the fast versions (blocks of valid pixels, columns
// that switch from the short direct search to their stack, fills that span many rows).
void ReferenceFillSmallHoles(std::vector<float>* img, int w, int h, int max_run) {
  for (int v = 0; v < h; ++v) {
    float* row = img->data() + v * w;
    for (int u = 0; u < w;) {
      if (row[u] > 0.0f) {
        ++u;
        continue;
      }
      const int start = u;
      while (u < w && row[u] <= 0.0f) ++u;
      if (start > 0 && u < w && u - start <= max_run) {
        for (int i = start; i < u; ++i) row[i] = std::min(row[start - 1], row[u]);
      }
    }
  }
}

void ReferenceCompleteColumns(std::vector<float>* img, int w, int h) {
  std::vector<float>& d = *img;
  for (int u = 0; u < w; ++u) {
    for (int j = h - 1; j >= std::max(1, h / 2); --j) {
      const float above = d[(j - 1) * w + u], here = d[j * w + u];
      if (above > 0.58f && (here <= 0.0f || above < here - 0.08f)) {
        int k = j + 1;
        while (k < h && !(d[k * w + u] > 0.0f && d[k * w + u] <= above)) ++k;
        if (k < h) {
          for (int r = j; r < k; ++r) d[r * w + u] = above;
        }
      }
    }
  }
}

TEST(DepthPreprocessing, HoleFillingAndCompletionMatchReferencesOnImages) {
  uint32_t seed = 7;
  auto rnd = [&seed]() {
    seed = seed * 1664525u + 1013904223u;
    return (seed >> 8) / static_cast<float>(1u << 24);
  };
  DepthPreprocessor p;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 37 + trial % 50, h = 30 + (trial * 7) % 90;
    std::vector<float> img(static_cast<std::size_t>(w) * h);
    const int kind = trial % 4;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        float d = 0.6f + 4.0f * rnd();                                   // kind 0: noise
        if (kind == 1) d = 0.8f + 0.03f * (h - v) + 0.01f * u;           // floor, farther upwards
        if (kind == 2) d = (v / 5) % 2 ? 4.5f : 0.7f + 0.001f * v;       // long bands: stacks
        if (kind == 3) d = (u + v) % 3 ? 1.0f + 0.05f * (h - v) : 0.9f;  // many openings
        if (rnd() < (kind == 0 ? 0.2f : 0.05f)) d = 0.0f;
        if (kind == 2 && rnd() < 0.3f) d = 0.0f;  // runs of missing rows below foreground
        img[static_cast<std::size_t>(v) * w + u] = d;
      }
    }
    std::vector<float> fast = img, slow = img;
    p.FillSmallHoles(fast.data(), w, h);
    ReferenceFillSmallHoles(&slow, w, h, DepthFilterOptions{}.max_hole_px);
    ASSERT_EQ(fast, slow) << "hole filling, trial " << trial;
    p.CompleteColumns(fast.data(), w, h);
    ReferenceCompleteColumns(&slow, w, h);
    ASSERT_EQ(fast, slow) << "completion, trial " << trial;
  }
}

}  // namespace
}  // namespace intentnav::map
