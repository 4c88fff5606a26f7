// Seeded procedural houses in the style of ProcTHOR: a rectangular interior on a coarse cell
// grid with corner cuts, split into rooms by constrained growth, room types by rules, doors
// so that every room is reachable, and furniture placed by object-room priors. The geometry is
// a BoxScene (walls with door gaps, object boxes with their height ranges).
//
// Seed splits (fixed; see SplitOfSeed):
//   train [0, 100000), val [100000, 100100), test [200000, 200200).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "intentnav/sim/world/box_scene.h"

namespace intentnav::sim {

enum class RoomType { kKitchen, kLivingRoom, kBedroom, kBathroom, kDiningRoom, kOffice, kHallway };
constexpr int32_t kNumRoomTypes = 7;
const char* RoomTypeName(RoomType type);

// Geometry constants of generated houses.
constexpr double kHouseWallThickness = 0.1;  // m, centred on cell boundaries
constexpr double kHouseWallHeight = 2.6;     // m (also the ceiling height)
constexpr double kDoorClearance = 0.6;       // m kept free of objects on both sides of a door

struct GridCell {
  int32_t i = 0;  // column, x in [i * cell_size, (i + 1) * cell_size]
  int32_t j = 0;  // row, y in [j * cell_size, (j + 1) * cell_size]
};

struct Room {
  RoomType type = RoomType::kBedroom;
  std::vector<GridCell> cells;  // the room is the union of these grid cells
  double area = 0.0;            // m^2, cells * cell_size^2 (nominal, to wall centre lines)
};

struct Door {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double width = 0.9;         // m, >= 0.9; open-plan connections span a whole cell edge
  bool wall_along_y = false;  // true when the wall is the line x = centre.x()
  int32_t room_a = -1;        // room indices; -1 is the exterior
  int32_t room_b = -1;
  bool open_plan = false;  // no wall at all between the two rooms along this cell edge
};

struct PlacedObject {
  std::string category;  // MP3D-style names (HM3D 6 included), plus fridge and desk
  Eigen::Vector2d min = Eigen::Vector2d::Zero();  // footprint
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  double z_min = 0.0;
  double z_max = 0.0;
  int32_t room = -1;
  int32_t instance_id = 0;  // unique in the house, from 1
};

struct House {
  uint32_t seed = 0;
  double cell_size = 2.0;  // m
  int32_t grid_width = 0;  // cells
  int32_t grid_height = 0;
  std::vector<int32_t> cell_room;  // grid_width * grid_height, row-major (j * w + i); -1 outside
  std::vector<Room> rooms;
  std::vector<Door> doors;
  std::vector<PlacedObject> objects;
  BoxScene scene{kHouseWallHeight};
  Eigen::Vector2d bounds_min = Eigen::Vector2d::Zero();  // including the outer walls
  Eigen::Vector2d bounds_max = Eigen::Vector2d::Zero();
  double total_area = 0.0;  // m^2, sum of room areas

  // Room index at a world point (x, y), or -1 outside the interior.
  int32_t RoomAt(const Eigen::Vector2d& p) const;
};

// Generates the house of a seed; the same seed gives the same house on every platform (the
// random numbers come from std::mt19937 with hand-written distributions).
House GenerateHouse(uint32_t seed);

// Object-room prior weight: 2 likely, 1 possible, 0 never.
int32_t ObjectRoomPrior(const std::string& category, RoomType room);
// All categories the generator can place.
const std::vector<std::string>& HouseObjectCategories();

enum class SeedSplit { kTrain, kVal, kTest, kNone };
constexpr uint32_t kTrainSeedBegin = 0, kTrainSeedEnd = 100000;
constexpr uint32_t kValSeedBegin = 100000, kValSeedEnd = 100100;
constexpr uint32_t kTestSeedBegin = 200000, kTestSeedEnd = 200200;
SeedSplit SplitOfSeed(uint32_t seed);
const char* SeedSplitName(SeedSplit split);

}  // namespace intentnav::sim
