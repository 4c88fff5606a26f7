// Robot-footprint collision checks on the BEV flag grid. The footprint is a box or a
// cylinder extruded to `height`; every blocked cell is a full r x r square extruded to the same
// height, so the FCL test (3D) answers the planar question. Only the blocked cells inside the
// footprint's bounding box are handed to FCL, never the whole map.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "intentnav/core/status.h"
#include "intentnav/map/grid_geometry.h"

namespace intentnav::planning {

enum class FootprintShape { kBox = 0, kCylinder = 1 };

struct FootprintOptions {
  FootprintShape shape = FootprintShape::kCylinder;
  double length = 0.5;   // m along body x (box)
  double width = 0.4;    // m along body y (box)
  double radius = 0.18;  // m (cylinder)
  double height = 0.5;   // m (extrusion; the check is planar)
  double margin = 0.0;   // m added on every side (a box stays a box: its corners stay square)
};

class FootprintChecker {
 public:
  explicit FootprintChecker(const FootprintOptions& options = {});

  // Finite, positive sizes (those of the chosen shape, and height), margin >= 0; every failure
  // is kInvalidArgument naming the field.
  static Status Validate(const FootprintOptions& options);

  // flags: window.rows x window.cols bytes of map CellFlag bits (map::kOccupied = occupied).
  // unknown_is_obstacle: cells without map::kExplored also collide. The flags are copied.
  // Invalid constructor options are reported here (kInvalidArgument), and nothing changes.
  Status SetMap(const uint8_t* flags, const map::CellRect& window, double resolution,
                bool unknown_is_obstacle = false);

  // Whether the footprint at world (x, y) with body yaw (rad) overlaps an occupied cell (an
  // occupied cell is the full r x r square). Outside the map window counts as free. Shapes that
  // only touch may go either way (FCL's tolerance); kNotReady before a successful SetMap.
  Status Collides(const Eigen::Vector2d& position, double yaw, bool* collides) const;

  // Index of the first pose of a polyline that collides, yaw taken along the segment direction
  // (the last point uses the previous segment's yaw); -1 when the whole path is free. Points
  // between vertices are sampled every `step` metres (default resolution / 2). The index is
  // that of the vertex at or before the first colliding sample: a sample strictly inside
  // segment i (or vertex i itself) gives i. Vertex i is checked both with the incoming and the
  // outgoing yaw (the turn in place between them is not swept). Zero-length segments keep the
  // neighbouring yaw; a single point uses yaw 0. An empty path is free.
  Status FirstCollision(const std::vector<Eigen::Vector2d>& path, int* index,
                        double step = 0.0) const;

  const FootprintOptions& options() const { return options_; }
  bool ready() const { return shapes_ != nullptr; }

 private:
  struct Shapes;  // FCL geometry, kept out of the public header

  bool CollidesUnchecked(const Eigen::Vector2d& position, double yaw) const;

  FootprintOptions options_;
  std::shared_ptr<const Shapes> shapes_;  // immutable once built, so copies share it
  std::vector<uint8_t> blocked_;          // 1 where a cell counts as an obstacle
  map::CellRect window_;
  double resolution_ = 0.0;
};

}  // namespace intentnav::planning
