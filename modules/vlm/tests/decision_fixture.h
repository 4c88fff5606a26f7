// Decisions for the VLM tests, with the navigator's own appendix G prompt (policy::BuildPrompt)
// and small deterministic images.
#pragma once

#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "intentnav/policy/prompt.h"
#include "intentnav/vlm/decision_input.h"

namespace intentnav::vlm::testing {

// n candidates (the last a target), candidate 1 without a memory frame when n > 2.
inline DecisionInput MakeDecision(int n, const std::string& goal = "chair") {
  policy::PromptInput p;
  p.goal = goal;
  p.agent_row = 32;
  p.agent_col = 32;
  p.agent_yaw_deg = 90.0;
  DecisionInput d;
  d.goal = goal;
  d.agent_yaw = 0.25;
  d.bev = cv::Mat(64, 64, CV_8UC3, cv::Scalar(200, 200, 200));
  for (int k = 0; k < n; ++k) {
    const bool target = k == n - 1 && n > 1;
    p.candidates.push_back(
        {target ? policy::CandidateType::kTarget : policy::CandidateType::kFrontier, 10 + 5 * k,
         20 + 3 * k, k});
    DecisionCandidate c;
    c.target = target;
    c.followed = k == 0;
    c.x = 1.0 + k;
    c.y = -0.5 * k;
    c.feature[0] = 0.1 * (k + 1);
    c.feature[1] = k == 0 ? 0.0 : 0.6;  // exact values: the golden file holds them
    c.feature[2] = k == 0 ? 1.0 : 0.8;
    c.geodesic = 1.5 + k;
    c.trajectory_distance = k == 0 ? NAN : 2.0 * k;
    if (!(n > 2 && k == 1)) {
      c.image = cv::Mat(24, 32, CV_8UC3, cv::Scalar(40 * k % 256, 100, 160));
    }
    d.candidates.push_back(c);
  }
  policy::Prompt prompt;
  if (policy::BuildPrompt(p, &prompt).ok()) d.prompt = prompt.text;
  return d;
}

}  // namespace intentnav::vlm::testing
