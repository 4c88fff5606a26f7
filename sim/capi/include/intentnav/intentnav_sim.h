/*
 * IntentNav simulator — C API (C99), libintentnav-sim.so.MAJOR (Debian libintentnav-sim1,
 * headers in libintentnav-sim-dev).
 *
 * The synthetic world the SDK is benchmarked in, for vendors' samples, dry runs and tests:
 *  - ObjectNav episodes in seeded procedural houses: create one (split, house, episode),
 *    render depth, RGB and detections at the robot's camera, step the robot with a discrete
 *    action or a body velocity, read back its true pose, and score the episode (success,
 *    SPL, ...) against the simulator's ground truth;
 *  - a simulated CAN base (AgileX UGV v2 or two CiA 402 mecanum drives) reachable as a
 *    transport plug-in of intentnav_base (intentnav.h), with injectable conditions (RC
 *    override, e-stop, fault, silence, power cycle): test doubles, never in libintentnav.
 *
 * Conventions are intentnav.h's: every function returns an intentnav_status, no exception
 * crosses the boundary, structs start with struct_size, the caller owns every buffer and
 * passes its size (BUFFER_TOO_SMALL when it does not fit), SI units, world frame z up.
 * Errors are described by intentnav_sim_last_error() (this thread's latest failed call of
 * this library). The library does not need libintentnav at run time: it only shares its
 * header's types. The create functions take INTENTNAV_API_VERSION and refuse a header of
 * another major or a newer minor with VERSION_MISMATCH, as libintentnav does.
 * Threading: a handle is used by one thread at a time; distinct handles are independent.
 */
#ifndef INTENTNAV_INTENTNAV_SIM_H
#define INTENTNAV_INTENTNAV_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "intentnav/intentnav.h"

#define INTENTNAV_SIM_API __attribute__((visibility("default")))

#ifdef __cplusplus
extern "C" {
#endif

/** \return the library's version as MAJOR*10000 + MINOR*100 + PATCH (that of the SDK). */
INTENTNAV_SIM_API uint32_t intentnav_sim_version(void);
/** This thread's latest error of this library ("" when none); valid until its next call. */
INTENTNAV_SIM_API const char* intentnav_sim_last_error(void);

/* ------------------------------------------------ ObjectNav episodes ------------------ */
typedef struct intentnav_sim_episode intentnav_sim_episode;

/** Motion limits of step_velocity (the paper's robots). */
typedef enum intentnav_sim_motion_profile {
  INTENTNAV_SIM_WHEELED = 0,   /**< mecanum base: 0.8 m/s, 0.8 m/s lateral, 1.5 rad/s */
  INTENTNAV_SIM_QUADRUPED = 1, /**< Unitree Go2 */
  INTENTNAV_SIM_HUMANOID = 2   /**< Unitree G1 */
} intentnav_sim_motion_profile;

typedef struct intentnav_sim_episode_config {
  uint32_t struct_size;       /**< sizeof(intentnav_sim_episode_config) */
  const char* split;          /**< "train", "val" or "test" (default "val") */
  uint32_t house_index;       /**< the split's houses in order, from 0 */
  uint32_t episode_index;     /**< episode of the house, 0 .. episodes_per_house - 1 */
  int32_t episodes_per_house; /**< 1..1000, default 5 (as intentnav-sim bench: same ids) */
  int32_t width, height;      /**< camera pixels, 16..8192 (640 x 480) */
  double hfov;                /**< rad, horizontal field of view (79 deg) */
  double camera_height;       /**< m above the floor, level, along the body x (0.88) */
  int32_t motion_profile;     /**< intentnav_sim_motion_profile (WHEELED) */
  uint32_t seed;              /**< the detector's random stream (0) */
} intentnav_sim_episode_config;

/** Defaults for every field; sets struct_size. */
INTENTNAV_SIM_API void intentnav_sim_episode_config_init(intentnav_sim_episode_config* config);

/** Generates the house and its episodes and puts the robot at the episode's start.
 *  INVALID_ARGUMENT for an unknown split, a house or episode index out of range or a bad
 *  camera. */
INTENTNAV_SIM_API intentnav_status intentnav_sim_episode_create(
    const intentnav_sim_episode_config* config, uint32_t api_version, intentnav_sim_episode** out);
/** NULL is accepted and ignored. */
INTENTNAV_SIM_API void intentnav_sim_episode_destroy(intentnav_sim_episode* episode);

typedef struct intentnav_sim_episode_info {
  uint32_t struct_size; /**< sizeof(intentnav_sim_episode_info), set by the caller */
  char episode_id[64];  /**< NUL-terminated, e.g. "intentnav/house_100000/ep_0" */
  char goal[32];        /**< the goal category (intentnav_navigator_set_goal) */
  uint32_t house_seed;  /**< the house (intentnav-sim house --seed) */
  double start_x, start_y, start_yaw;
  double geodesic_distance; /**< m, start to the nearest goal view point */
  int32_t max_actions;      /**< the episode's action budget (500) */
  int32_t width, height;    /**< camera */
  double fx, fy, cx, cy;    /**< pinhole intrinsics, px */
  double camera_height;     /**< m */
  double forward_step;      /**< m of MOVE_FORWARD (0.25) */
  double turn_angle;        /**< rad of TURN_LEFT / TURN_RIGHT (30 deg) */
  double step_seconds;      /**< sim time of one discrete action (0.25 s) */
} intentnav_sim_episode_info;

INTENTNAV_SIM_API intentnav_status intentnav_sim_episode_get_info(
    const intentnav_sim_episode* episode, intentnav_sim_episode_info* info);

typedef struct intentnav_sim_state {
  uint32_t struct_size; /**< sizeof(intentnav_sim_state), set by the caller */
  double x, y, yaw;     /**< true body pose (m, rad), world */
  double time;          /**< s of sim time: step_seconds per action, duration per velocity step */
  int32_t actions;      /**< steps taken (discrete actions and velocity steps, STOP included) */
  int32_t collisions;   /**< steps whose translation was blocked */
  int32_t collided;     /**< the latest step was blocked */
  int32_t done;         /**< STOP was called, or max_actions * step_seconds s have passed */
} intentnav_sim_state;

INTENTNAV_SIM_API intentnav_status
intentnav_sim_episode_get_state(const intentnav_sim_episode* episode, intentnav_sim_state* state);

/** One discrete action (intentnav_action of intentnav.h): MOVE_FORWARD forward_step (a
 *  blocked move leaves the robot in place), TURN_LEFT / TURN_RIGHT turn_angle, STOP ends
 *  the episode. NOT_READY once done. */
INTENTNAV_SIM_API intentnav_status intentnav_sim_episode_step(intentnav_sim_episode* episode,
                                                              int32_t action);
/** Integrates body velocities (vx forward, vy left m/s, wz rad/s) for `duration` s (0..10]
 *  at the motion profile's rate, clamped to its limits; a blocked sub-step loses its
 *  translation. The episode's budget is sim time, max_actions * step_seconds (125 s) for
 *  both kinds of step: it is done when that much time has passed (call step(STOP) to stop
 *  earlier; STOP counts as an action). */
INTENTNAV_SIM_API intentnav_status intentnav_sim_episode_step_velocity(
    intentnav_sim_episode* episode, double vx, double vy, double wz, double duration);

typedef struct intentnav_sim_frame {
  uint32_t struct_size; /**< sizeof(intentnav_sim_frame), set by the caller */
  /** width * height float32 z-depths (m, clipped to [0.5, 5.0] as Habitat's), row-major;
   *  NULL: not copied. depth_size: bytes at depth. */
  float* depth;
  size_t depth_size;
  /** width * height * 3 bytes RGB8; NULL: not copied. rgb_size: bytes at rgb. */
  uint8_t* rgb;
  size_t rgb_size;
  /* Out: the camera's pose the frame was rendered at (for intentnav_depth_frame). */
  double camera_position[3];    /**< m, world (optical centre) */
  double camera_orientation[4]; /**< w, x, y, z (world <- optical frame) */
  double stamp;                 /**< s, the sim time of the frame */
  size_t detection_count;       /**< detections of this frame (get_detections) */
} intentnav_sim_frame;

/** Renders the camera at the robot's true pose, copies depth and RGB into the caller's
 *  buffers and runs the simulated detector. BUFFER_TOO_SMALL (nothing copied) when a buffer
 *  given is smaller than its image. */
INTENTNAV_SIM_API intentnav_status intentnav_sim_episode_render(intentnav_sim_episode* episode,
                                                                intentnav_sim_frame* frame);

/** The detections of the latest render as intentnav_detection elements (label and mask point
 *  into the episode, valid until its next render or destroy; ready for
 *  intentnav_navigator_push_detections). *count is always the number available;
 *  BUFFER_TOO_SMALL when capacity is below it. detections[0].struct_size sets the stride
 *  (0: sizeof(intentnav_detection)). */
INTENTNAV_SIM_API intentnav_status intentnav_sim_episode_get_detections(
    intentnav_sim_episode* episode, intentnav_detection* detections, size_t capacity,
    size_t* count);

typedef struct intentnav_sim_metrics {
  uint32_t struct_size; /**< sizeof(intentnav_sim_metrics), set by the caller */
  int32_t called_stop;
  int32_t success;                  /**< STOP within 0.1 m of a goal view point */
  double spl, soft_spl;             /**< fractions */
  double dtg;                       /**< m, geodesic distance to goal at the end (may be inf) */
  double geodesic_start;            /**< m */
  double path_length;               /**< m */
  double final_view_point_distance; /**< m, Euclidean, used for success */
  int32_t actions, collisions;
} intentnav_sim_metrics;

/** Scores the trajectory so far against the simulator's ground truth (the same metrics as
 *  intentnav-sim bench, without the navigator's explored area). */
INTENTNAV_SIM_API intentnav_status intentnav_sim_episode_get_metrics(
    const intentnav_sim_episode* episode, intentnav_sim_metrics* metrics);

/* ------------------------------------------------ simulated CAN base (testing) -------- */
typedef struct intentnav_sim_can_base intentnav_sim_can_base;

/** Conditions a simulated base can be put in. */
typedef enum intentnav_sim_can_condition {
  INTENTNAV_SIM_CAN_RC_OVERRIDE = 1, /**< a remote control takes over (AgileX) */
  INTENTNAV_SIM_CAN_ESTOP = 2,       /**< the base's own e-stop button (AgileX) */
  INTENTNAV_SIM_CAN_FAULT = 3,       /**< a motor-driver fault (cleared by clear_fault) */
  INTENTNAV_SIM_CAN_SILENT = 4,      /**< the base stops answering (feedback lost) */
  INTENTNAV_SIM_CAN_POWER_CYCLE = 5  /**< the base reboots (active is ignored) */
} intentnav_sim_can_condition;

/** The base a controller of `config` expects (protocol, omni when max_vy > 0), on an
 *  in-process bus. */
INTENTNAV_SIM_API intentnav_status intentnav_sim_can_base_create(
    const intentnav_base_config* config, uint32_t api_version, intentnav_sim_can_base** out);
/** Same for a YAML base configuration file (node ids, kinematics: configs/platform). */
INTENTNAV_SIM_API intentnav_status intentnav_sim_can_base_create_from_file(
    const char* path, uint32_t api_version, intentnav_sim_can_base** out);
/** Destroy the intentnav_base using its transport first. NULL is accepted and ignored. */
INTENTNAV_SIM_API void intentnav_sim_can_base_destroy(intentnav_sim_can_base* sim);

/** The host's end of the bus as a transport plug-in for intentnav_base_create_with_transport
 *  (valid while `sim` lives). Its poll advances the simulated base to the tick's time, so
 *  intentnav_base_tick drives it (TIME_BACKWARDS when that time goes back). */
INTENTNAV_SIM_API intentnav_status
intentnav_sim_can_base_transport(intentnav_sim_can_base* sim, intentnav_can_transport* transport);
/** Sets a condition (intentnav_sim_can_condition); INVALID_ARGUMENT for one the protocol's
 *  base does not have. */
INTENTNAV_SIM_API intentnav_status intentnav_sim_can_base_set(intentnav_sim_can_base* sim,
                                                              int32_t condition, int32_t active);
/** The true driven twist (what reached the wheels), base frame. */
INTENTNAV_SIM_API intentnav_status intentnav_sim_can_base_velocity(
    const intentnav_sim_can_base* sim, double* vx, double* vy, double* wz);

#ifdef __cplusplus
}
#endif

#endif /* INTENTNAV_INTENTNAV_SIM_H */
