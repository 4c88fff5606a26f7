// The bird's-eye-view map: occupancy, explored and trajectory layers in an unbounded tiled
// grid, plus the current agent footprint. Integrators write into it through dense
// working windows (read, modify, MergeOr); consumers read dense crops.
#pragma once

#include <cstdint>
#include <vector>

#include "intentnav/core/pose.h"
#include "intentnav/map/cell_flags.h"
#include "intentnav/map/grid_geometry.h"
#include "intentnav/map/tiled_grid.h"

namespace intentnav::map {

struct BevMapOptions {
  double resolution = 0.05;              // m per cell (paper appendix A)
  int32_t local_window = 448;            // cells; the policy's egocentric crop (22.4 m)
  int32_t global_window = 1344;          // cells; the global frontier window (67.2 m)
  double robot_radius = 0.18;            // m; footprint disc (Habitat agent radius)
  bool footprint_marks_explored = true;  // the robot stands on floor it has observed
  double trajectory_max_gap = 1.0;  // m; longer pose jumps are not joined by a trajectory segment
};

class BevMap {
 public:
  explicit BevMap(const BevMapOptions& options = {});

  const BevMapOptions& options() const { return options_; }
  const GridGeometry& geometry() const { return geometry_; }
  TiledGrid& grid() { return grid_; }
  const TiledGrid& grid() const { return grid_; }

  // Moves the agent: updates the current footprint and stamps the trajectory layer along
  // the segment from the previous pose (footprint cells also become explored).
  void UpdateAgent(const Pose3& body_pose);
  bool has_agent() const { return has_agent_; }
  const Pose3& agent_pose() const { return agent_pose_; }
  CellIndex agent_cell() const;

  // The 448-cell crop centred on the agent cell (agent at (size/2, size/2)).
  CellRect LocalWindow() const;
  // The 1344-cell global window: centred on the first agent cell, shifted in whole steps of
  // a sixth of its size when the agent drifts, so it is stable and always contains the agent.
  CellRect GlobalWindow() const;

  // Reads one layer of `rect` as 0 / 255 into dst (row-major, `stride` bytes per row).
  void ReadLayer(const CellRect& rect, Layer layer, uint8_t* dst, std::size_t stride) const;
  // Raw flags (CellFlag bits) of `rect`.
  void ReadFlags(const CellRect& rect, uint8_t* dst, std::size_t stride) const {
    grid_.Read(rect, dst, stride);
  }

  void Clear();

 private:
  CellRect DiscBounds(double x, double y) const;
  bool InDisc(double x, double y, CellIndex cell) const;
  void StampDisc(double x, double y, uint8_t flags);

  BevMapOptions options_;
  GridGeometry geometry_;
  TiledGrid grid_;
  bool has_agent_ = false;
  Pose3 agent_pose_ = Pose3::Identity();
  CellIndex anchor_{};
  std::vector<uint8_t> disc_scratch_;
};

}  // namespace intentnav::map
