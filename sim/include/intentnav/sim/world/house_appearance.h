// How a procedural house looks to the RGB camera. Appearance carries the semantic cues real
// rooms have: each room type has a characteristic floor (tiles, planks, carpet) and wall
// colour, varied per house; each object category has its own colour.
#pragma once

#include <string>
#include <vector>

#include "intentnav/sim/world/house.h"
#include "intentnav/sim/world/scene_renderer.h"

namespace intentnav::sim {

struct HouseAppearance {
  std::vector<BoxAppearance> boxes;  // one per house.scene box
  RegionMap regions;                 // rooms
};

// Category id used in semantic images: index in HouseObjectCategories() + 1; 0 otherwise.
int32_t CategoryId(const std::string& category);

HouseAppearance MakeHouseAppearance(const House& house);

}  // namespace intentnav::sim
