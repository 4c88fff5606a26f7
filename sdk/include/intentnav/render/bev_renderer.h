// The BEV image the policy sees, drawn exactly as the prompt describes it (appendix G): free
// space white, occupied black, unexplored gray, frontier candidates green dots, robot
// pose/heading red arrow, past trajectory blue line, camera field of view yellow cone,
// detected goal orange dot; candidate IDs optionally written next to their dots.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intentnav/candidates/geometry_feature.h"
#include "intentnav/core/status.h"

namespace intentnav::render {

using candidates::PixelPosition;

struct BevStyle {
  cv::Vec3b free{255, 255, 255};
  cv::Vec3b occupied{0, 0, 0};
  cv::Vec3b unexplored{128, 128, 128};
  cv::Scalar frontier{0, 200, 0};  // RGB order throughout (the image is RGB)
  cv::Scalar robot{255, 0, 0};
  cv::Scalar trajectory{0, 0, 255};
  cv::Scalar fov{255, 255, 0};
  cv::Scalar target{255, 140, 0};
  int dot_radius = 4;       // px
  int arrow_length = 12;    // px
  double fov_range = 40.0;  // px of the cone's sides (2 m at 0.05 m)
};

struct BevScene {
  const uint8_t* flags = nullptr;  // size x size CellFlag bits (map::kOccupied, map::kExplored)
  int size = 448;                  // crop width and height, px
  PixelPosition agent;             // px (row, col)
  double agent_yaw = 0.0;          // rad, world yaw (north-up image)
  double camera_hfov = 1.3788101;  // rad (79 deg)
  double camera_yaw_offset = 0.0;  // rad, camera relative to the body
  std::vector<PixelPosition> trajectory;  // polyline, oldest first
  std::vector<PixelPosition> frontiers;   // candidate order
  std::optional<PixelPosition> target;    // the accepted target (last candidate)
  bool draw_ids = false;
};

class BevRenderer {
 public:
  explicit BevRenderer(const BevStyle& style = {}) : style_(style) {}
  // Renders into `out` (CV_8UC3, RGB, size x size; reallocated only when the size changes).
  Status Render(const BevScene& scene, cv::Mat* out) const;

 private:
  BevStyle style_;
};

// Writes an RGB render as PNG.
Status SaveBevPng(const cv::Mat& rgb, const std::string& path);

}  // namespace intentnav::render
