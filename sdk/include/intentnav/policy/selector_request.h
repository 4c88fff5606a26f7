// The C view of a selector input (intentnav_selector_request), for selectors behind the C
// boundary: the C plug-in and selector modules. The view points into this object and into
// the SelectorInput it was built from; both must outlive its use.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/intentnav.h"
#include "intentnav/policy/selector.h"

namespace intentnav::policy {

// An RGB8 image as a view (data NULL for an empty or non-CV_8UC3 image).
intentnav_image_view ToImageView(const cv::Mat& rgb);

class SelectorRequest {
 public:
  // Candidates carry what SelectorInput has (type, position, feature, geodesic, followed,
  // trajectory distance); map cell, crop pixel (NaN) and frontier size are not known here.
  // `with_images`: one view per candidate (data NULL where input.images has none).
  SelectorRequest(const SelectorInput& input, bool with_images);
  SelectorRequest(const SelectorRequest&) = delete;
  SelectorRequest& operator=(const SelectorRequest&) = delete;

  // The candidates, which a caller may enrich before use (the C plug-in adds the decision
  // record's cells).
  std::vector<intentnav_candidate>& candidates() { return candidates_; }
  const intentnav_selector_request& request() const { return request_; }

 private:
  std::vector<intentnav_candidate> candidates_;
  std::vector<intentnav_image_view> images_;
  std::vector<uint64_t> image_ids_;
  intentnav_selector_request request_{};
};

}  // namespace intentnav::policy
