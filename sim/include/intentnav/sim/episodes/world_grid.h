// The agent's view of a scene as a 0.05 m grid: which cells an agent of a given height and
// radius may stand on. Collision checking, episode generation and geodesic distances all
// use this one grid (objectnav-conventions: occupancy at 0.05 m eroded by the agent radius).
#pragma once

#include "intentnav/core/status.h"
#include "intentnav/planning/geodesic_field.h"
#include "intentnav/sim/world/box_scene.h"

namespace intentnav::sim {

struct AgentBody {
  double radius = 0.18;  // m (Habitat ObjectNav)
  double height = 0.88;  // m; boxes starting below this height block the agent
};

struct WorldGrid {
  planning::GridMask occupancy;  // 255 where a blocking box covers the cell
  planning::GridMask navigable;  // 255 where the agent's disc fits
  bool Navigable(double x, double y) const;
};

// Rasterises every box with z_min < body.height over [min, max] (plus a 1 m blocked rim so
// the outside of the window is never navigable) and erodes by the radius.
Status BuildWorldGrid(const BoxScene& scene, const Eigen::Vector2d& min, const Eigen::Vector2d& max,
                      const AgentBody& body, WorldGrid* out);

}  // namespace intentnav::sim
