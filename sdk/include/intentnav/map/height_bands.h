// Height bands that classify world points (paper appendix A): floor evidence near h0,
// obstacle evidence above it, everything else dropped.
#pragma once

namespace intentnav::map {

struct HeightBands {
  double floor_height = 0.0;  // h0, m (world z of the floor)
  double floor_band = 0.2;    // |z - h0| <= floor_band: floor evidence (explored)
  double obstacle_top = 1.5;  // h0 + floor_band < z < h0 + obstacle_top: obstacle evidence
};

}  // namespace intentnav::map
