// Agents stepping through a WorldGrid: Habitat's discrete actions (MOVE_FORWARD 0.25 m,
// TURN_LEFT / TURN_RIGHT 30 deg, STOP; no sliding: a blocked move leaves the agent in
// place), and a continuous mode integrating (vx, vy, wz) at a fixed rate with the limits of
// a wheeled, quadruped or humanoid profile.
#pragma once

#include <string>

#include "intentnav/core/status.h"
#include "intentnav/sim/episodes/episode_metrics.h"
#include "intentnav/sim/episodes/world_grid.h"

namespace intentnav::sim {

struct AgentState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw = 0.0;  // rad, CCW from +x
};

struct DiscreteActionSpace {
  double forward_step = 0.25;             // m
  double turn_angle = 30.0 * M_PI / 180;  // rad
};

struct MotionProfile {
  std::string name = "wheeled";
  double max_vx = 0.8;    // m/s forward (negative down to -max_vx allowed when reverse)
  double max_vy = 0.8;    // m/s lateral (0 for non-holonomic bases)
  double max_wz = 1.5;    // rad/s
  double rate_hz = 50.0;  // integration rate
  bool reverse = true;
};

// Profiles of the paper's robots: mecanum base, Unitree Go2 quadruped, Unitree G1 humanoid.
MotionProfile WheeledMecanumProfile();
MotionProfile QuadrupedGo2Profile();
MotionProfile HumanoidG1Profile();

class Agent {
 public:
  Agent(const WorldGrid* grid, DiscreteActionSpace actions = {});

  // True when the straight move from `from` to `to` keeps the disc on navigable cells.
  bool SegmentFree(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;

  // Applies a discrete action. `collided` is set when a forward move was blocked.
  Status Step(Action action, AgentState* state, bool* collided = nullptr) const;

  // Integrates body-frame velocities for `duration` seconds at the profile's rate, clamping
  // to its limits. A blocked sub-step loses its translation (no sliding) but still turns:
  // the body is a disc, so rotating in place against a wall is always possible.
  Status StepVelocity(const MotionProfile& profile, double vx, double vy, double wz,
                      double duration, AgentState* state, bool* collided = nullptr) const;

 private:
  const WorldGrid* grid_;
  DiscreteActionSpace actions_;
};

}  // namespace intentnav::sim
