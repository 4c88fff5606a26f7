/* quadruped_go2: the SDK driving a Unitree Go2 quadruped (sport service: Move / StopMove), written
 * as a vendor's firmware loop against the installed C API only (intentnav.h, intentnav_dds.h; the
 * simulator through intentnav_sim.h and intentnav_sim_dds.h). The loop itself is
 * ../common_c/unitree_loop.c; this file holds what is particular to the robot: its navigator
 * configuration, camera, limits and service. With --network-interface IFACE the simulator is
 * skipped: the client streams --vx / --wz (zero by default) to the real robot for --duration s,
 * then stops (bring-up). */
#include <string.h>

#include "intentnav/intentnav_dds.h"
#include "intentnav/intentnav_sim.h"
#include "sample_common.h"
#include "unitree_loop.h"

#ifndef INTENTNAV_CONFIG_DIR
#define INTENTNAV_CONFIG_DIR "/usr/share/intentnav/configs"
#endif

int main(int argc, char** argv) {
  /* The robot: Unitree SDK2 service, the simulated body's motion limits (m/s, m/s, rad/s)
   * and the follower's cruise speed and turn rate. */
  static const unitree_robot_spec spec = {
      "quadruped_go2", INTENTNAV_UNITREE_GO2, INTENTNAV_SIM_QUADRUPED, 1.0, 0.5, 1.5, 0.5, 1.0};
  sample_args a;
  int r;
  memset(&a, 0, sizeof a);
  a.split = "val";
  a.episodes = 1;
  a.out_dir = "out/quadruped_go2";
  a.config = INTENTNAV_CONFIG_DIR "/quadruped_go2.yaml";
  a.selector = "nearest";
  a.max_seconds = 100.0;  /* s of sim time (the simulator ends an episode at 125 s) */
  a.camera_height = 0.10; /* the camera mount of quadruped_go2.yaml (floor at z = 0) */
  a.duration = 5.0;
  if ((r = sample_parse_args(argc, argv, spec.name, &a)) != 0) return r == 1 ? 0 : 2;
  return unitree_sample_run(&spec, &a);
}
