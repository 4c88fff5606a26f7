#include "intentnav/render/bev_renderer.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "intentnav/codec/png_codec.h"
#include "intentnav/map/cell_flags.h"

namespace intentnav::render {
namespace {

cv::Point ToPoint(const PixelPosition& p) {
  return cv::Point(static_cast<int>(std::lround(p.col)), static_cast<int>(std::lround(p.row)));
}

bool Finite(const PixelPosition& p) { return std::isfinite(p.row) && std::isfinite(p.col); }

// Image point at `length` px from `from` along world yaw (north-up: row grows southwards).
cv::Point Along(const PixelPosition& from, double yaw, double length) {
  return ToPoint({from.row - length * std::sin(yaw), from.col + length * std::cos(yaw)});
}

}  // namespace

Status BevRenderer::Render(const BevScene& s, cv::Mat* out) const {
  if (out == nullptr || s.flags == nullptr)
    return Status(StatusCode::kNullArgument, "BEV flags or output is NULL");
  if (s.size <= 0 || s.size > 8192)
    return Status(StatusCode::kSizeMismatch, "BEV size must be in 1..8192");
  if (!Finite(s.agent) || !std::isfinite(s.agent_yaw) || !std::isfinite(s.camera_hfov) ||
      !std::isfinite(s.camera_yaw_offset)) {
    return Status(StatusCode::kNonFinite, "BEV agent pose or camera is not finite");
  }
  for (const auto& p : s.frontiers) {
    if (!Finite(p)) return Status(StatusCode::kNonFinite, "a frontier position is not finite");
  }
  for (const auto& p : s.trajectory) {
    if (!Finite(p)) return Status(StatusCode::kNonFinite, "a trajectory point is not finite");
  }
  if (s.target && !Finite(*s.target))
    return Status(StatusCode::kNonFinite, "target position is not finite");

  out->create(s.size, s.size, CV_8UC3);
  // Base layers through a 256-entry lookup of the flag byte.
  cv::Vec3b lut[256];
  for (int f = 0; f < 256; ++f) {
    lut[f] = (f & map::kOccupied)   ? style_.occupied
             : (f & map::kExplored) ? style_.free
                                    : style_.unexplored;
  }
  for (int r = 0; r < s.size; ++r) {
    const uint8_t* in = s.flags + static_cast<std::size_t>(r) * s.size;
    cv::Vec3b* px = out->ptr<cv::Vec3b>(r);
    for (int c = 0; c < s.size; ++c) px[c] = lut[in[c]];
  }
  // Overlays, back to front: trajectory, field of view, frontiers, target, robot.
  if (s.trajectory.size() >= 2) {
    std::vector<cv::Point> line;
    line.reserve(s.trajectory.size());
    for (const auto& p : s.trajectory) line.push_back(ToPoint(p));
    cv::polylines(*out, line, false, style_.trajectory, 1, cv::LINE_8);
  }
  const double cam = s.agent_yaw + s.camera_yaw_offset;
  const double half = 0.5 * s.camera_hfov;
  const cv::Point a = ToPoint(s.agent);
  cv::line(*out, a, Along(s.agent, cam + half, style_.fov_range), style_.fov, 1, cv::LINE_8);
  cv::line(*out, a, Along(s.agent, cam - half, style_.fov_range), style_.fov, 1, cv::LINE_8);
  // Arc: OpenCV angles are clockwise in image coordinates, i.e. -yaw.
  cv::ellipse(
      *out, a, cv::Size(static_cast<int>(style_.fov_range), static_cast<int>(style_.fov_range)),
      0.0, -(cam + half) * 180.0 / M_PI, -(cam - half) * 180.0 / M_PI, style_.fov, 1, cv::LINE_8);
  for (std::size_t k = 0; k < s.frontiers.size(); ++k) {
    const cv::Point p = ToPoint(s.frontiers[k]);
    cv::circle(*out, p, style_.dot_radius, style_.frontier, cv::FILLED, cv::LINE_8);
    if (s.draw_ids) {
      cv::putText(*out, std::to_string(k), p + cv::Point(5, -5), cv::FONT_HERSHEY_PLAIN, 0.8,
                  style_.frontier, 1, cv::LINE_8);
    }
  }
  if (s.target) {
    const cv::Point p = ToPoint(*s.target);
    cv::circle(*out, p, style_.dot_radius, style_.target, cv::FILLED, cv::LINE_8);
    if (s.draw_ids) {
      cv::putText(*out, std::to_string(s.frontiers.size()), p + cv::Point(5, -5),
                  cv::FONT_HERSHEY_PLAIN, 0.8, style_.target, 1, cv::LINE_8);
    }
  }
  cv::arrowedLine(*out, a, Along(s.agent, s.agent_yaw, style_.arrow_length), style_.robot, 2,
                  cv::LINE_8, 0, 0.45);
  return Status::Ok();
}

Status SaveBevPng(const cv::Mat& rgb, const std::string& path) {
  if (rgb.empty() || rgb.type() != CV_8UC3)
    return Status(StatusCode::kInvalidArgument, "BEV image is not 8-bit RGB");
  // The file cv::imwrite wrote from the BGR image (codec/png_codec.h).
  return codec::WritePngFile(rgb, codec::ChannelOrder::kRgb, path);
}

}  // namespace intentnav::render
