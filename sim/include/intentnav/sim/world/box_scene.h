// An analytic indoor scene of axis-aligned boxes on a floor plane (z = 0) under a ceiling,
// with exact ray casting. It is the ground truth of the map tests and the world of the
// mapping sample; the procedural houses of the full simulator build on it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/core/pose.h"
#include "intentnav/map/depth_image.h"

namespace intentnav::sim {

struct Box {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
  std::string label;  // "wall", "table", ...
};

struct LidarModel {
  int32_t channels = 16;  // vertical beams
  double min_elevation = -15.0 * M_PI / 180.0;
  double max_elevation = 15.0 * M_PI / 180.0;
  int32_t azimuth_steps = 1800;  // per revolution
  double max_range = 30.0;       // m
};

class BoxScene {
 public:
  explicit BoxScene(double ceiling_height = 2.6) : ceiling_(ceiling_height) {}

  void AddBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max, std::string label = "box");
  // Axis-aligned wall from (x0, y0) to (x1, y1) (x0 == x1 or y0 == y1), centred on the line.
  void AddWall(double x0, double y0, double x1, double y1, double thickness = 0.1,
               double height = 2.6);

  const std::vector<Box>& boxes() const { return boxes_; }
  double ceiling_height() const { return ceiling_; }

  // Distance along the unit ray to the first surface (boxes, floor, ceiling), or +inf.
  double Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  // True when the world point is inside any box.
  bool Inside(const Eigen::Vector3d& p) const;

  // z-depth image (metres, row-major) seen by a pinhole camera; camera_pose is world <-
  // optical frame. Rays that hit nothing within max_range read 0.
  void RenderDepth(const Pose3& camera_pose, const map::PinholeIntrinsics& k, int32_t width,
                   int32_t height, double max_range, std::vector<float>* depth) const;

  // Points (x, y, z per point) in the sensor frame of a spinning LiDAR at sensor_pose.
  void RenderLidar(const Pose3& sensor_pose, const LidarModel& model,
                   std::vector<float>* points) const;

 private:
  double ceiling_;
  std::vector<Box> boxes_;
};

// A fixed apartment of five rooms with doorways, furniture (tables with thin legs, a bed, a
// sofa, cabinets) and a corridor, about 14 m x 9 m, origin inside the living room.
BoxScene MakeApartmentScene();

}  // namespace intentnav::sim
