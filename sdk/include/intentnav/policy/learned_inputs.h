// The image preprocessing of the learned selector, shared by the labeling tool (which writes
// the training corpus) and the selector (which runs the exported model), so training and
// inference see the same pixels: the 448 x 448 BEV render and each ego memory frame are
// area-resized to small squares, RGB, 8 bits, row-major HWC.
#pragma once

#include <opencv2/core.hpp>

#include "intentnav/core/status.h"
#include "intentnav/policy/selector.h"

namespace intentnav::policy {

struct LearnedInputSizes {
  int bev = 64;  // px, square
  int ego = 32;  // px, square (the 4:3 memory frame is squashed, not cropped)
};

// `rgb`: CV_8UC3, non-empty. `out`: a continuous CV_8UC3 `size` x `size` image.
Status PrepareBevInput(const cv::Mat& rgb, int size, cv::Mat* out);
Status PrepareEgoInput(const cv::Mat& rgb, int size, cv::Mat* out);

// The fourth geometry feature of models with "geometry_features": 4: the path length to the
// candidate on the agent's map, in the units of feature[0] (d_norm scaled by geodesic over
// straight-line distance, that ratio clipped to [0, kMaxDetour]); d_norm itself when the path
// length is unknown (NaN) or the candidate is within kPathEpsilon of the agent. Eq. 4 sees
// only straight lines, so a frontier behind a wall looks near; the planner would drive around.
// training/intentnav_training/corpus.py path_feature computes the same from the corpus.
inline constexpr double kMaxDetour = 10.0;
inline constexpr double kPathEpsilon = 1e-3;  // m
double PathFeature(const SelectorCandidate& c, const Eigen::Vector2d& agent);

// The fifth geometry feature of models with "geometry_features": 5: how far the candidate is
// from where the agent has been, trajectory_distance / kVisitScale clipped to [0, 1]; 1 when
// unknown (NaN). Near 0: a frontier in a room already walked through; 1: one only seen into.
// A person searching remembers which rooms they entered; the BEV's trajectory channel is one
// global picture, this ties it to each candidate. corpus.py visit_feature is the same.
inline constexpr double kVisitScale = 5.0;  // m
double VisitFeature(const SelectorCandidate& c);

}  // namespace intentnav::policy
