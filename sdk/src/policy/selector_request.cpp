#include "intentnav/policy/selector_request.h"

#include <cstddef>
#include <limits>

namespace intentnav::policy {

intentnav_image_view ToImageView(const cv::Mat& rgb) {
  intentnav_image_view v{};
  if (rgb.empty() || rgb.type() != CV_8UC3) return v;
  v.data = rgb.data;
  v.width = rgb.cols;
  v.height = rgb.rows;
  v.stride_bytes = rgb.step[0];
  return v;
}

SelectorRequest::SelectorRequest(const SelectorInput& in, bool with_images) {
  const std::size_t n = in.candidates.size();
  candidates_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const SelectorCandidate& c = in.candidates[i];
    intentnav_candidate& v = candidates_[i];
    v = intentnav_candidate{};
    v.struct_size = sizeof(v);
    v.id = static_cast<int32_t>(i);
    v.type = c.type == CandidateType::kTarget ? INTENTNAV_CANDIDATE_TARGET
                                              : INTENTNAV_CANDIDATE_FRONTIER;
    v.x = c.world.x();
    v.y = c.world.y();
    v.pixel_row = v.pixel_col = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < 3; ++k) v.feature[k] = c.feature[k];
    v.geodesic = c.geodesic;
    v.followed = c.followed ? 1 : 0;
    v.trajectory_distance = c.trajectory_distance;
  }
  if (with_images) {
    images_.resize(n);
    for (std::size_t i = 0; i < n && i < in.images.size(); ++i)
      images_[i] = ToImageView(in.images[i]);
  }
  image_ids_.assign(n, 0);
  for (std::size_t i = 0; i < n && i < in.image_ids.size(); ++i) image_ids_[i] = in.image_ids[i];

  request_.struct_size = sizeof(request_);
  request_.goal = in.goal.c_str();
  request_.agent_x = in.agent.x();
  request_.agent_y = in.agent.y();
  request_.agent_yaw = in.agent_yaw;
  request_.candidate_count = n;
  request_.candidates = candidates_.data();
  request_.candidate_stride = sizeof(intentnav_candidate);
  request_.prompt = in.prompt.c_str();
  request_.prompt_length = in.prompt.size();
  request_.bev = ToImageView(in.bev);
  request_.images = with_images ? images_.data() : nullptr;
  request_.image_ids = image_ids_.data();
}

}  // namespace intentnav::policy
