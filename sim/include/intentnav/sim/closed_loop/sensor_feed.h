// One sensor cycle of the synthetic robot: render RGB-D + semantics at the true state and
// push the body pose, the depth frame (with its camera pose), the RGB frame and the
// simulated detections into a Navigator. Shared by the discrete closed loop and the
// velocity loop so both feed the SDK exactly the same way.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "intentnav/map/depth_image.h"
#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/closed_loop/house_world.h"
#include "intentnav/sim/episodes/agent.h"
#include "intentnav/sim/world/sensor_noise.h"
#include "intentnav/sim/world/simulated_detector.h"

namespace intentnav::sim {

struct SimCamera;

struct SensorFeed {
  RenderedFrame frame;           // the latest render (valid until the next call)
  std::vector<uint8_t> scratch;  // explored-layer buffer
  std::mt19937 detector_rng, noise_rng;
};

// Renders at `truth` and feeds the navigator at time t. The pose the robot believes is
// `estimate` when given (e.g. wheel odometry), else the truth with `pose_noise` applied (in
// that order: depth noise, then pose noise, from feed->noise_rng); it is returned in *believed.
Status FeedSensors(runtime::Navigator* nav, HouseWorld* world, const SimCamera& camera,
                   const map::PinholeIntrinsics& k, const DetectorOptions& detector,
                   const DepthNoiseOptions& depth_noise, const PoseNoiseOptions& pose_noise,
                   const AgentState& truth, const std::optional<AgentState>& estimate, double t,
                   SensorFeed* feed, AgentState* believed, double* render_ms);

// Explored area of the navigator's global window (m^2).
Status ExploredArea(const runtime::Navigator& nav, std::vector<uint8_t>* scratch, double* area);

}  // namespace intentnav::sim
