#include "intentnav/map/depth_preprocessing.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace intentnav::map {

void DepthPreprocessor::Run(const DepthImageView& image, std::vector<float>* out) {
  const int32_t w = image.width, h = image.height;
  out->resize(static_cast<std::size_t>(w) * h);
  const float lo = static_cast<float>(options_.min_range);
  const float hi = static_cast<float>(options_.max_range);
  const auto* base = static_cast<const uint8_t*>(image.data);
  if (image.encoding == DepthEncoding::kFloat32Metres) {
    const std::size_t stride = image.stride_bytes ? image.stride_bytes : 4u * w;
    for (int32_t v = 0; v < h; ++v) {
      const auto* row = reinterpret_cast<const float*>(base + v * stride);
      float* dst = out->data() + static_cast<std::size_t>(v) * w;
      // NaN fails both comparisons, so it becomes invalid too.
      for (int32_t u = 0; u < w; ++u) dst[u] = (row[u] >= lo && row[u] <= hi) ? row[u] : 0.0f;
    }
  } else {
    const std::size_t stride = image.stride_bytes ? image.stride_bytes : 2u * w;
    for (int32_t v = 0; v < h; ++v) {
      const auto* row = reinterpret_cast<const uint16_t*>(base + v * stride);
      float* dst = out->data() + static_cast<std::size_t>(v) * w;
      for (int32_t u = 0; u < w; ++u) {
        const float m = row[u] * 0.001f;
        dst[u] = (m >= lo && m <= hi) ? m : 0.0f;
      }
    }
  }
  FillSmallHoles(out->data(), w, h);
  if (options_.column_completion) CompleteColumns(out->data(), w, h);
}

namespace {

// Invalid depth is anything not > 0 (the range filter has already zeroed the rest).
inline bool Invalid(float d) { return !(d > 0.0f); }

// First u' >= u with invalid depth, or width. Most pixels are valid, so blocks of 16 are
// tested at once (a branch-free loop the compiler vectorises) before the exact scan.
inline int32_t NextInvalid(const float* row, int32_t u, int32_t width) {
  constexpr int32_t kBlock = 16;
  while (u + kBlock <= width) {
    int32_t any = 0;
    for (int32_t i = 0; i < kBlock; ++i) any |= Invalid(row[u + i]);
    if (any) break;
    u += kBlock;
  }
  while (u < width && !Invalid(row[u])) ++u;
  return u;
}

// Completion starts at pixel j when the pixel above is valid foreground and pixel j is
// missing or much farther. Bitwise operators: no branches, so a row test vectorises.
inline int32_t Opens(float above, float here, float min_fg, float min_jump) {
  return (above > min_fg) & ((here <= 0.0f) | (above < here - min_jump));
}

}  // namespace

void DepthPreprocessor::FillSmallHoles(float* depth, int32_t width, int32_t height) const {
  const int32_t max_run = options_.max_hole_px;
  if (max_run <= 0) return;
  for (int32_t v = 0; v < height; ++v) {
    float* row = depth + static_cast<std::size_t>(v) * width;
    int32_t u = 0;
    while ((u = NextInvalid(row, u, width)) < width) {
      const int32_t start = u;
      while (u < width && row[u] <= 0.0f) ++u;
      // Only interior runs bounded by valid depth on both sides; the nearer neighbour is
      // used so a filled hole never creates free space behind an edge.
      if (start > 0 && u < width && u - start <= max_run) {
        const float fill = std::min(row[start - 1], row[u]);
        std::fill(row + start, row + u, fill);
      }
    }
  }
}

void DepthPreprocessor::CompleteColumns(float* depth, int32_t width, int32_t height) {
  // Scan each column from the bottom row up to the midpoint. When the pixel above (j-1) is
  // valid foreground and much closer than pixel j, background shows through below it: find
  // the nearest row k > j with valid depth at or below d[j-1] and overwrite rows j..k-1
  // (all farther or missing) with d[j-1]. Rows are visited in memory order, all columns at
  // once, to stay cache-friendly.
  //
  // Most columns never open a completion, or find k within a few rows, so k is first looked
  // for by scanning down at most kDirectRows rows. A column whose search goes farther gets,
  // from then on, a monotonic stack of the rows below j whose depth is smaller than every
  // row between them and j (built once from the rows below, then kept up to date row by
  // row); its last entry at or below d[j-1] is the same k the scan would find. So a column
  // costs O(h log h + h * kDirectRows) whatever the scene, and typical columns cost one
  // vectorised test per row.
  constexpr int32_t kDirectRows = 16;
  const float min_fg = static_cast<float>(options_.completion_min_foreground);
  const float min_jump = static_cast<float>(options_.completion_min_jump);
  const int32_t mid = std::max(1, height / 2);
  const std::size_t cap = static_cast<std::size_t>(height - mid + 1);
  stack_.resize(cap * width);
  stack_size_.assign(width, -1);  // -1: the column has no stack yet
  tracked_.clear();
  opens_.resize(width);
  const std::size_t w = static_cast<std::size_t>(width);
  auto push = [&](int32_t u, int32_t row, float d) {
    StackEntry* st = stack_.data() + cap * u;
    int32_t& n = stack_size_[u];
    while (n > 0 && st[n - 1].depth >= d) --n;
    st[n++] = StackEntry{row, d};
  };
  for (int32_t j = height - 1; j >= mid; --j) {
    const float* above_row = depth + static_cast<std::size_t>(j - 1) * w;
    const float* row = depth + static_cast<std::size_t>(j) * w;
    uint8_t* opens = opens_.data();
    int32_t row_opens = 0;
    for (int32_t u = 0; u < width; ++u) {
      opens[u] = static_cast<uint8_t>(Opens(above_row[u], row[u], min_fg, min_jump));
      row_opens |= opens[u];
    }
    for (int32_t u = 0; row_opens && u < width; ++u) {
      if (!opens[u]) continue;
      const float above = above_row[u];
      int32_t k = -1;  // nearest row below j with valid depth <= above
      if (stack_size_[u] < 0) {
        const int32_t end = std::min(height, j + 1 + kDirectRows);
        int32_t r = j + 1;
        for (; r < end; ++r) {
          const float d = depth[static_cast<std::size_t>(r) * w + u];
          if (d > 0.0f && d <= above) break;
        }
        if (r < end) {
          k = r;
        } else if (end < height) {
          // A long search: give the column its stack of the rows below j.
          stack_size_[u] = 0;
          tracked_.push_back(u);
          for (int32_t b = height - 1; b > j; --b) {
            const float d = depth[static_cast<std::size_t>(b) * w + u];
            if (d > 0.0f) push(u, b, d);
          }
        }
      }
      int32_t& n = stack_size_[u];
      if (n >= 0) {
        // Depths strictly increase from st[0] (farthest row) to st[n-1] (nearest row):
        // the rows with depth <= above form a prefix; its last entry is the nearest.
        const StackEntry* st = stack_.data() + cap * u;
        int32_t lo = 0, hi = n;
        while (lo < hi) {
          const int32_t m = (lo + hi) / 2;
          if (st[m].depth <= above) {
            lo = m + 1;
          } else {
            hi = m;
          }
        }
        if (lo > 0) {
          k = st[lo - 1].row;
          n = lo;
        }
      }
      for (int32_t r = j; r < k; ++r) depth[static_cast<std::size_t>(r) * w + u] = above;
    }
    for (const int32_t u : tracked_) {
      const float d = row[u];
      if (d > 0.0f) push(u, j, d);
    }
  }
}

}  // namespace intentnav::map
