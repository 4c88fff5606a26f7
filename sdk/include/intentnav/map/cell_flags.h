// Per-cell bit layers stored in the tiled grid. Occupancy and explored are the paper's two
// binary layers; trajectory accumulates visited footprints. The current footprint is not
// stored: it is rasterised from the agent pose when a layer is read.
#pragma once

#include <cstdint>

namespace intentnav::map {

enum CellFlag : uint8_t {
  kOccupied = 1u << 0,
  kExplored = 1u << 1,
  kTrajectory = 1u << 2,
};

enum class Layer : int { kOccupancy = 0, kExplored = 1, kFootprint = 2, kTrajectory = 3 };

}  // namespace intentnav::map
