// Agent-centric relative geometry of a candidate (paper eq. 4), in BEV crop pixels:
// f = [|p_i - p_a| / W, sin(theta_rel), cos(theta_rel)], theta_rel = wrap(atan2(-drow, dcol)
// - psi_a). With the grid convention (rows grow southwards) atan2(-drow, dcol) is the world
// bearing, so theta_rel is the candidate's bearing relative to the agent's heading.
#pragma once

#include <array>

#include "intentnav/core/status.h"

namespace intentnav::candidates {

struct PixelPosition {
  double row = 0.0;
  double col = 0.0;
};

using GeometryFeature = std::array<double, 3>;

// crop_width: W, the local crop width in pixels (448). agent_yaw: psi_a, rad, CCW from +x.
Status ComputeGeometryFeature(const PixelPosition& candidate, const PixelPosition& agent,
                              double agent_yaw, double crop_width, GeometryFeature* out);

}  // namespace intentnav::candidates
