// Geodesic distance field on a navigable grid (ObjectNav convention): multi-source Dijkstra
// from the goal view-point cells, 8-connected, step cost r and diagonal cost sqrt(2)*r.
// Cells are the map's (map/grid_geometry.h): col = floor(x/r), row = floor(-y/r); the mask
// covers a window of global cells whose top-left cell is (window.row0, window.col0).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "intentnav/core/status.h"
#include "intentnav/map/grid_geometry.h"

namespace intentnav::planning {

// A row-major uint8 mask (non-zero = set) over a window of global cells.
// mask.size() must equal window.rows * window.cols.
struct GridMask {
  std::vector<uint8_t> cells;
  map::CellRect window;      // window.rows = height, window.cols = width
  double resolution = 0.05;  // m per cell
};

// Navigable mask from an occupancy mask (non-zero = occupied): a free cell is navigable iff
// the agent disc of `agent_radius` centred on the cell centre does not reach any occupied
// cell, with an occupied cell approximated by its inscribed half-cell, i.e. iff
// (d - 0.5) * r >= agent_radius, d the exact Euclidean distance in cells between the cell
// centre and the nearest occupied cell centre (cv::distanceTransform, DIST_MASK_PRECISE).
// Outside the window is not an obstacle (pad the window with occupied cells if it should be).
Status NavigableFromOccupancy(const GridMask& occupancy, double agent_radius, GridMask* navigable);

struct GeodesicFieldOptions {
  // false: a diagonal move is refused only when both cells it passes between are blocked
  // (no squeezing through a zero-width gap). true: refused when either of them is blocked.
  bool strict_corners = false;
};

// The rule for disc-shaped agents moving in straight segments: no diagonal step past a
// blocked cell's corner. Used by the planner and the simulator's episode geodesics.
inline GeodesicFieldOptions NoCornerCutting() {
  GeodesicFieldOptions o;
  o.strict_corners = true;
  return o;
}

class GeodesicField {
 public:
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();

  explicit GeodesicField(const GeodesicFieldOptions& options = {}) : options_(options) {}

  // Computes distances (m) from the nearest source cell to every cell of the window.
  // Sources are global cells; one outside the window is kIndexOutOfRange; sources on
  // blocked cells are skipped (sources_used() counts the rest; with none the field is all
  // inf). An empty source list is kInvalidArgument. On error the field is left unchanged.
  Status Compute(const GridMask& navigable, const std::vector<map::CellIndex>& sources);
  // Same with sources given as world (x, y) points (each mapped to its containing cell).
  Status ComputeFromWorld(const GridMask& navigable, const std::vector<Eigen::Vector2d>& sources);

  // Distance of the cell containing world (x, y): the cell whose centre is nearest.
  // inf outside the window, on blocked or unreachable cells, or for non-finite input.
  double DistanceAt(double x, double y) const;
  double DistanceAtCell(map::CellIndex cell) const;

  // Cells with a finite distance (1) or not (0), row-major over window().
  GridMask ReachableMask() const;

  const map::CellRect& window() const { return window_; }
  double resolution() const { return resolution_; }
  const std::vector<double>& distances() const { return dist_; }  // row-major over window()
  int32_t sources_used() const { return sources_used_; }
  bool empty() const { return dist_.empty(); }

 private:
  GeodesicFieldOptions options_;
  map::CellRect window_;
  double resolution_ = 0.05;
  std::vector<double> dist_;
  int32_t sources_used_ = 0;
};

}  // namespace intentnav::planning
