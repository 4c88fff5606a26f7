// One procedural house ready for closed-loop runs: the house, the agent's world grid, its
// appearance and a renderer over it. The renderer keeps per-frame scratch buffers, so a
// HouseWorld serves one thread at a time; build one per worker.
#pragma once

#include <cstdint>
#include <memory>

#include "intentnav/core/status.h"
#include "intentnav/sim/episodes/world_grid.h"
#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/house_appearance.h"
#include "intentnav/sim/world/scene_renderer.h"

namespace intentnav::sim {

class HouseWorld {
 public:
  // Generates the house of `seed` and its world grid for an agent of `body`.
  static Status Create(uint32_t seed, const AgentBody& body, std::unique_ptr<HouseWorld>* out);

  HouseWorld(const HouseWorld&) = delete;
  HouseWorld& operator=(const HouseWorld&) = delete;

  uint32_t seed() const { return house_.seed; }
  const House& house() const { return house_; }
  const WorldGrid& grid() const { return grid_; }
  SceneRenderer* renderer() { return renderer_.get(); }

 private:
  HouseWorld() = default;
  House house_;
  WorldGrid grid_;
  HouseAppearance appearance_;
  std::unique_ptr<SceneRenderer> renderer_;  // refers to house_.scene
};

}  // namespace intentnav::sim
