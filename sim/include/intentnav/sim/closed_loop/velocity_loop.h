// Closed-loop ObjectNav with a robot in the loop instead of discrete actions: sensors run at
// a fixed rate (render at the true state, feed the Navigator, Update), and between frames a
// RobotLink runs at the control rate. The link is the embodiment: its host side turns the
// navigator's output into commands through a real platform adapter (CAN base controller,
// Unitree DDS requests, ROS 2 waypoints) and its robot side is a simulated peer that
// executes them; the world then moves the robot by the twist the peer executed, stopping it
// at obstacles. The pose the SDK gets is the link's estimate (e.g. wheel odometry from the
// base's feedback) or the truth.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "intentnav/runtime/navigator.h"
#include "intentnav/sim/closed_loop/closed_loop.h"
#include "intentnav/sim/closed_loop/house_world.h"
#include "intentnav/sim/episodes/agent.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/episodes/episode_metrics.h"

namespace intentnav::sim {

struct BodyVelocity {
  double vx = 0.0, vy = 0.0, wz = 0.0;  // m/s, m/s, rad/s in the body frame
};

class RobotLink {
 public:
  virtual ~RobotLink() = default;
  // Episode start: the robot stands still at `start` (world frame) at time `now`.
  virtual Status Begin(const AgentState& start, double now) = 0;
  // Host side, every control period: the latest navigator update (`fresh`: produced at this
  // tick) and the pose the SDK believes.
  virtual Status Control(const runtime::UpdateResult& update, bool fresh,
                         const AgentState& believed, double now) = 0;
  // Robot side: advance the simulated robot to now + dt; *executed is the twist it drove.
  virtual Status Advance(double now, double dt, BodyVelocity* executed) = 0;
  // The robot's own pose estimate in the world frame; false to let the loop use the truth.
  virtual bool PoseEstimate(AgentState* pose) const {
    (void)pose;
    return false;
  }
  // The world stopped the robot at an obstacle during the last Advance (wheels stall).
  virtual void Blocked() {}
};

struct VelocityLoopOptions {
  SimCamera camera;
  DetectorOptions detector;
  MotionProfile profile;          // the world's limits and integration rate for this body
  double sensor_period = 0.2;     // s between frames / navigator updates
  double control_period = 0.02;   // s between link ticks (50 Hz)
  double max_seconds = 240.0;     // sim time limit of an episode
  double decision_timeout = 1.0;  // s of wall time WaitForDecision may block per frame
  uint32_t seed = 0;              // mixed with the episode id like the discrete loop
  bool track_explored_area = true;
};

struct VelocityLoopResult {
  Trajectory trajectory;  // one state per frame, the last one STOP when stopped
  EpisodeMetrics metrics;
  runtime::NavState final_state = runtime::NavState::kIdle;
  double sim_seconds = 0.0;
  int32_t frames = 0;
  int32_t decisions = 0;
  int32_t blocked_ticks = 0;    // control ticks the world stopped the robot
  double max_pose_error = 0.0;  // m, link estimate vs truth (0 when the truth is used)
  double path_length = 0.0;     // m, true path
  double wall_seconds = 0.0;
  bool target_accepted = false;
  Status navigator_error;  // a mid-episode navigator / link failure, if any
};

Status ValidateVelocityLoopOptions(const VelocityLoopOptions& options);

using VelocityLoopObserver =
    std::function<void(double now, const AgentState& truth, const runtime::UpdateResult& update,
                       const RenderedFrame& frame, runtime::Navigator* navigator)>;

Status RunVelocityEpisode(runtime::Navigator* navigator, HouseWorld* world, const Episode& episode,
                          const VelocityLoopOptions& options, RobotLink* link,
                          VelocityLoopResult* out, const VelocityLoopObserver& observer = {});

}  // namespace intentnav::sim
