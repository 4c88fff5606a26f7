// quadruped_go2: ObjectNav on a Unitree Go2. In simulation (the default) the whole loop runs
// offline: synthetic RGB-D -> SDK Navigator -> WaypointFollower (velocity mode) ->
// MotionStreamer + Go2SportClient (Move, api 1008, re-sent at 20 Hz, StopMove from a 0.3 s
// watchdog) over loopback DDS -> SimulatedUnitreeRobot (Go2) on a second participant -> the
// twist it executed moves the robot in the world. With --network-interface it runs the
// real-robot bring-up instead (see README.md).
#include "intentnav/sim/episodes/agent.h"
#include "unitree_sample.h"

int main(int argc, char** argv) {
  intentnav::samples::UnitreeSampleSpec spec{
      "quadruped_go2",
      "quadruped_go2: ObjectNav on a Unitree Go2 over DDS (simulated by default)",
      intentnav::dds::UnitreeFlavor::kGo2,
      std::string(INTENTNAV_CONFIG_DIR) + "/quadruped_go2.yaml",
      intentnav::sim::QuadrupedGo2Profile(),
      INTENTNAV_GO2_SIM_INFLATION,
      intentnav::sim::AgentBody{0.18, 0.40},
      1};
  return intentnav::samples::RunUnitreeSample(argc, argv, spec);
}
