// The command line and both modes of the Unitree samples (quadruped_go2, humanoid_g1):
// an ObjectNav episode in the synthetic world over loopback DDS (default), or the
// real-robot bring-up (--network-interface): stream a slow twist for --duration seconds,
// let the watchdog stop the robot, then StopMove.
#pragma once

#include <string>

#include "intentnav/dds/simulated_unitree_robot.h"
#include "intentnav/sim/episodes/agent.h"
#include "intentnav/sim/episodes/world_grid.h"

namespace intentnav::samples {

struct UnitreeSampleSpec {
  const char* name;   // "quadruped_go2"
  const char* title;  // CLI description
  dds::UnitreeFlavor flavor;
  std::string config;  // default navigator YAML
  sim::MotionProfile profile;
  // Default obstacle inflation for the synthetic houses (see the sample's README).
  double sim_inflation_radius;
  // The robot in the world: collision disc and height (boxes starting below it block).
  sim::AgentBody body;
  int default_episode = 1;  // --episode default (one this embodiment completes)
};

int RunUnitreeSample(int argc, char** argv, const UnitreeSampleSpec& spec);

}  // namespace intentnav::samples
