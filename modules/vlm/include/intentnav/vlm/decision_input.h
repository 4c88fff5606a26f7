// One decision as the VLM selector sees it: the navigator's prompt and images and the
// candidates' geometry, copied out of the C request (images wrapped, not copied).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace intentnav::vlm {

struct DecisionCandidate {
  bool target = false;
  bool followed = false;             // the frontier of the waypoint being followed
  double x = 0.0, y = 0.0;           // m, world
  double feature[3] = {0, 0, 0};     // eq. 4: d_norm, sin, cos of the bearing
  double geodesic = 0.0;             // m; NaN when unknown
  double trajectory_distance = 0.0;  // m; NaN when unknown
  cv::Mat image;                     // RGB memory frame; empty when the candidate has none
  uint64_t image_id = 0;             // the frame's identity (0: none), for the URL cache
  std::string image_url;             // the frame's data URL when already encoded (cached)
};

struct DecisionInput {
  std::string goal;
  double agent_x = 0.0, agent_y = 0.0, agent_yaw = 0.0;  // m, m, rad
  std::string prompt;                                    // appendix G, as the navigator built it
  cv::Mat bev;                                           // RGB render the prompt describes
  std::vector<DecisionCandidate> candidates;             // frontiers first, the target last
};

}  // namespace intentnav::vlm
