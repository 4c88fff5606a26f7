// The ObjectNav goal categories, in one table: the navigator's accepted goals
// (TargetOptions::categories), the simulator's houses and the training corpus all use these
// names in this order. The order is part of the results: the learned model's model.json
// lists its categories in it (the corpus's goal ids are indices into it) and the simulator's
// semantic ids follow it, so entries are only ever appended.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace intentnav::target {

// HM3D's 6 and MP3D's 21 ObjectNav categories (the HM3D 6 are among the MP3D 21).
inline constexpr std::array<const char*, 21> kObjectNavCategories = {
    "chair",   "table",      "picture",       "cabinet",
    "cushion", "sofa",       "bed",           "chest_of_drawers",
    "plant",   "sink",       "toilet",        "stool",
    "towel",   "tv_monitor", "shower",        "bathtub",
    "counter", "fireplace",  "gym_equipment", "seating",
    "clothes"};

// HM3D's 6 ObjectNav goal categories, in HM3D's order.
inline constexpr std::array<const char*, 6> kHm3dGoalCategories = {"chair",  "bed",        "plant",
                                                                   "toilet", "tv_monitor", "sofa"};

// kObjectNavCategories as strings.
inline std::vector<std::string> ObjectNavCategoryNames() {
  return {kObjectNavCategories.begin(), kObjectNavCategories.end()};
}

}  // namespace intentnav::target
