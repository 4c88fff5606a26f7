#include "intentnav/policy/learned_inputs.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace intentnav::policy {

static Status PrepareSquare(const cv::Mat& rgb, int size, const char* what, cv::Mat* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "output image is NULL");
  if (size < 4 || size > 1024) {
    return Status(StatusCode::kInvalidArgument,
                  std::string(what) + " input size must be in [4, 1024]");
  }
  if (rgb.empty() || rgb.type() != CV_8UC3) {
    return Status(StatusCode::kUnsupportedEncoding,
                  std::string(what) + " image must be non-empty 8-bit, 3-channel RGB");
  }
  cv::Mat resized;
  cv::resize(rgb, resized, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  *out = resized.isContinuous() ? resized : resized.clone();
  return Status::Ok();
}

Status PrepareBevInput(const cv::Mat& rgb, int size, cv::Mat* out) {
  return PrepareSquare(rgb, size, "BEV", out);
}

Status PrepareEgoInput(const cv::Mat& rgb, int size, cv::Mat* out) {
  return PrepareSquare(rgb, size, "ego", out);
}

double PathFeature(const SelectorCandidate& c, const Eigen::Vector2d& agent) {
  const double euclid = (c.world - agent).norm();
  if (!std::isfinite(c.geodesic) || !(euclid > kPathEpsilon)) return c.feature[0];
  return c.feature[0] * std::clamp(c.geodesic / euclid, 0.0, kMaxDetour);
}

double VisitFeature(const SelectorCandidate& c) {
  if (!std::isfinite(c.trajectory_distance)) return 1.0;
  return std::clamp(c.trajectory_distance / kVisitScale, 0.0, 1.0);
}

}  // namespace intentnav::policy
