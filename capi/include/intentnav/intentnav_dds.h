/*
 * IntentNav SDK — C API of the DDS adapters (C99): libintentnav-dds.so.1, package
 * libintentnav-dds1, built when the SDK is configured with Cyclone DDS 0.10.
 *
 *  - intentnav_ros2_waypoints: publishes the navigator's waypoint to a ROS 2 graph
 *    (geometry_msgs/PointStamped on /way_point) and arrival on /vlm_target_reached.
 *  - intentnav_ros2_odometry: subscribes nav_msgs/Odometry (/state_estimation) and hands the
 *    newest pose to a navigator (intentnav_ros2_odometry_push_pose).
 *  - intentnav_unitree: drives a Unitree Go2 (sport service) or G1 (loco service) with
 *    velocity commands re-sent at a fixed rate; a watchdog stops the robot when commands stop
 *    coming, an e-stop or a failed send latches zero until released / cleared.
 *
 * Conventions are those of intentnav.h (statuses, struct_size, SI units, caller's clock in
 * seconds, no exception or abort crossing the boundary). Differences:
 *  - Errors: each object has its own last error (intentnav_<object>_last_error(handle));
 *    with a NULL handle it is this thread's most recent failed call of this library that had
 *    no handle (a create). intentnav_last_error() of libintentnav does not see them.
 *  - Logging: this library logs (unmatched QoS, watchdog stops, faults) through its own sink,
 *    set with intentnav_dds_set_log_callback (stderr, WARN and above, by default).
 *  - Threading: calls on one handle are serialised internally; use each handle from one
 *    control thread. Handles are independent of each other and of navigators. Cyclone DDS
 *    runs discovery and delivery on its own threads.
 *  - Domains: Cyclone allows one configuration per domain id in a process. Every handle on
 *    the same domain_id must give the same domain settings (network_interface, multicast,
 *    peers, tag); a different one is INVALID_ARGUMENT.
 *
 * Configuration (struct or YAML): the domain is shared by all objects; a YAML file (or text)
 * may hold the `dds:` section and the section of every object (`ros2_waypoints:`,
 * `ros2_odometry:`, `unitree:`); each create reads `dds:` and its own section, and validates
 * the whole document (unknown keys are CONFIG_UNKNOWN_KEY naming the key; wrong types or
 * ranges CONFIG_INVALID_VALUE naming the key). Keys: docs/configuration.md.
 */
#ifndef INTENTNAV_INTENTNAV_DDS_H
#define INTENTNAV_INTENTNAV_DDS_H

#include <stddef.h>
#include <stdint.h>

#include "intentnav/intentnav.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- domain and logging -- */
/** Which DDS domain and network the handle joins (rendered as the Cyclone DDS XML). */
typedef struct intentnav_dds_domain {
  uint32_t domain_id; /**< 0..232; ROS 2 and Unitree robots use 0 (default 0) */
  /** Network interface name ("eth0", "lo") or IPv4 address; NULL or "": Cyclone chooses.
   *  Unitree robots: the NIC on 192.168.123.0/24. */
  const char* network_interface;
  int32_t allow_multicast; /**< 0: discovery only through `peers` (default 1) */
  /** Comma-separated unicast discovery addresses ("127.0.0.1,192.168.123.161"); NULL or "":
   *  none. With peers or without multicast the participant index is automatic. */
  const char* peers;
  /** Cyclone discovery tag: only participants with the same tag see each other (keeps test
   *  runs apart). NULL or "" (default) to talk to ROS 2 / Unitree peers. */
  const char* discovery_tag;
} intentnav_dds_domain;

/** Routes this library's log to `fn` (NULL restores stderr); same contract as
 *  intentnav_set_log_callback (INVALID_ARGUMENT for a level outside DEBUG..ERROR). */
INTENTNAV_API intentnav_status intentnav_dds_set_log_callback(intentnav_log_fn fn, void* user_data,
                                                              int32_t min_level);

/* ------------------------------------------------------------ ROS 2 waypoint publisher -- */
typedef struct intentnav_ros2_waypoints intentnav_ros2_waypoints;

typedef enum intentnav_target_reached_type {
  /** geometry_msgs/PointStamped with the reached target's position (default) */
  INTENTNAV_TARGET_REACHED_POINT_STAMPED = 0,
  INTENTNAV_TARGET_REACHED_BOOL = 1 /**< std_msgs/Bool{data: true} */
} intentnav_target_reached_type;

typedef struct intentnav_ros2_waypoints_config {
  uint32_t struct_size; /**< sizeof(intentnav_ros2_waypoints_config) */
  intentnav_dds_domain domain;
  const char* waypoint_topic;       /**< ROS name (DDS topic "rt" + name); "/way_point" */
  const char* target_reached_topic; /**< "/vlm_target_reached" */
  const char* frame_id;             /**< header.frame_id of both topics; "map" */
  int32_t target_reached_type;      /**< intentnav_target_reached_type */
  uint32_t depth; /**< history depth (keep last), 1..1000; 10. QoS: reliable, volatile */
} intentnav_ros2_waypoints_config;

/** Defaults for every field (domain 0, Cyclone's interface, multicast on); sets struct_size. */
INTENTNAV_API void intentnav_ros2_waypoints_config_init(intentnav_ros2_waypoints_config* config);

typedef struct intentnav_ros2_waypoints_status {
  uint32_t struct_size;                /**< sizeof(intentnav_ros2_waypoints_status) */
  uint32_t waypoint_subscribers;       /**< readers matched on the waypoint topic now */
  uint32_t target_reached_subscribers; /**< readers matched on the target-reached topic */
  uint64_t waypoints_published;
  uint64_t target_reached_published;
  double last_x, last_y, last_z; /**< last waypoint published (0 before any) */
  double last_stamp;             /**< its stamp; -1 before any */
} intentnav_ros2_waypoints_status;

/** Creates the publisher. INVALID_ARGUMENT naming the field for a bad topic name, empty
 *  frame_id, depth, domain id above 232, an interface that does not exist or a peer that is
 *  not an address; IO when Cyclone refuses the domain. api_version: INTENTNAV_API_VERSION. */
INTENTNAV_API intentnav_status
intentnav_ros2_waypoints_create(const intentnav_ros2_waypoints_config* config, uint32_t api_version,
                                intentnav_ros2_waypoints** out);
/** Same from YAML text (sections dds: and ros2_waypoints:; NULL or "": the defaults). */
INTENTNAV_API intentnav_status intentnav_ros2_waypoints_create_from_yaml(
    const char* yaml_text, uint32_t api_version, intentnav_ros2_waypoints** out);
/** Same from a YAML file (a regular file of at most 1 MiB, else CONFIG_FILE_REJECTED). */
INTENTNAV_API intentnav_status intentnav_ros2_waypoints_create_from_file(
    const char* path, uint32_t api_version, intentnav_ros2_waypoints** out);
/** Destroys the publisher; NULL is accepted and ignored. */
INTENTNAV_API void intentnav_ros2_waypoints_destroy(intentnav_ros2_waypoints* waypoints);
/** The handle's most recent error ("" when none), or with NULL this thread's most recent
 *  failed create of this library; valid until the next call on the handle / thread. */
INTENTNAV_API const char* intentnav_ros2_waypoints_last_error(
    const intentnav_ros2_waypoints* waypoints);

/** Publishes a waypoint (m, in frame_id) stamped `stamp` (s of the caller's clock, ROS time).
 *  NON_FINITE for NaN/inf; INVALID_ARGUMENT for a stamp outside [0, 2^31) s;
 *  TIME_BACKWARDS for a stamp older than the previous waypoint's. Nothing is published then. */
INTENTNAV_API intentnav_status intentnav_ros2_waypoints_publish(intentnav_ros2_waypoints* waypoints,
                                                                double x, double y, double z,
                                                                double stamp);
/** Publishes /vlm_target_reached (the reached target's position, or Bool true); same checks
 *  (its stamps are checked against the previous target-reached stamp). */
INTENTNAV_API intentnav_status intentnav_ros2_waypoints_publish_target_reached(
    intentnav_ros2_waypoints* waypoints, double x, double y, double z, double stamp);
/** The navigator's side of the loop: from an intentnav_navigator_update result, publishes the
 *  waypoint when the update has one that differs from the last published (or comes from a new
 *  decision), and the target reached once when the state becomes STOP (again only after the
 *  state left STOP). z is 0. *published (may be NULL): 1 waypoint, 2 target reached, 0 none.
 *  STRUCT_SIZE for an update below the first layout; checks of stamp as publish. */
INTENTNAV_API intentnav_status intentnav_ros2_waypoints_publish_update(
    intentnav_ros2_waypoints* waypoints, const intentnav_update_result* update, double stamp,
    int32_t* published);
INTENTNAV_API intentnav_status intentnav_ros2_waypoints_get_status(
    const intentnav_ros2_waypoints* waypoints, intentnav_ros2_waypoints_status* status);

/* ---------------------------------------------------------- ROS 2 odometry subscriber -- */
typedef struct intentnav_ros2_odometry intentnav_ros2_odometry;

typedef struct intentnav_ros2_odometry_config {
  uint32_t struct_size; /**< sizeof(intentnav_ros2_odometry_config) */
  intentnav_dds_domain domain;
  const char* topic; /**< ROS name; "/state_estimation" */
  /** 0 (default): best effort, matches reliable and sensor-data publishers; 1: reliable
   *  (never matches a best-effort publisher). */
  int32_t reliable;
  uint32_t depth;                   /**< history depth, 1..1000; 10 */
  double quaternion_norm_tolerance; /**< | |q| - 1 | above this is rejected (> 0; 1e-3) */
} intentnav_ros2_odometry_config;

INTENTNAV_API void intentnav_ros2_odometry_config_init(intentnav_ros2_odometry_config* config);

/** The newest accepted odometry sample. */
typedef struct intentnav_ros2_odometry_sample {
  uint32_t struct_size; /**< sizeof(intentnav_ros2_odometry_sample) */
  double stamp;         /**< header.stamp, s */
  char frame_id[64];    /**< header.frame_id (NUL-terminated, cut at 63 bytes) */
  char child_frame_id[64];
  double position[3];    /**< m, in frame_id */
  double orientation[4]; /**< w, x, y, z (frame_id <- child) */
  double yaw;            /**< rad, CCW from +x */
  double linear[3];      /**< m/s, in child_frame_id */
  double angular[3];     /**< rad/s, in child_frame_id */
} intentnav_ros2_odometry_sample;

typedef struct intentnav_ros2_odometry_status {
  uint32_t struct_size; /**< sizeof(intentnav_ros2_odometry_status) */
  uint32_t publishers;  /**< publications matched on the topic now */
  int32_t has_sample;   /**< 1 once a sample was accepted */
  uint64_t received, accepted;
  uint64_t rejected_non_finite;     /**< a NaN/inf field */
  uint64_t rejected_quaternion;     /**< not a unit quaternion */
  uint64_t rejected_time_backwards; /**< older than the newest accepted */
  uint64_t unmatched_publications;  /**< seen but incompatible (QoS); each logged */
  /** intentnav_status of the latest rejected sample (NON_FINITE, INVALID_ARGUMENT,
   *  TIME_BACKWARDS); OK if none */
  int32_t last_rejection;
  double last_stamp;     /**< stamp of the newest accepted sample; -1 none */
  uint64_t poses_pushed; /**< poses handed to navigators by push_pose */
} intentnav_ros2_odometry_status;

INTENTNAV_API intentnav_status
intentnav_ros2_odometry_create(const intentnav_ros2_odometry_config* config, uint32_t api_version,
                               intentnav_ros2_odometry** out);
/** Same from YAML text (sections dds: and ros2_odometry:). */
INTENTNAV_API intentnav_status intentnav_ros2_odometry_create_from_yaml(
    const char* yaml_text, uint32_t api_version, intentnav_ros2_odometry** out);
INTENTNAV_API intentnav_status intentnav_ros2_odometry_create_from_file(
    const char* path, uint32_t api_version, intentnav_ros2_odometry** out);
INTENTNAV_API void intentnav_ros2_odometry_destroy(intentnav_ros2_odometry* odometry);
/** As intentnav_ros2_waypoints_last_error. */
INTENTNAV_API const char* intentnav_ros2_odometry_last_error(
    const intentnav_ros2_odometry* odometry);

/** Takes every pending sample without blocking. Samples with a non-finite field, a non-unit
 *  quaternion or a stamp older than the newest accepted are dropped and counted (status);
 *  the call still succeeds. *accepted (may be NULL): good samples taken. */
INTENTNAV_API intentnav_status intentnav_ros2_odometry_poll(intentnav_ros2_odometry* odometry,
                                                            size_t* accepted);
/** The newest accepted sample; NOT_READY before the first. Does not poll. */
INTENTNAV_API intentnav_status intentnav_ros2_odometry_get_latest(
    const intentnav_ros2_odometry* odometry, intentnav_ros2_odometry_sample* sample);
/** The newest accepted sample as an intentnav_pose (stamp, position, orientation). */
INTENTNAV_API intentnav_status
intentnav_ros2_odometry_get_pose(const intentnav_ros2_odometry* odometry, intentnav_pose* pose);
/** The odometry as the navigator's pose source: polls, then pushes the newest sample into
 *  `navigator` (intentnav_navigator_push_pose) when it is newer than the last one pushed.
 *  *pushed (may be NULL): 1 when a pose was pushed. NOT_READY before the first sample; a
 *  navigator error is returned and recorded here with the navigator's message. */
INTENTNAV_API intentnav_status intentnav_ros2_odometry_push_pose(intentnav_ros2_odometry* odometry,
                                                                 intentnav_navigator* navigator,
                                                                 int32_t* pushed);
INTENTNAV_API intentnav_status intentnav_ros2_odometry_get_status(
    const intentnav_ros2_odometry* odometry, intentnav_ros2_odometry_status* status);

/* ---------------------------------------------------------------- Unitree Go2 / G1 ----- */
/* Unitree SDK2 requests (rt/api/<service>/request): Go2 Move (api 1008, no reply) / StopMove
 * (1003), G1 SetVelocity (7105, {"velocity":[vx,vy,omega],"duration":d}). The target set with
 * intentnav_unitree_set_velocity is re-sent by intentnav_unitree_tick at rate_hz while it is
 * non-zero; a zero target sends one stop. Watchdog: when set_velocity has not been called for
 * watchdog_s while moving, the first tick after that sends a stop (STOP_COMMAND_STALE, counted
 * in watchdog_trips); a new non-zero target resumes. E-stop: sends a stop at once and
 * latches zero until released. Fault: a request that fails to send (no robot: error 3102)
 * latches zero until intentnav_unitree_clear_fault; the stop is retried every period until it
 * goes out. Call tick at >= 2 * rate_hz; the stop goes out within one tick of the deadline. */
typedef struct intentnav_unitree intentnav_unitree;

typedef enum intentnav_unitree_robot {
  INTENTNAV_UNITREE_GO2 = 0, /**< Go2 sport service ("sport") */
  INTENTNAV_UNITREE_G1 = 1   /**< G1 loco service ("sport"; "loco" on older firmware) */
} intentnav_unitree_robot;

typedef enum intentnav_unitree_state {
  INTENTNAV_UNITREE_NO_ROBOT = 0, /**< no reader matches the request topic (robot not seen) */
  INTENTNAV_UNITREE_READY = 1,    /**< commands go out */
  INTENTNAV_UNITREE_ESTOP = 2,    /**< host e-stop engaged (latched zero) */
  INTENTNAV_UNITREE_FAULT = 3     /**< a send failed (latched zero until cleared) */
} intentnav_unitree_state;

typedef enum intentnav_unitree_stop {
  INTENTNAV_UNITREE_STOP_NONE = 0,          /**< streaming a non-zero target */
  INTENTNAV_UNITREE_STOP_ESTOP = 1,         /**< intentnav_unitree_estop(u, 1, ...) */
  INTENTNAV_UNITREE_STOP_COMMAND_STALE = 2, /**< the watchdog stopped the robot */
  INTENTNAV_UNITREE_STOP_FAULT = 3,         /**< latched fault */
  INTENTNAV_UNITREE_STOP_IDLE = 4           /**< no command yet, or a zero target */
} intentnav_unitree_stop;

/** One-shot calls that wait for the robot's reply (request_timeout). */
typedef enum intentnav_unitree_command {
  INTENTNAV_UNITREE_CMD_STOP_MOVE = 0,      /**< Go2 1003 / G1 SetVelocity(0) */
  INTENTNAV_UNITREE_CMD_BALANCE_STAND = 1,  /**< Go2 1002 */
  INTENTNAV_UNITREE_CMD_STAND_UP = 2,       /**< Go2 1004 */
  INTENTNAV_UNITREE_CMD_STAND_DOWN = 3,     /**< Go2 1005 */
  INTENTNAV_UNITREE_CMD_RECOVERY_STAND = 4, /**< Go2 1006 */
  INTENTNAV_UNITREE_CMD_DAMP = 5,           /**< Go2 1001 */
  INTENTNAV_UNITREE_CMD_SET_FSM_ID = 6      /**< G1 7101 {"data": argument} */
} intentnav_unitree_command;

typedef struct intentnav_unitree_config {
  uint32_t struct_size; /**< sizeof(intentnav_unitree_config) */
  intentnav_dds_domain domain;
  int32_t robot;                 /**< intentnav_unitree_robot (GO2) */
  const char* service;           /**< "sport" (NULL: "sport"); G1 on older firmware: "loco" */
  double rate_hz;                /**< re-send rate, > 0 (20) */
  double watchdog_s;             /**< stale-command deadline, > 0 (0.3) */
  double max_vx, max_vy, max_wz; /**< per-axis clamps, > 0: m/s, m/s, rad/s (1.0, 0.5, 1.5) */
  /** 1 (default): refuse to send while no reader matches the request topic (as the robot's
   *  error 3102) */
  int32_t require_matched_reader;
  double request_timeout;      /**< s to wait for a reply of intentnav_unitree_call, > 0 (1) */
  double g1_velocity_duration; /**< s each G1 SetVelocity holds on the robot, > 0 (1) */
} intentnav_unitree_config;

INTENTNAV_API void intentnav_unitree_config_init(intentnav_unitree_config* config);

typedef struct intentnav_unitree_status {
  uint32_t struct_size;   /**< sizeof(intentnav_unitree_status) */
  int32_t state;          /**< intentnav_unitree_state */
  int32_t stop;           /**< intentnav_unitree_stop */
  int32_t fault_code;     /**< Unitree error of the latched fault (3102 ...); 0 none */
  char fault[160];        /**< NUL-terminated reason of FAULT */
  uint32_t robot_readers; /**< readers matched on the request topic (the robot) */
  double commanded_vx, commanded_vy, commanded_wz; /**< target being streamed (clamped) */
  uint64_t velocity_sent, stops_sent, send_errors;
  uint64_t watchdog_trips;
  double last_command_time; /**< caller time of the latest set_velocity; -1 none */
  double last_stop_time;    /**< caller time the latest stop went out; -1 none */
  double last_trip_time;    /**< caller time of the latest watchdog stop; -1 none */
} intentnav_unitree_status;

/** Creates the client (no request is sent). INVALID_ARGUMENT naming the field for a bad
 *  robot, service, rate, watchdog, limit or domain; IO when Cyclone refuses the domain. */
INTENTNAV_API intentnav_status intentnav_unitree_create(const intentnav_unitree_config* config,
                                                        uint32_t api_version,
                                                        intentnav_unitree** out);
/** Same from YAML text (sections dds: and unitree:). */
INTENTNAV_API intentnav_status intentnav_unitree_create_from_yaml(const char* yaml_text,
                                                                  uint32_t api_version,
                                                                  intentnav_unitree** out);
INTENTNAV_API intentnav_status intentnav_unitree_create_from_file(const char* path,
                                                                  uint32_t api_version,
                                                                  intentnav_unitree** out);
/** Sends a stop when moving, then destroys; NULL is accepted and ignored. */
INTENTNAV_API void intentnav_unitree_destroy(intentnav_unitree* unitree);
/** As intentnav_ros2_waypoints_last_error. */
INTENTNAV_API const char* intentnav_unitree_last_error(const intentnav_unitree* unitree);

/** Blocks until the robot's request reader is discovered; TIMEOUT after timeout_s (finite,
 *  >= 0). */
INTENTNAV_API intentnav_status intentnav_unitree_wait_for_robot(intentnav_unitree* unitree,
                                                                double timeout_s);
/** The body twist to stream (vx forward, vy left m/s, wz rad/s), clamped per axis.
 *  NON_FINITE / TIME_BACKWARDS (now before the previous call's) change nothing. While an
 *  e-stop or fault is latched the target is recorded as a command (feeds the watchdog) but
 *  zero is streamed. */
INTENTNAV_API intentnav_status intentnav_unitree_set_velocity(intentnav_unitree* unitree, double vx,
                                                              double vy, double wz, double now);
/** Runs the watchdog and sends what is due. A failed send latches the fault (status) and is
 *  not an error of the call; NON_FINITE / TIME_BACKWARDS for a bad `now`. */
INTENTNAV_API intentnav_status intentnav_unitree_tick(intentnav_unitree* unitree, double now);
/** engaged != 0: sends a stop now and latches zero; 0 releases (the robot stays stopped until
 *  the next non-zero set_velocity). */
INTENTNAV_API intentnav_status intentnav_unitree_estop(intentnav_unitree* unitree, int32_t engaged,
                                                       double now);
/** Releases a latched fault (the robot stays stopped until the next non-zero target). */
INTENTNAV_API intentnav_status intentnav_unitree_clear_fault(intentnav_unitree* unitree,
                                                             double now);
/** A one-shot call (intentnav_unitree_command) that waits for the reply: INVALID_ARGUMENT for a
 *  command of the other robot; the robot's code as a status otherwise: 3102 NOT_READY, 3104
 *  TIMEOUT, 3204 INVALID_ARGUMENT, others IO (the message holds the number). */
INTENTNAV_API intentnav_status intentnav_unitree_call(intentnav_unitree* unitree, int32_t command,
                                                      int32_t argument);
INTENTNAV_API intentnav_status intentnav_unitree_get_status(const intentnav_unitree* unitree,
                                                            intentnav_unitree_status* status);

#ifdef __cplusplus
}
#endif

#endif /* INTENTNAV_INTENTNAV_DDS_H */
