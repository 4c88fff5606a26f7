// Helpers shared by the C++ tests: analytic scenes rendered into the map.
#pragma once

#include <utility>
#include <vector>

#include "intentnav/map/bev_map.h"
#include "intentnav/map/depth_integrator.h"
#include "intentnav/sim/world/box_scene.h"

namespace intentnav::testing {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kHfov = 79.0 * M_PI / 180.0;
constexpr double kCameraHeight = 0.88;

inline map::PinholeIntrinsics DefaultIntrinsics() {
  return map::IntrinsicsFromHfov(kWidth, kHeight, kHfov);
}

// Body at (x, y, 0) with heading yaw; camera 0.88 m above it looking along the heading.
inline Pose3 BodyPose(double x, double y, double yaw) { return PoseFromXyzRpy(x, y, 0, 0, 0, yaw); }
inline Pose3 CameraPose(const Pose3& body) {
  return body * OpticalFrameOf(PoseFromXyzRpy(0, 0, kCameraHeight, 0, 0, 0));
}

// A 6 m x 6 m room centred on the origin with a doorway in its east wall (y in [-0.6, 0.6])
// onto a corridor that runs east to x = 12: the navigator tests' decision scene.
inline sim::BoxScene RoomWithCorridor() {
  sim::BoxScene s;
  s.AddBox({-3.1, -3.1, 0}, {3.1, -3.0, 2.6}, "wall");
  s.AddBox({-3.1, 3.0, 0}, {3.1, 3.1, 2.6}, "wall");
  s.AddBox({-3.1, -3.0, 0}, {-3.0, 3.0, 2.6}, "wall");
  s.AddBox({3.0, -3.0, 0}, {3.1, -0.6, 2.6}, "wall");
  s.AddBox({3.0, 0.6, 0}, {3.1, 3.0, 2.6}, "wall");
  s.AddBox({3.1, -0.7, 0}, {12.0, -0.6, 2.6}, "wall");
  s.AddBox({3.1, 0.6, 0}, {12.0, 0.7, 2.6}, "wall");
  s.AddBox({12.0, -0.7, 0}, {12.1, 0.7, 2.6}, "wall");
  return s;
}

// Renders the scene from `body` and integrates the frame into the map.
inline map::DepthIntegrationStats IntegrateView(const sim::BoxScene& scene, const Pose3& body,
                                                map::DepthIntegrator* integrator,
                                                map::BevMap* map) {
  std::vector<float> depth;
  const Pose3 cam = CameraPose(body);
  scene.RenderDepth(cam, DefaultIntrinsics(), kWidth, kHeight, 10.0, &depth);
  map::DepthImageView view{depth.data(), kWidth, kHeight, 0, map::DepthEncoding::kFloat32Metres};
  map::DepthIntegrationStats stats;
  map->UpdateAgent(body);
  const Status s = integrator->Integrate(view, DefaultIntrinsics(), cam, body, map, &stats);
  (void)s;
  return stats;
}

inline uint8_t FlagsAt(const map::BevMap& map, double x, double y) {
  return map.grid().Get(map.geometry().WorldToCell(x, y));
}
inline bool Occupied(const map::BevMap& m, double x, double y) {
  return FlagsAt(m, x, y) & map::kOccupied;
}
inline bool Explored(const map::BevMap& m, double x, double y) {
  return FlagsAt(m, x, y) & map::kExplored;
}

// A surface point on a cell boundary may land in either neighbour: true when the cell at
// (x, y) or one of its 4-neighbours is occupied.
inline bool FaceOccupied(const map::BevMap& m, double x, double y) {
  const map::CellIndex c = m.geometry().WorldToCell(x, y);
  for (auto [dr, dc] : {std::pair{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    if (m.grid().Get({c.row + dr, c.col + dc}) & map::kOccupied) return true;
  }
  return false;
}

// Room with inner faces at x = x0, x1 and y = y0, y1 (walls 0.1 m thick, 2.6 m high).
inline void AddRoom(sim::BoxScene* s, double x0, double y0, double x1, double y1) {
  s->AddBox({x0 - 0.1, y0 - 0.1, 0}, {x1 + 0.1, y0, 2.6}, "wall");
  s->AddBox({x0 - 0.1, y1, 0}, {x1 + 0.1, y1 + 0.1, 2.6}, "wall");
  s->AddBox({x0 - 0.1, y0, 0}, {x0, y1, 2.6}, "wall");
  s->AddBox({x1, y0, 0}, {x1 + 0.1, y1, 2.6}, "wall");
}

}  // namespace intentnav::testing
