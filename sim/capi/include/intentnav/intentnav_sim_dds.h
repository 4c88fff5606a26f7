/*
 * IntentNav simulator — C API of the simulated DDS robots (C99): libintentnav-sim-dds.so.1
 * (Debian libintentnav-sim-dds1), built when the SDK is configured with Cyclone DDS 0.10.
 *
 * Test doubles of the robots that libintentnav-dds (intentnav_dds.h) talks to, for samples,
 * dry runs and tests. Each robot is its own DDS participant and moves the agent of an
 * intentnav_sim_episode (intentnav_sim.h) through intentnav_sim_episode_step_velocity, so the
 * episode's pose, collisions and metrics stay the simulator's truth:
 *  - intentnav_sim_ros2_robot: a ROS 2 robot with an external local planner (the CMU
 *    autonomy stack interface). Subscribes /way_point and /vlm_target_reached
 *    (geometry_msgs/PointStamped), drives toward the newest waypoint over the house's true
 *    navigable grid (a geodesic field from the waypoint, followed with a look-ahead) and
 *    publishes nav_msgs/Odometry on /state_estimation at every tick.
 *  - intentnav_sim_unitree_robot: a Unitree Go2 (sport service: Move, StopMove, stand
 *    modes) or G1 (loco: SetVelocity, SetFsmId). Serves rt/api/<service>/request, replies
 *    when asked, and moves the episode's agent by the twist it executes.
 *
 * The caller owns the clock: tick(now) advances the robot from the previous tick to `now`
 * (one step_velocity of the episode, which counts against its max_actions: tick at the
 * sensor rate, e.g. every 0.2 s: step_velocity rounds a duration to whole 20 ms steps). Samples
 * arrive asynchronously (Cyclone's threads); the wait_for_* calls block, bounded, until the robot
 * has seen what the host sent, so that a run in simulated time does not depend on the machine's
 * speed. A real robot needs none of them.
 *
 * Conventions are intentnav_sim.h's (statuses, struct_size, api_version, this library's own
 * last error per thread: intentnav_sim_dds_last_error). The domain settings are
 * intentnav_dds.h's; in one process every handle of a domain id, of either library, must use
 * the same settings. Create the libintentnav-dds handles of a domain before the robots and
 * destroy the robots first: the library that created a domain deletes it with its last
 * handle. The episode must outlive the robot; use a robot and its episode from one thread.
 */
#ifndef INTENTNAV_INTENTNAV_SIM_DDS_H
#define INTENTNAV_INTENTNAV_SIM_DDS_H

#include <stddef.h>
#include <stdint.h>

#include "intentnav/intentnav.h"
#include "intentnav/intentnav_dds.h"
#include "intentnav/intentnav_sim.h"

#define INTENTNAV_SIM_DDS_API __attribute__((visibility("default")))

#ifdef __cplusplus
extern "C" {
#endif

/** \return the library's version as MAJOR*10000 + MINOR*100 + PATCH (that of the SDK). */
INTENTNAV_SIM_DDS_API uint32_t intentnav_sim_dds_version(void);
/** This thread's latest error of this library ("" when none); valid until its next call. */
INTENTNAV_SIM_DDS_API const char* intentnav_sim_dds_last_error(void);

/* --------------------------------------------------------- simulated ROS 2 robot ------ */
typedef struct intentnav_sim_ros2_robot intentnav_sim_ros2_robot;

typedef struct intentnav_sim_ros2_robot_config {
  uint32_t struct_size; /**< sizeof(intentnav_sim_ros2_robot_config) */
  intentnav_dds_domain domain;
  const char* waypoint_topic;       /**< ROS name; "/way_point" */
  const char* target_reached_topic; /**< "/vlm_target_reached" */
  const char* odometry_topic;       /**< "/state_estimation" */
  const char* frame_id;             /**< odometry header.frame_id; "map" */
  const char* child_frame_id;       /**< odometry child_frame_id; "sensor" */
  double max_speed;                 /**< m/s (> 0; 0.5), also clamped by the episode's profile */
  double max_turn_rate;             /**< rad/s (> 0; 1.0) */
  double lookahead;                 /**< m along the geodesic field (> 0; 0.6) */
  double arrive_distance;           /**< m from the waypoint: stop (> 0; 0.05) */
  /** 1 (default): turn in place at max_turn_rate / 2 until the first waypoint arrives (the
   *  navigator's panoramic start: /way_point cannot ask the robot to turn). */
  int32_t spin_without_waypoint;
} intentnav_sim_ros2_robot_config;

/** Defaults for every field (domain 0, Cyclone's interface, multicast on); sets struct_size. */
INTENTNAV_SIM_DDS_API void intentnav_sim_ros2_robot_config_init(
    intentnav_sim_ros2_robot_config* config);

typedef struct intentnav_sim_ros2_robot_status {
  uint32_t struct_size;          /**< sizeof(intentnav_sim_ros2_robot_status) */
  uint32_t waypoint_publishers;  /**< writers matched on the waypoint topic now */
  uint32_t odometry_subscribers; /**< readers matched on the odometry topic now */
  uint64_t waypoints_received;
  uint64_t target_reached_received;
  uint64_t odometry_published;
  uint64_t unreachable_waypoints; /**< no navigable cell near one, or no path from the robot */
  int32_t has_waypoint;           /**< 1 while a waypoint is being driven to */
  double waypoint_x, waypoint_y;  /**< the newest waypoint received (0 before any) */
  double vx, wz;                  /**< the twist of the latest tick (body frame) */
  double last_tick;               /**< `now` of the latest tick; -1 before any */
} intentnav_sim_ros2_robot_status;

/** Opens the robot's participant on the episode's agent (at its current pose). The local
 *  planner uses the episode's house (regenerated from its seed). INVALID_ARGUMENT naming the
 *  field for a bad topic, frame id, speed or domain; IO when Cyclone refuses the domain. */
INTENTNAV_SIM_DDS_API intentnav_status intentnav_sim_ros2_robot_create(
    const intentnav_sim_ros2_robot_config* config, intentnav_sim_episode* episode,
    uint32_t api_version, intentnav_sim_ros2_robot** out);
/** NULL is accepted and ignored. */
INTENTNAV_SIM_DDS_API void intentnav_sim_ros2_robot_destroy(intentnav_sim_ros2_robot* robot);

/** Blocks until a /way_point writer and a /state_estimation reader are matched; TIMEOUT after
 *  timeout_s (finite, 0..60). */
INTENTNAV_SIM_DDS_API intentnav_status
intentnav_sim_ros2_robot_wait_for_peers(intentnav_sim_ros2_robot* robot, double timeout_s);
/** Blocks until `count` waypoints in all were received (the host's waypoints_published);
 *  TIMEOUT after timeout_s (finite, 0..60). Simulation only: see the file comment. */
INTENTNAV_SIM_DDS_API intentnav_status intentnav_sim_ros2_robot_wait_for_waypoints(
    intentnav_sim_ros2_robot* robot, uint64_t count, double timeout_s);

/** Takes the newest waypoint and any target reached (which ends the drive), drives the
 *  episode's agent for now - previous tick (nothing on the first tick) and publishes the
 *  agent's pose on /state_estimation stamped `now`. NON_FINITE / TIME_BACKWARDS for a bad
 *  `now` (nothing changes); NOT_READY once the episode is done. */
INTENTNAV_SIM_DDS_API intentnav_status
intentnav_sim_ros2_robot_tick(intentnav_sim_ros2_robot* robot, double now);
INTENTNAV_SIM_DDS_API intentnav_status intentnav_sim_ros2_robot_get_status(
    const intentnav_sim_ros2_robot* robot, intentnav_sim_ros2_robot_status* status);

/* ------------------------------------------------------- simulated Unitree robot ------ */
typedef struct intentnav_sim_unitree_robot intentnav_sim_unitree_robot;

typedef struct intentnav_sim_unitree_robot_config {
  uint32_t struct_size; /**< sizeof(intentnav_sim_unitree_robot_config) */
  intentnav_dds_domain domain;
  int32_t robot;       /**< intentnav_unitree_robot (GO2) */
  const char* service; /**< "sport" (NULL: "sport") */
  /** Go2: s a Move keeps effect unless another comes (> 0; 0.5). G1 holds each SetVelocity
   *  for its own "duration". */
  double go2_move_hold;
} intentnav_sim_unitree_robot_config;

INTENTNAV_SIM_DDS_API void intentnav_sim_unitree_robot_config_init(
    intentnav_sim_unitree_robot_config* config);

typedef struct intentnav_sim_unitree_robot_status {
  uint32_t struct_size; /**< sizeof(intentnav_sim_unitree_robot_status) */
  uint64_t requests;
  uint64_t move_requests; /**< Go2 Move or G1 SetVelocity with a non-zero velocity */
  uint64_t stop_requests; /**< Go2 StopMove or G1 SetVelocity(0, 0, 0) */
  uint64_t malformed_requests;
  uint64_t unknown_api_requests;
  uint64_t replies_sent;
  double vx, vy, wz;     /**< the body twist the robot executes now */
  double last_stop_time; /**< tick time of the latest stop request; -1 before any */
  char mode[32];         /**< the latest mode call ("stand", "balance_stand", "damp", ...) */
  int32_t fsm_id;        /**< G1's latest SetFsmId */
} intentnav_sim_unitree_robot_status;

/** Opens the robot's participant and request reader. INVALID_ARGUMENT naming the field for a
 *  bad robot, service, hold or domain; IO when Cyclone refuses the domain. */
INTENTNAV_SIM_DDS_API intentnav_status intentnav_sim_unitree_robot_create(
    const intentnav_sim_unitree_robot_config* config, intentnav_sim_episode* episode,
    uint32_t api_version, intentnav_sim_unitree_robot** out);
INTENTNAV_SIM_DDS_API void intentnav_sim_unitree_robot_destroy(intentnav_sim_unitree_robot* robot);

/** Takes pending requests at the latest tick's time (they act from then on) until `count`
 *  requests in all were taken (the host's velocity_sent + stops_sent); TIMEOUT after
 *  timeout_s (finite, 0..60); NOT_READY before the first tick. */
INTENTNAV_SIM_DDS_API intentnav_status intentnav_sim_unitree_robot_wait_for_requests(
    intentnav_sim_unitree_robot* robot, uint64_t count, double timeout_s);
/** Moves the episode's agent by the twist held since the previous tick (as long as it held),
 *  then takes and executes the pending requests (replies included). NON_FINITE /
 *  TIME_BACKWARDS for a bad `now`; NOT_READY once the episode is done. */
INTENTNAV_SIM_DDS_API intentnav_status
intentnav_sim_unitree_robot_tick(intentnav_sim_unitree_robot* robot, double now);
INTENTNAV_SIM_DDS_API intentnav_status intentnav_sim_unitree_robot_get_status(
    const intentnav_sim_unitree_robot* robot, intentnav_sim_unitree_robot_status* status);

#ifdef __cplusplus
}
#endif

#endif /* INTENTNAV_INTENTNAV_SIM_DDS_H */
