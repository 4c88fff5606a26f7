// The image preprocessing of the learned selector, shared by the labeling tool (which writes
// the training corpus) and the selector (which runs the exported model), so training and
// inference see the same pixels: the 448 x 448 BEV render and each ego memory frame are
// area-resized to small squares, RGB, 8 bits, row-major HWC.
#pragma once

#include <opencv2/core.hpp>

#include "intentnav/core/status.h"

namespace intentnav::policy {

struct LearnedInputSizes {
  int bev = 64;  // px, square
  int ego = 32;  // px, square (the 4:3 memory frame is squashed, not cropped)
};

// `rgb`: CV_8UC3, non-empty. `out`: a continuous CV_8UC3 `size` x `size` image.
Status PrepareBevInput(const cv::Mat& rgb, int size, cv::Mat* out);
Status PrepareEgoInput(const cv::Mat& rgb, int size, cv::Mat* out);

}  // namespace intentnav::policy
