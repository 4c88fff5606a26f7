// Depth cleaning before back-projection (paper appendix A): range filter to
// [0.51, 4.9] m, small-hole filling, and depth-column completion, which closes the false
// free space that background depth leaves behind thin structures such as table legs.
#pragma once

#include <cstdint>
#include <vector>

#include "intentnav/map/depth_image.h"

namespace intentnav::map {

struct DepthFilterOptions {
  double min_range = 0.51;  // m
  double max_range = 4.9;   // m
  int32_t max_hole_px = 4;  // horizontal runs of missing depth up to this length are filled
  bool column_completion = true;
  double completion_min_foreground = 0.58;  // m; the closer pixel must be valid foreground
  double completion_min_jump = 0.08;        // m; depth discontinuity that flags a hole
};

class DepthPreprocessor {
 public:
  explicit DepthPreprocessor(const DepthFilterOptions& options = {}) : options_(options) {}

  // Converts to metres, sets out-of-range / non-finite pixels to 0, fills small holes and
  // completes columns. `out` is resized to width * height (row-major, tightly packed).
  void Run(const DepthImageView& image, std::vector<float>* out);

  // Exposed for tests: each stage on a tightly packed metres image (0 = invalid).
  void FillSmallHoles(float* depth, int32_t width, int32_t height) const;
  void CompleteColumns(float* depth, int32_t width, int32_t height);

 private:
  struct StackEntry {
    int32_t row;
    float depth;
  };
  DepthFilterOptions options_;
  std::vector<StackEntry> stack_;    // one stack of (height/2 + 1) entries per column
  std::vector<int32_t> stack_size_;  // -1 for a column without a stack (CompleteColumns)
  std::vector<int32_t> tracked_;     // the columns with a stack
  std::vector<uint8_t> opens_;       // one row: where completion starts
};

}  // namespace intentnav::map
