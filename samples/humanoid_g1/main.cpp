// humanoid_g1: ObjectNav on a Unitree G1. In simulation (the default) the whole loop runs
// offline: synthetic RGB-D -> SDK Navigator -> WaypointFollower (velocity mode) ->
// MotionStreamer + G1LocoClient (SetVelocity, api 7105, re-sent at 20 Hz, a zero
// SetVelocity from a 0.3 s watchdog) over loopback DDS -> SimulatedUnitreeRobot (G1) on a
// second participant -> the twist it executed moves the robot in the world. With
// --network-interface it runs the real-robot bring-up instead (see README.md).
#include "intentnav/sim/episodes/agent.h"
#include "unitree_sample.h"

int main(int argc, char** argv) {
  intentnav::samples::UnitreeSampleSpec spec{
      "humanoid_g1",
      "humanoid_g1: ObjectNav on a Unitree G1 over DDS (simulated by default)",
      intentnav::dds::UnitreeFlavor::kG1,
      std::string(INTENTNAV_CONFIG_DIR) + "/humanoid_g1.yaml",
      intentnav::sim::HumanoidG1Profile(),
      INTENTNAV_G1_SIM_INFLATION,
      intentnav::sim::AgentBody{0.18, 1.32},
      5};
  return intentnav::samples::RunUnitreeSample(argc, argv, spec);
}
