/* The firmware loop of the Unitree samples (quadruped_go2, humanoid_g1), in C99 against the
 * installed headers: what differs between the robots is in each sample's main.c. */
#ifndef INTENTNAV_UNITREE_LOOP_H
#define INTENTNAV_UNITREE_LOOP_H

#include <stdint.h>

#include "sample_common.h"

typedef struct unitree_robot_spec {
  const char* name;                 /* the sample's name (output, map files) */
  int32_t robot;                    /* intentnav_unitree_robot */
  int32_t motion_profile;           /* intentnav_sim_motion_profile of the simulated body */
  double max_vx, max_vy, max_wz;    /* the robot's limits: the streamer clamps to them */
  double follow_speed, follow_turn; /* the follower's cruise speed and turn rate */
} unitree_robot_spec;

/* Runs the episodes of `a` (or the bring-up with a->network_interface) and returns the
 * process exit status: 0 every episode succeeded, 2 one failed, 1 an error. */
int unitree_sample_run(const unitree_robot_spec* spec, const sample_args* a);

#endif /* INTENTNAV_UNITREE_LOOP_H */
