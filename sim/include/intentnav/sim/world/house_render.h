// Top-down rendering of a procedural house: rooms coloured by type, walls black, door gaps,
// objects as labelled rectangles, and a legend of the room types.
#pragma once

#include <opencv2/core.hpp>

#include "intentnav/sim/world/house.h"

namespace intentnav::sim {

// BGR image, x to the right and y up (north at the top).
cv::Mat RenderHouseTopDown(const House& house, double metres_per_pixel = 0.02);

}  // namespace intentnav::sim
