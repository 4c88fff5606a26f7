#include "intentnav/candidates/geometry_feature.h"

#include <cmath>

#include "intentnav/core/pose.h"

namespace intentnav::candidates {

Status ComputeGeometryFeature(const PixelPosition& candidate, const PixelPosition& agent,
                              double agent_yaw, double crop_width, GeometryFeature* out) {
  if (out == nullptr) return Status(StatusCode::kNullArgument, "geometry feature output is NULL");
  if (!std::isfinite(candidate.row) || !std::isfinite(candidate.col) || !std::isfinite(agent.row) ||
      !std::isfinite(agent.col) || !std::isfinite(agent_yaw) || !std::isfinite(crop_width)) {
    return Status(StatusCode::kNonFinite, "geometry feature input is not finite");
  }
  if (crop_width <= 0.0) return Status(StatusCode::kInvalidArgument, "crop width must be positive");
  const double drow = candidate.row - agent.row, dcol = candidate.col - agent.col;
  const double theta = WrapAngle(std::atan2(-drow, dcol) - agent_yaw);
  *out = {std::hypot(drow, dcol) / crop_width, std::sin(theta), std::cos(theta)};
  return Status::Ok();
}

}  // namespace intentnav::candidates
