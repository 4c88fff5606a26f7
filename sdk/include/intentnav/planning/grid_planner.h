// Grid planning on the BEV map: traversable cells are explored free cells farther than the
// robot radius from any occupied cell (unknown space is not traversable unless enabled), A*
// paths (8-connected, no corner cutting, octile heuristic) and geodesic distance fields
// (GeodesicField's Dijkstra on the same mask, planning/geodesic_field.h).
#pragma once

#include <vector>

#include "intentnav/core/status.h"
#include "intentnav/map/grid_geometry.h"
#include "intentnav/planning/geodesic_field.h"

namespace intentnav::planning {

struct PlannerOptions {
  double robot_radius = 0.18;        // m; obstacles are inflated by it
  bool unknown_traversable = false;  // plan through unexplored space
  bool close_explored = true;        // 3x3 closing of the explored layer (sparse far floor)
  double snap_radius = 0.5;          // m; start / goal moved to the nearest traversable cell
  // A traversable region smaller than this is a pocket (inflation slivers between nearby
  // obstacles): snapping skips it when a larger region lies within snap_radius.
  double min_region_area = 0.5;  // m^2
  // Paths keep clear of obstacles where there is room: a step onto a cell less than
  // robot_radius + clearance from an obstacle costs up to (1 + clearance_weight) times its
  // length, the extra falling linearly to 0 at that distance (the decay of ROS nav2's
  // inflation layer, linear). A path that hugs a wall at exactly the robot radius collides as
  // soon as the map or the motion is a few centimetres off. 0 (either): shortest paths.
  double clearance = 0.0;         // m beyond robot_radius
  double clearance_weight = 0.0;  // extra cost factor at the inflation edge
};

class GridPlanner {
 public:
  explicit GridPlanner(const PlannerOptions& options = {}) : options_(options) {}

  // flags: window.rows x window.cols CellFlag bits (map::kOccupied, map::kExplored).
  Status SetMap(const uint8_t* flags, const map::CellRect& window, double resolution);

  bool Traversable(map::CellIndex cell) const;
  // Nearest traversable cell within snap_radius that is not in a pocket (smaller than
  // min_region_area); the nearest pocket cell when only pockets are in reach; kNotReady
  // when there is no traversable cell.
  Status Snap(map::CellIndex cell, map::CellIndex* out) const;

  // Cheapest path (cells, start and goal included: the shortest one unless clearance is set)
  // and its length in metres; start and goal are snapped first. kNotReady when the goal
  // cannot be reached.
  Status PlanPath(map::CellIndex start, map::CellIndex goal, std::vector<map::CellIndex>* path,
                  double* length) const;

  // Geodesic distances from `source` (snapped) to every cell of the window.
  Status DistanceField(map::CellIndex source, planning::GeodesicField* field) const;

  const planning::GridMask& traversable() const { return traversable_; }

 private:
  // True when the region of `cell` holds fewer than `min_cells` cells; marks what it
  // visited in `pocket` so cells of one pocket are flooded once.
  bool InPocket(map::CellIndex cell, std::size_t min_cells, std::vector<uint8_t>* pocket) const;

  PlannerOptions options_;
  planning::GridMask traversable_;
  std::vector<float> step_factor_;  // per cell of the window; empty: every step costs its length
};

}  // namespace intentnav::planning
