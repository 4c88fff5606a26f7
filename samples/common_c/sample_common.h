/* What the DDS samples share, in C99 against the installed headers only: the command line,
 * the loopback DDS domain of the simulated robot, the simulator's camera fed into the
 * navigator (the "sensors in" of a firmware loop), the per-episode report and the final map.
 * Each sample's main.c is its firmware loop; this file holds nothing robot-specific. */
#ifndef INTENTNAV_SAMPLE_COMMON_H
#define INTENTNAV_SAMPLE_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "intentnav/intentnav.h"
#include "intentnav/intentnav_dds.h"
#include "intentnav/intentnav_sim.h"

typedef struct sample_args {
  const char* split;             /* --split (val) */
  uint32_t house;                /* --house: house index in the split */
  uint32_t episode;              /* --episode: first episode */
  uint32_t episodes;             /* --episodes: how many */
  const char* out_dir;           /* --out: map PNGs ("" : none) */
  const char* config;            /* --config: navigator YAML */
  const char* selector;          /* --selector (nearest) */
  double max_seconds;            /* --max-seconds of sim time per episode */
  double camera_height;          /* --camera-height: m above the floor */
  uint32_t domain_id;            /* --domain: DDS domain (0, as ROS 2 and Unitree robots) */
  const char* network_interface; /* --network-interface: real robot bring-up (no simulator) */
  double duration;               /* --duration: s of bring-up */
  double vx, wz;                 /* --vx, --wz: bring-up test twist (0: hold zero) */
} sample_args;

/* Parses argv into *a (defaults set by the caller). Returns 0 to run, 1 after --help, 2 on a
 * bad argument (printed). */
int sample_parse_args(int argc, char** argv, const char* name, sample_args* a);

/* The single-host DDS settings of the simulated robot on a->domain_id: interface lo,
 * multicast off, peer 127.0.0.1 (Cyclone then picks the participant index). A real robot:
 * its NIC instead. */
void sample_loopback_domain(const sample_args* a, intentnav_dds_domain* domain);

/* The episode of the arguments (index `episode`) with the camera of `a`. */
intentnav_status sample_open_episode(const sample_args* a, uint32_t episode, int32_t profile,
                                     intentnav_sim_episode** out, intentnav_sim_episode_info* info);

/* A navigator from a->config with a->selector. */
intentnav_status sample_open_navigator(const sample_args* a, intentnav_navigator** out);

/* The camera: renders the episode at the robot's true pose and pushes depth (with the
 * rendered camera pose), RGB and the detections stamped `stamp`. The pose must already be
 * in the navigator. */
intentnav_status sample_push_camera(intentnav_navigator* nav, intentnav_sim_episode* episode,
                                    const intentnav_sim_episode_info* info, double stamp);

/* The sim state as a SLAM stack would report it (the pose source of the Unitree samples). */
intentnav_status sample_push_sim_pose(intentnav_navigator* nav, intentnav_sim_episode* episode,
                                      double stamp);

/* update(); wait for the decision; update() again: the decision applies at the same sim
 * time, whatever the machine's speed. */
intentnav_status sample_update(intentnav_navigator* nav, double now, intentnav_update_result* u);

/* Prints the episode's metrics (success, SPL, ...) and writes the navigator's final map as
 * <out>/<name>_<house>_<episode>.png (intentnav_navigator_save_bev_png). Returns success. */
int sample_report_episode(const char* name, const sample_args* a, uint32_t episode,
                          const intentnav_navigator* nav, intentnav_sim_episode* e,
                          const intentnav_sim_episode_info* info, double sim_seconds);

/* Sleeps `us` microseconds of wall time (bounded waits, bring-up pacing). */
void sample_sleep_us(long us);

/* Prints "<name>: <what> failed: <status> <message>" and returns 1. */
int sample_fail(const char* name, const char* what, intentnav_status status, const char* message);

const char* sample_state_name(int32_t state);

#endif /* INTENTNAV_SAMPLE_COMMON_H */
