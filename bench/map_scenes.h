// Scenes shared by the mapping benchmarks, the callgrind profile driver and the map
// equivalence dump, so that the three measure and check the same frames and maps.
#pragma once

#include <cstdint>
#include <vector>

#include "intentnav/core/pose.h"
#include "intentnav/map/bev_map.h"
#include "intentnav/map/cell_flags.h"
#include "intentnav/map/depth_image.h"
#include "intentnav/map/depth_integrator.h"
#include "intentnav/sim/world/box_scene.h"

namespace intentnav::bench {

inline const map::PinholeIntrinsics kIntrinsics =
    map::IntrinsicsFromHfov(640, 480, 79.0 * M_PI / 180.0);

inline Pose3 Body(double x, double y, double yaw, double z = 0.0) {
  return PoseFromXyzRpy(x, y, z, 0, 0, yaw);
}
// The level camera 0.88 m above the body (the Habitat agent's).
inline Pose3 Camera(const Pose3& body) {
  return body * OpticalFrameOf(PoseFromXyzRpy(0, 0, 0.88, 0, 0, 0));
}

// BM_DepthFrame's frame of the apartment, as float32 metres and as uint16 millimetres.
struct DepthFrame {
  Pose3 body = Body(-1.0, -1.0, 0.3);
  std::vector<float> metres;
  std::vector<uint16_t> mm;
  map::DepthImageView View(bool millimetres) const {
    return millimetres
               ? map::DepthImageView{mm.data(), 640, 480, 0, map::DepthEncoding::kUint16Millimetres}
               : map::DepthImageView{metres.data(), 640, 480, 0,
                                     map::DepthEncoding::kFloat32Metres};
  }
};
inline DepthFrame MakeDepthFrame(const sim::BoxScene& apartment) {
  DepthFrame f;
  apartment.RenderDepth(Camera(f.body), kIntrinsics, 640, 480, 10.0, &f.metres);
  f.mm.resize(f.metres.size());
  for (std::size_t i = 0; i < f.metres.size(); ++i)
    f.mm[i] = static_cast<uint16_t>(f.metres[i] * 1000.0f);
  return f;
}

// The mapped apartment: a 12-step sweep at each of these places.
inline constexpr double kSweepStops[6][2] = {{-2.0, -1.0}, {1.0, -2.0}, {0.5, 2.0},
                                             {4.5, -1.5},  {8.0, -1.0}, {-1.0, 3.5}};

// The apartment mapped by those sweeps, the agent left at (0.5, 2.0), as after a few
// minutes of search (BM_Frontiers).
inline map::BevMap MapApartment(const sim::BoxScene& apartment) {
  map::BevMap m;
  map::DepthIntegrator integrator;
  std::vector<float> depth;
  for (const auto& p : kSweepStops) {
    for (int k = 0; k < 12; ++k) {
      const Pose3 body = Body(p[0], p[1], k * M_PI / 6);
      m.UpdateAgent(body);
      apartment.RenderDepth(Camera(body), kIntrinsics, 640, 480, 10.0, &depth);
      (void)integrator.Integrate({depth.data(), 640, 480, 0, map::DepthEncoding::kFloat32Metres},
                                 kIntrinsics, Camera(body), body, &m);
    }
  }
  m.UpdateAgent(Body(0.5, 2.0, 0.0));
  return m;
}

// The frontier worst case: a 60 m x 60 m hall explored everywhere, walls with an opening in
// the outer wall, and clutter across the middle.
inline void StampExploredHall(map::BevMap* m) {
  std::vector<uint8_t> block(1200 * 1200, map::kExplored);
  for (int i = 0; i < 1200; ++i) {
    block[i] = block[1199 * 1200 + i] = block[i * 1200] = map::kExplored | map::kOccupied;
  }
  for (int i = 0; i < 1200; i += 37) block[600 * 1200 + i] = map::kExplored | map::kOccupied;
  block[0 * 1200 + 600] = 0;
  m->grid().MergeOr({-600, -600, 1200, 1200}, block.data(), 1200);
}

}  // namespace intentnav::bench
