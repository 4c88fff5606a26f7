/*
 * IntentNav SDK — C API (C99).
 *
 * Conventions
 *  - Every function returns an intentnav_status (values pinned forever; names from
 *    intentnav_status_name()). On error the handle's state is unchanged and
 *    intentnav_last_error() describes the failure.
 *  - No C++ exception, abort() or exit() ever crosses this boundary.
 *  - Public structs start with `uint32_t struct_size`: set it to sizeof(the struct) so the
 *    library can tell which fields a caller knows about when structs grow.
 *  - The caller owns every input buffer; it is copied or consumed before the call returns.
 *  - Units are SI (metres, radians, seconds). World frame: right-handed, z up (REP-103).
 *    Camera optical frame: x right, y down, z forward; depth is z-depth.
 *  - Map cells: resolution 0.05 m by default; a cell index (row, col) is global: col grows
 *    with world x, row grows as world y decreases (north-up images).
 *  - Thread safety: every function on one navigator may be called from any thread; calls
 *    on one handle are serialised internally. The log callback runs on the calling thread,
 *    the waypoint callback on the thread calling intentnav_navigator_update, and a selector
 *    plug-in on the navigator's worker thread.
 */
#ifndef INTENTNAV_INTENTNAV_H
#define INTENTNAV_INTENTNAV_H

#include <stddef.h>
#include <stdint.h>

#include "intentnav/intentnav_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- versioning ---------- */
#define INTENTNAV_VERSION_MAJOR 1
#define INTENTNAV_VERSION_MINOR 0
#define INTENTNAV_VERSION_PATCH 0
#define INTENTNAV_VERSION_NUMBER \
  (INTENTNAV_VERSION_MAJOR * 10000 + INTENTNAV_VERSION_MINOR * 100 + INTENTNAV_VERSION_PATCH)
/** Pass to the create functions: a library whose major differs, or whose minor is older
 *  than this header's, refuses with INTENTNAV_ERROR_VERSION_MISMATCH. */
#define INTENTNAV_API_VERSION INTENTNAV_VERSION_NUMBER

/** \return the library's version as MAJOR*10000 + MINOR*100 + PATCH. */
INTENTNAV_API uint32_t intentnav_version(void);
/** \return the library's version as "MAJOR.MINOR.PATCH" (static storage). */
INTENTNAV_API const char* intentnav_version_string(void);

/* ---------------------------------------------------------------- status codes -------- */
typedef enum intentnav_status {
  INTENTNAV_OK = 0,
  INTENTNAV_ERROR_NULL_ARGUMENT = 1,         /**< a required pointer was NULL */
  INTENTNAV_ERROR_INVALID_ARGUMENT = 2,      /**< a value or enum outside its domain */
  INTENTNAV_ERROR_NON_FINITE = 3,            /**< NaN or inf where a finite number is required */
  INTENTNAV_ERROR_BUFFER_TOO_SMALL = 4,      /**< output buffer or stride too small */
  INTENTNAV_ERROR_SIZE_MISMATCH = 5,         /**< image / scan dimensions or strides inconsistent */
  INTENTNAV_ERROR_UNSUPPORTED_ENCODING = 6,  /**< unknown pixel encoding */
  INTENTNAV_ERROR_TIME_BACKWARDS = 7,        /**< stamp older than the previous one of its stream */
  INTENTNAV_ERROR_POSE_UNAVAILABLE = 8,      /**< no pose history covers the stamp */
  INTENTNAV_ERROR_CONFIG_PARSE = 9,          /**< configuration text is not valid YAML */
  INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY = 10,   /**< configuration key the library does not know */
  INTENTNAV_ERROR_CONFIG_INVALID_VALUE = 11, /**< configuration value of wrong type or range */
  INTENTNAV_ERROR_VERSION_MISMATCH = 12,     /**< header and library versions incompatible */
  INTENTNAV_ERROR_STRUCT_SIZE = 13,          /**< struct_size smaller than the first version */
  INTENTNAV_ERROR_IO = 14,                   /**< file could not be opened or read */
  INTENTNAV_ERROR_OUT_OF_MEMORY = 15,
  INTENTNAV_ERROR_INTERNAL = 16, /**< a bug: please report the message */
  INTENTNAV_ERROR_INDEX_OUT_OF_RANGE = 17,
  INTENTNAV_ERROR_NOT_READY = 18,        /**< the call needs data not received yet (a pose) */
  INTENTNAV_ERROR_UNKNOWN_CATEGORY = 19, /**< a goal the configuration does not know */
  INTENTNAV_ERROR_TIMEOUT = 20,          /**< a wait ran out before the event */
  INTENTNAV_ERROR_SELECTOR_FAILED = 21,  /**< a selector failed or gave invalid probabilities */
  /** a stamp more than pose_history.max_time_jump s after the latest accepted one (0.5) */
  INTENTNAV_ERROR_TIME_JUMP = 22,
  /** a configuration path that is not a regular file, or one over 1 MiB (0.5) */
  INTENTNAV_ERROR_CONFIG_FILE_REJECTED = 23,
  /** a selector module that is not installed or does not load; the message names the file
   *  and the package that provides it (0.6) */
  INTENTNAV_ERROR_MODULE_NOT_FOUND = 24,
  /** a selector module built for another module ABI (intentnav_selector_module.h) (0.6) */
  INTENTNAV_ERROR_MODULE_VERSION = 25,
  /* Reserved: make the enum a full signed 32-bit type, so any int is a valid value. */
  INTENTNAV_STATUS_RESERVED_MIN_ = -2147483647 - 1,
  INTENTNAV_STATUS_RESERVED_MAX_ = 2147483647
} intentnav_status;

/** \return the upper-case name of a status ("TIME_BACKWARDS"); "UNKNOWN_STATUS" otherwise. */
INTENTNAV_API const char* intentnav_status_name(intentnav_status status);

typedef struct intentnav_navigator intentnav_navigator;

/** Message of the most recent failed call on `navigator` (any thread), or, with NULL, of
 *  this thread's most recent failed call that had no handle (create, log setup). A
 *  successful call does not clear it: read it right after the call that failed. Messages
 *  are printable ASCII, at most 512 bytes plus the status name; they quote configuration key
 *  names but never values or other file contents, and cut any echoed input to 64 bytes.
 *  \return a string valid until this thread's next intentnav_last_error() call; "" if none. */
INTENTNAV_API const char* intentnav_last_error(const intentnav_navigator* navigator);

/* ---------------------------------------------------------------- logging ------------- */
typedef enum intentnav_log_level {
  INTENTNAV_LOG_DEBUG = 0,
  INTENTNAV_LOG_INFO = 1,
  INTENTNAV_LOG_WARN = 2,
  INTENTNAV_LOG_ERROR = 3
} intentnav_log_level;

/** Log sink; runs on the thread that logs, must not call back into the library. */
typedef void (*intentnav_log_fn)(int32_t level, const char* message, void* user_data);

/** Routes the process-wide log to `fn` (NULL restores the stderr default).
 *  \param[in] min_level messages below this level are dropped.
 *  \return INTENTNAV_ERROR_INVALID_ARGUMENT for a level outside DEBUG..ERROR. */
INTENTNAV_API intentnav_status intentnav_set_log_callback(intentnav_log_fn fn, void* user_data,
                                                          int32_t min_level);

/* ---------------------------------------------------------------- lifecycle ----------- */
/** Creates a navigator from YAML configuration text (NULL or "" for the paper defaults).
 *  Unknown keys, wrong types and out-of-range values fail, naming the key.
 *  \param[in] api_version INTENTNAV_API_VERSION
 *  \param[out] out the new handle, NULL on failure. */
INTENTNAV_API intentnav_status intentnav_navigator_create(const char* yaml_text,
                                                          uint32_t api_version,
                                                          intentnav_navigator** out);
/** As intentnav_navigator_create, reading the YAML from a file. */
INTENTNAV_API intentnav_status intentnav_navigator_create_from_file(const char* path,
                                                                    uint32_t api_version,
                                                                    intentnav_navigator** out);
/** Destroys a navigator; NULL is accepted and ignored. */
INTENTNAV_API void intentnav_navigator_destroy(intentnav_navigator* navigator);

/* ---------------------------------------------------------------- sensor input -------- */
/** Body pose in the world frame. Stamps must strictly increase. */
typedef struct intentnav_pose {
  uint32_t struct_size;  /**< sizeof(intentnav_pose) */
  double stamp;          /**< s */
  double position[3];    /**< m, world */
  double orientation[4]; /**< unit quaternion w, x, y, z (world <- body) */
} intentnav_pose;

/** Pushes a pose into the pose history and moves the agent on the map. A stamp more than
 *  pose_history.max_time_jump (60 s) after the newest pose is INTENTNAV_ERROR_TIME_JUMP and
 *  changes nothing; a second stamp within that limit of the refused one is accepted (a real
 *  pause of the pose stream costs one pose). Quaternions whose
 *  norm is off by more than 1e-3 are rejected (INVALID_ARGUMENT), smaller errors normalised.
 *  Positions farther than 1e6 m from the origin are INVALID_ARGUMENT (the grid's range). */
INTENTNAV_API intentnav_status intentnav_navigator_push_pose(intentnav_navigator* navigator,
                                                             const intentnav_pose* pose);

typedef enum intentnav_depth_encoding {
  INTENTNAV_DEPTH_FLOAT32_M = 0, /**< float z-depth in metres; 0/NaN/inf/negative: no return */
  INTENTNAV_DEPTH_UINT16_MM = 1  /**< uint16 z-depth in millimetres; 0: no return */
} intentnav_depth_encoding;

typedef struct intentnav_depth_frame {
  uint32_t struct_size; /**< sizeof(intentnav_depth_frame) */
  double stamp;         /**< s; the body pose is interpolated from the pose history */
  const void* data;     /**< width x height pixels */
  int32_t width;
  int32_t height;
  size_t stride_bytes;          /**< bytes per row; 0 = tightly packed */
  int32_t encoding;             /**< intentnav_depth_encoding */
  double fx, fy, cx, cy;        /**< pinhole intrinsics in pixels (pixel centres on integers) */
  int32_t has_camera_pose;      /**< non-zero: use camera_* instead of body pose * mount */
  double camera_position[3];    /**< m, world (optical centre) */
  double camera_orientation[4]; /**< w, x, y, z (world <- optical frame) */
  /** Bytes readable at `data` (0.5; 0: unknown, not checked). When set, the frame's extent,
   *  stride_bytes * (height - 1) + width * bytes per pixel, must fit in it. Appended last:
   *  a caller built against an older header passes a smaller struct_size and is not checked. */
  size_t data_size;
} intentnav_depth_frame;

/** Integrates a depth frame (paper algorithm 1). Stamps may not go backwards, nor jump more
 *  than pose_history.max_time_jump past the previous frame (TIME_JUMP).
 *  \return INTENTNAV_ERROR_SIZE_MISMATCH for a side outside 1..8192, a stride below a row,
 *          above 1 MiB or not a multiple of the pixel size, or an extent that overflows;
 *          INTENTNAV_ERROR_BUFFER_TOO_SMALL when data_size is set and below the extent;
 *          INTENTNAV_ERROR_INVALID_ARGUMENT for implausible intrinsics (horizontal field of
 *          view outside 0.5..170 degrees, vertical above 170, fy / fx outside [0.5, 2], a
 *          principal point more than half the image outside it);
 *          INTENTNAV_ERROR_POSE_UNAVAILABLE when no pose lies within
 *          pose_history.max_interpolation_gap of the stamp (or it is past the newest by more
 *          than max_extrapolation): the frame is refused, never integrated at a stale pose. */
INTENTNAV_API intentnav_status intentnav_navigator_push_depth(intentnav_navigator* navigator,
                                                              const intentnav_depth_frame* frame);

typedef enum intentnav_point_frame {
  INTENTNAV_POINTS_SENSOR = 0, /**< points in the LiDAR frame; body pose * lidar mount applies */
  INTENTNAV_POINTS_WORLD = 1   /**< points already registered in the world frame */
} intentnav_point_frame;

typedef struct intentnav_lidar_scan {
  uint32_t struct_size; /**< sizeof(intentnav_lidar_scan) */
  double stamp;         /**< s */
  const float* points;  /**< x, y, z (m) per point */
  size_t count;         /**< points; at most 4 194 304 */
  size_t stride_floats; /**< floats between consecutive points; 0 means 3; at most 1024 */
  int32_t frame;        /**< intentnav_point_frame */
  /** Bytes readable at `points` (0.5; 0: unknown, not checked). When set,
   *  ((count - 1) * stride_floats + 3) * sizeof(float) must fit in it. Appended last. */
  size_t data_size;
} intentnav_lidar_scan;

/** Integrates a LiDAR scan (paper appendix D). Non-finite points are dropped.
 *  \return INTENTNAV_ERROR_SIZE_MISMATCH for a stride above 1024 floats or an extent that
 *          overflows; INTENTNAV_ERROR_BUFFER_TOO_SMALL when data_size is set and below the
 *          extent; POSE_UNAVAILABLE and TIME_JUMP as for depth frames. */
INTENTNAV_API intentnav_status intentnav_navigator_push_lidar(intentnav_navigator* navigator,
                                                              const intentnav_lidar_scan* scan);

/* ---------------------------------------------------------------- map output ---------- */
typedef enum intentnav_window {
  INTENTNAV_WINDOW_LOCAL = 0, /**< local_window cells (448) centred on the agent */
  INTENTNAV_WINDOW_GLOBAL = 1 /**< global_window cells (1344), stable, contains the agent */
} intentnav_window;

typedef enum intentnav_layer {
  INTENTNAV_LAYER_OCCUPANCY = 0,
  INTENTNAV_LAYER_EXPLORED = 1,
  INTENTNAV_LAYER_FOOTPRINT = 2, /**< current agent footprint */
  INTENTNAV_LAYER_TRAJECTORY = 3 /**< footprints visited so far */
} intentnav_layer;

typedef struct intentnav_window_info {
  uint32_t struct_size; /**< sizeof(intentnav_window_info) */
  int32_t width;        /**< cells */
  int32_t height;       /**< cells */
  int32_t row0;         /**< global row of the top (north) row */
  int32_t col0;         /**< global column of the left (west) column */
  double resolution;    /**< m per cell */
  double origin_x;      /**< world x of the window's west edge */
  double origin_y;      /**< world y of the window's north edge */
  int32_t agent_row;    /**< agent cell, relative to the window */
  int32_t agent_col;
} intentnav_window_info;

/** Describes a window. \return INTENTNAV_ERROR_NOT_READY before the first pose. */
INTENTNAV_API intentnav_status intentnav_navigator_get_window(const intentnav_navigator* navigator,
                                                              int32_t window,
                                                              intentnav_window_info* info);

/** Copies one layer of a window into `buffer` as 0 (false) / 255 (true), row-major.
 *  \param[in] stride bytes per row, >= width; 0 means width.
 *  \param[in] buffer_size must be >= stride * (height - 1) + width. */
INTENTNAV_API intentnav_status intentnav_navigator_read_layer(const intentnav_navigator* navigator,
                                                              int32_t window, int32_t layer,
                                                              uint8_t* buffer, size_t buffer_size,
                                                              size_t stride);

/* ---------------------------------------------------------------- frontiers ----------- */
typedef struct intentnav_frontier {
  uint32_t struct_size; /**< sizeof(intentnav_frontier) */
  double x;             /**< m, world; representative point: on the frontier and reachable */
  double y;
  int32_t row; /**< global cell of the representative point */
  int32_t col;
  uint32_t size_cells; /**< frontier cells */
} intentnav_frontier;

/** Extracts frontiers from the current map (configured window, default global) and keeps
 *  them on the handle for the getters below. Largest first, at most frontier.max_count.
 *  \param[out] count may be NULL. */
INTENTNAV_API intentnav_status intentnav_navigator_update_frontiers(intentnav_navigator* navigator,
                                                                    size_t* count);

/** Copies the frontiers of the last update. out[0].struct_size gives the element size the
 *  caller uses. With out == NULL and capacity == 0, only *count is set.
 *  \return INTENTNAV_ERROR_BUFFER_TOO_SMALL (and *count) when capacity is too small. */
INTENTNAV_API intentnav_status intentnav_navigator_get_frontiers(
    const intentnav_navigator* navigator, intentnav_frontier* out, size_t capacity, size_t* count);

/** Copies the cells of frontier `index` of the last update as (row, col) int32 pairs.
 *  \param[in] capacity_cells pairs that fit in `rowcol` (0 with NULL: query *count). */
INTENTNAV_API intentnav_status
intentnav_navigator_get_frontier_cells(const intentnav_navigator* navigator, size_t index,
                                       int32_t* rowcol, size_t capacity_cells, size_t* count);

/* ---------------------------------------------------------------- statistics ---------- */
typedef struct intentnav_map_stats {
  uint32_t struct_size;  /**< sizeof(intentnav_map_stats) */
  uint64_t tiles;        /**< allocated 64 x 64-cell tiles */
  uint64_t memory_bytes; /**< bytes held by tiles */
} intentnav_map_stats;

INTENTNAV_API intentnav_status
intentnav_navigator_get_map_stats(const intentnav_navigator* navigator, intentnav_map_stats* stats);

/* ---------------------------------------------------------------- RGB and detections -- */
typedef enum intentnav_pixel_encoding {
  INTENTNAV_PIXEL_RGB8 = 0, /**< 3 bytes per pixel, R G B */
  INTENTNAV_PIXEL_BGR8 = 1  /**< 3 bytes per pixel, B G R (OpenCV's order) */
} intentnav_pixel_encoding;

typedef struct intentnav_rgb_frame {
  uint32_t struct_size; /**< sizeof(intentnav_rgb_frame) */
  double stamp;         /**< s */
  const uint8_t* data;  /**< width x height pixels */
  int32_t width;
  int32_t height;
  size_t stride_bytes; /**< bytes per row; 0 = tightly packed */
  int32_t encoding;    /**< intentnav_pixel_encoding */
  int32_t panorama;    /**< non-zero: an equirectangular 2:1 panorama (reprojected to pinhole) */
  /** Pinhole intrinsics (px) of a non-panoramic frame, used to ray cast detection bearings on
   *  LiDAR-only robots; all zero: a centred pinhole with the configured camera_hfov. */
  double fx, fy, cx, cy;
  /** Bytes readable at `data` (0.5; 0: unknown, not checked). When set,
   *  stride_bytes * (height - 1) + width * 3 must fit in it. Appended last. */
  size_t data_size;
} intentnav_rgb_frame;

/** Pushes a colour frame; the latest one becomes the birth frame (visual memory) of the
 *  frontiers first seen after it. The pixels are copied. Stamps may not go backwards.
 *  \return INTENTNAV_ERROR_UNSUPPORTED_ENCODING for an encoding other than RGB8 / BGR8;
 *          INTENTNAV_ERROR_SIZE_MISMATCH for a side outside 1..16384, a stride below
 *          width * 3 or above 1 MiB, an extent that overflows or a panorama that is not 2:1;
 *          INTENTNAV_ERROR_BUFFER_TOO_SMALL when data_size is set and below the extent;
 *          INTENTNAV_ERROR_NON_FINITE for a non-finite stamp or intrinsics;
 *          INTENTNAV_ERROR_INVALID_ARGUMENT for implausible intrinsics (as for depth). */
INTENTNAV_API intentnav_status intentnav_navigator_push_rgb(intentnav_navigator* navigator,
                                                            const intentnav_rgb_frame* frame);

/** One object detection of the RGB frame, in its pixels. */
typedef struct intentnav_detection {
  uint32_t struct_size; /**< sizeof(intentnav_detection); the same for every element */
  const char* label;    /**< detector class name, e.g. "chair" (copied) */
  double confidence;    /**< in [0, 1] */
  int32_t x0, y0;       /**< box: top-left pixel, inclusive */
  int32_t x1, y1;       /**< box: bottom-right, exclusive; x1 > x0 and y1 > y0 */
  /** NULL: the whole box is the object. Otherwise (x1 - x0) * (y1 - y0) bytes, row-major
   *  inside the box, non-zero where the object is (copied). */
  const uint8_t* mask;
  /** Bytes readable at `mask` (0.5; 0: unknown, not checked). When set it must be at least
   *  (x1 - x0) * (y1 - y0). Appended last: older callers pass a smaller struct_size. */
  size_t mask_size;
} intentnav_detection;

/** Pushes the detections of the RGB frame taken at `stamp` (an empty list, count 0, is a
 *  frame in which nothing was detected: it counts towards losing an accepted target).
 *  Detections are localised with the latest depth frame when it is within
 *  selection.detection_sync (0.1 s) of `stamp`, otherwise by ray casting the box bearing in
 *  the LiDAR map (using the latest RGB frame's intrinsics).
 *  \param[in] detections count elements laid out with detections[0].struct_size bytes each;
 *             may be NULL when count is 0.
 *  \param[in] count at most 1024.
 *  \return INTENTNAV_ERROR_NOT_READY without a goal, or without a depth frame within
 *          selection.detection_sync of `stamp` and no LiDAR map;
 *          INTENTNAV_ERROR_INVALID_ARGUMENT for a confidence outside [0, 1], a negative,
 *          empty or inverted box, or a box of more than 2^26 pixels;
 *          INTENTNAV_ERROR_SIZE_MISMATCH for a box beyond the depth image;
 *          INTENTNAV_ERROR_BUFFER_TOO_SMALL for a mask_size (when set) below the box area.
 *          Availability is checked before the pose: without a depth frame in sync and
 *          without a LiDAR map the answer is NOT_READY even when the stamp has no pose. */
INTENTNAV_API intentnav_status
intentnav_navigator_push_detections(intentnav_navigator* navigator, double stamp,
                                    const intentnav_detection* detections, size_t count);

/* ---------------------------------------------------------------- decision loop ------- */
/** Navigator state; the values equal the C++ runtime::NavState. */
typedef enum intentnav_nav_state {
  INTENTNAV_STATE_IDLE = 0, /**< no goal */
  /** the panoramic start: turn in place (left). It ends when the pushed poses have turned
   *  selection.sweep_angle - sweep_tolerance, or selection.sweep_timeout s (default 60, of
   *  update's `now`) after its first update, logged as a warning: then the navigator decides
   *  on the map seen so far. */
  INTENTNAV_STATE_SWEEPING = 1,
  INTENTNAV_STATE_DECIDING = 2,   /**< waiting for the first decision of the episode */
  INTENTNAV_STATE_NAVIGATING = 3, /**< following the waypoint */
  INTENTNAV_STATE_STOP = 4,       /**< the verified target is reached */
  INTENTNAV_STATE_EXHAUSTED = 5   /**< no reachable candidate is left */
} intentnav_nav_state;

/** Why a decision was requested; the values equal the C++ runtime::Trigger. */
typedef enum intentnav_trigger {
  INTENTNAV_TRIGGER_NONE = 0,
  INTENTNAV_TRIGGER_FIRST = 1,            /**< the first decision of the episode */
  INTENTNAV_TRIGGER_REACHED_WAYPOINT = 2, /**< the followed frontier was reached */
  INTENTNAV_TRIGGER_PERIODIC = 3,         /**< the re-decision period elapsed */
  INTENTNAV_TRIGGER_NEW_TARGET = 4,       /**< a target was freshly accepted */
  INTENTNAV_TRIGGER_REQUESTED = 5         /**< intentnav_navigator_request_decision */
} intentnav_trigger;

/** Starts a search for `category` (an ObjectNav goal, e.g. "chair"): clears the target,
 *  decisions and visual memory (not the map) and begins with the panoramic sweep when
 *  selection.sweep_angle > 0.
 *  \return INTENTNAV_ERROR_UNKNOWN_CATEGORY for a category outside target.categories (the
 *          HM3D and MP3D ObjectNav goals by default). */
INTENTNAV_API intentnav_status intentnav_navigator_set_goal(intentnav_navigator* navigator,
                                                            const char* category);

/** Forgets the map, poses, visual memory, goal and the frontiers kept by
 *  intentnav_navigator_update_frontiers (a new episode in a new place). The selector
 *  plug-in, the waypoint callback and the latency statistics are kept. */
INTENTNAV_API intentnav_status intentnav_navigator_reset(intentnav_navigator* navigator);

/** Output of intentnav_navigator_update. */
typedef struct intentnav_update_result {
  uint32_t struct_size;    /**< sizeof(intentnav_update_result), set by the caller */
  int32_t state;           /**< intentnav_nav_state */
  int32_t has_waypoint;    /**< 1 when waypoint_x/y are valid */
  int32_t is_target;       /**< 1 when the waypoint is the verified target */
  double waypoint_x;       /**< m, world */
  double waypoint_y;       /**< m, world */
  uint64_t decision;       /**< id of the decision that chose the waypoint (0: none yet) */
  int32_t new_decision;    /**< 1 when a decision was applied during this call */
  int32_t trigger;         /**< intentnav_trigger of the decision requested in this call */
  int32_t candidate_count; /**< candidates of the latest decision */
} intentnav_update_result;

/** Applies a finished selection, checks the decision triggers and, when one fires, hands a
 *  new candidate set to the worker thread; never waits for the selector. Waypoint events
 *  are delivered (intentnav_navigator_set_waypoint_callback) on this thread before it returns.
 *  Without a goal the state is IDLE and nothing else happens.
 *  \param[in] now s, the clock of the sensor stamps (finite).
 *  \param[out] result filled on success and on INTENTNAV_ERROR_SELECTOR_FAILED (the state
 *              without the failed decision); unchanged on any other error.
 *  \return INTENTNAV_ERROR_SELECTOR_FAILED, once, on the call that would have applied a
 *          failed selection (a plug-in returning an error or invalid probabilities) when
 *          selection.fallback is none: no waypoint is taken from it, and later updates check
 *          the triggers as usual (intentnav_navigator_request_decision forces a new
 *          decision); INTENTNAV_ERROR_TIMEOUT likewise for a selection abandoned after
 *          selection.timeout s of `now`; INTENTNAV_ERROR_TIME_BACKWARDS when `now` is older
 *          than the previous update's (nothing changes); INTENTNAV_ERROR_TIME_JUMP when it
 *          is more than pose_history.max_time_jump after it (nothing changes);
 * INTENTNAV_ERROR_NOT_READY with a goal but no pose yet. */
INTENTNAV_API intentnav_status intentnav_navigator_update(intentnav_navigator* navigator,
                                                          double now,
                                                          intentnav_update_result* result);

/** Blocks until no selection is in flight or `timeout_s` seconds passed. For deterministic
 *  offline runs: update(); wait_for_decision(); update().
 *  Must not be called from a selector plug-in.
 *  \param[in] timeout_s finite (else NON_FINITE), >= 0 (else INVALID_ARGUMENT).
 *  \return INTENTNAV_ERROR_TIMEOUT when the selection is still running at the timeout. */
INTENTNAV_API intentnav_status intentnav_navigator_wait_for_decision(intentnav_navigator* navigator,
                                                                     double timeout_s);

/** Forces a decision at the next update (trigger REQUESTED); NOT_READY without a goal.
 *  \param[in] blacklist_current non-zero: the followed frontier proved unreachable (the
 *             follower gave up); it is not offered again in this episode. */
INTENTNAV_API intentnav_status intentnav_navigator_request_decision(intentnav_navigator* navigator,
                                                                    int32_t blacklist_current);

/* ---------------------------------------------------------------- last decision ------- */
typedef enum intentnav_candidate_type {
  INTENTNAV_CANDIDATE_FRONTIER = 0,
  INTENTNAV_CANDIDATE_TARGET = 1 /**< the verified target; always the last candidate */
} intentnav_candidate_type;

/** One candidate of a decision: frontiers in extraction order, then the target. */
typedef struct intentnav_candidate {
  uint32_t struct_size;   /**< sizeof(intentnav_candidate) */
  int32_t id;             /**< position in the set: the prompt's <id_k> token */
  int32_t type;           /**< intentnav_candidate_type */
  int32_t inside_crop;    /**< 0: beyond the local crop, drawn on its border */
  double x;               /**< m, world */
  double y;               /**< m, world */
  int32_t row;            /**< global map cell */
  int32_t col;            /**< global map cell */
  double pixel_row;       /**< px in the local BEV crop */
  double pixel_col;       /**< px in the local BEV crop */
  double feature[3];      /**< eq. 4: distance / crop width, sin and cos of the bearing */
  double geodesic;        /**< m from the agent; NaN when not computed */
  uint32_t frontier_size; /**< cells (frontiers only) */
  int32_t chosen;         /**< 1 for the chosen candidate (0 while unresolved, in a request) */
  double probability;     /**< the selector's output (0 while unresolved, in a selector request) */
  /** 1 for the frontier nearest the waypoint being followed (within 1.5 m): the previous
   *  decision's intent, which a policy may keep. Appended last: a caller built against an
   *  older header passes a smaller struct_size and does not receive it. */
  int32_t followed;
  /** m from the nearest point of the agent's own trajectory (NaN before it has one): small
   *  for a frontier in a room already walked through. Appended last, like `followed`. */
  double trajectory_distance;
} intentnav_candidate;

/** Summary of the latest decision. */
typedef struct intentnav_decision_info {
  uint32_t struct_size; /**< sizeof(intentnav_decision_info) */
  int32_t trigger;      /**< intentnav_trigger */
  uint64_t id;          /**< decision id, as in intentnav_update_result.decision */
  double stamp;         /**< s, the update time that requested it */
  int32_t chosen;       /**< index of the chosen candidate; -1 while unresolved or failed */
  uint32_t candidate_count;
} intentnav_decision_info;

/** Describes the latest decision. \return INTENTNAV_ERROR_NOT_READY before the first. */
INTENTNAV_API intentnav_status intentnav_navigator_get_decision(
    const intentnav_navigator* navigator, intentnav_decision_info* info);

/** \param[out] count candidates of the latest decision.
 *  \return INTENTNAV_ERROR_NOT_READY before the first decision. */
INTENTNAV_API intentnav_status
intentnav_navigator_get_candidate_count(const intentnav_navigator* navigator, size_t* count);

/** Copies candidate `index` of the latest decision.
 *  \return INTENTNAV_ERROR_NOT_READY before the first decision,
 *          INTENTNAV_ERROR_INDEX_OUT_OF_RANGE for index >= the candidate count. */
INTENTNAV_API intentnav_status intentnav_navigator_get_candidate(
    const intentnav_navigator* navigator, size_t index, intentnav_candidate* candidate);

/** Copies the memory image (the frame in which the candidate was first seen) of candidate
 *  `index` of the latest decision, RGB8, tightly packed (width * 3 bytes per row).
 *  \param[in] rgb NULL with capacity 0: only *width and *height are set (a size query).
 *  \param[in] capacity bytes at rgb; must be >= width * height * 3.
 *  \return INTENTNAV_ERROR_BUFFER_TOO_SMALL (with *width and *height set) when capacity is
 *          too small; INTENTNAV_ERROR_NOT_READY before the first decision;
 *          INTENTNAV_ERROR_INDEX_OUT_OF_RANGE for a bad index or a candidate without image
 *          (none was stored, e.g. no RGB frame before it was first seen). */
INTENTNAV_API intentnav_status intentnav_navigator_get_candidate_image(
    const intentnav_navigator* navigator, size_t index, uint8_t* rgb, size_t capacity,
    int32_t* width, int32_t* height);

/** Renders the current local crop as the policy sees it (RGB8, 448 x 448 by default,
 *  tightly packed) with the latest decision's candidates; the agent is a red arrow.
 *  \param[in] draw_ids non-zero: write each candidate's id next to its dot.
 *  \param[in] rgb NULL with capacity 0: only *width and *height are set (a size query).
 *  \return INTENTNAV_ERROR_BUFFER_TOO_SMALL (with *width and *height set) when capacity is
 *          below width * height * 3; INTENTNAV_ERROR_NOT_READY before the first pose. */
INTENTNAV_API intentnav_status intentnav_navigator_render_bev(const intentnav_navigator* navigator,
                                                              int32_t draw_ids, uint8_t* rgb,
                                                              size_t capacity, int32_t* width,
                                                              int32_t* height);

/** Renders as intentnav_navigator_render_bev and writes a PNG.
 *  \return INTENTNAV_ERROR_INVALID_ARGUMENT for a path not ending in ".png" (any case;
 *          PNG only, never another format chosen by the extension);
 *          INTENTNAV_ERROR_IO when the file cannot be written. */
INTENTNAV_API intentnav_status intentnav_navigator_save_bev_png(
    const intentnav_navigator* navigator, int32_t draw_ids, const char* path);

/** Copies the prompt text of the latest decision (paper appendix G), NUL-terminated.
 *  \param[in] text NULL with capacity 0: only *length is set (a size query).
 *  \param[out] length characters, excluding the NUL.
 *  \return INTENTNAV_ERROR_BUFFER_TOO_SMALL (with *length set) when capacity < *length + 1;
 *          INTENTNAV_ERROR_NOT_READY before the first decision. */
INTENTNAV_API intentnav_status intentnav_navigator_get_prompt(const intentnav_navigator* navigator,
                                                              char* text, size_t capacity,
                                                              size_t* length);

/* ---------------------------------------------------------------- selector plug-in ---- */
/** A read-only RGB8 image owned by the library. */
typedef struct intentnav_image_view {
  const uint8_t* data; /**< NULL when there is no image */
  int32_t width;
  int32_t height;
  size_t stride_bytes; /**< bytes per row (>= width * 3) */
} intentnav_image_view;

/** What a selector plug-in sees. Every pointer is valid only during the callback. */
typedef struct intentnav_selector_request {
  uint32_t struct_size;   /**< sizeof(intentnav_selector_request) of the library */
  const char* goal;       /**< the goal category */
  double agent_x;         /**< m, world */
  double agent_y;         /**< m, world */
  double agent_yaw;       /**< rad, CCW from world +x */
  size_t candidate_count; /**< 1 .. 32; frontiers first, the verified target last */
  /** candidate_count elements, candidate_stride bytes apart (index them as
   *  (const intentnav_candidate*)((const char*)candidates + k * candidate_stride)). */
  const intentnav_candidate* candidates;
  size_t candidate_stride;
  const char* prompt;       /**< the appendix G prompt (NUL-terminated) */
  size_t prompt_length;     /**< characters, excluding the NUL */
  intentnav_image_view bev; /**< the BEV render the prompt describes (448 x 448 by default) */
  /** With plugin.wants_images: candidate_count memory images (the <image_ego> of each
   *  candidate block; data NULL for a candidate without one). Otherwise NULL. */
  const intentnav_image_view* images;
  /** candidate_count memory-frame identities (0: the candidate has none), unique for the
   *  navigator's lifetime: a selector may cache per-frame work under them. Appended in 0.6:
   *  read it only when struct_size covers it. */
  const uint64_t* image_ids;
} intentnav_selector_request;

/** Selector callback. Runs on the navigator's worker thread, never on the caller's, while
 *  the navigator is not locked: it may call other functions of the navigator, except
 *  intentnav_navigator_wait_for_decision (it would wait for itself) and _destroy.
 *  \param[out] probabilities candidate_count doubles, zero-initialised: write one
 *              probability per candidate, finite and >= 0, summing to 1 (within 1e-6); the
 *              decision is drawn from them (argmax for one-hot outputs).
 *  \return INTENTNAV_OK. Any other status, or non-finite, negative or non-normalised
 *          probabilities, fail the decision: the intentnav_navigator_update that would have
 *          applied it returns INTENTNAV_ERROR_SELECTOR_FAILED and its last error names the
 *          plug-in and the cause; with selection.fallback set (nearest, heading or random)
 *          that baseline decides on the same candidates instead and update succeeds. A call
 *          that has not returned selection.timeout seconds (of update's `now`) after the
 *          request is abandoned the same way (INTENTNAV_ERROR_TIMEOUT without a fallback);
 *          its late answer is discarded. */
typedef intentnav_status (*intentnav_select_fn)(const intentnav_selector_request* request,
                                                double* probabilities, void* user_data);

typedef struct intentnav_selector_plugin {
  uint32_t struct_size; /**< sizeof(intentnav_selector_plugin) */
  const char* name;     /**< copied; NULL: "c_plugin" */
  intentnav_select_fn select;
  void* user_data;      /**< passed to select */
  int32_t wants_images; /**< non-zero: decode each candidate's memory image (costly) */
} intentnav_selector_plugin;

/** Replaces the navigator's selector with a C plug-in (copied); NULL restores the configured
 *  baseline (selection.selector). A decision already in flight is still resolved by the
 *  previous selector, so keep its user_data valid until intentnav_navigator_wait_for_decision
 *  returned INTENTNAV_OK after the replacement, or until the navigator is destroyed. A
 *  select call abandoned by the watchdog (selection.timeout) keeps running on a detached
 *  thread: its user_data must stay valid until that call returns, even after _destroy
 *  (which waits at most selection.timeout seconds for it).
 *  \return INTENTNAV_ERROR_NULL_ARGUMENT when plugin->select is NULL. */
INTENTNAV_API intentnav_status intentnav_navigator_set_selector(
    intentnav_navigator* navigator, const intentnav_selector_plugin* plugin);

/** Replaces the navigator's selector with a built-in baseline ("random", "nearest",
 *  "heading") or a selector module ("learned", or a third party's NAME), as
 *  selection.selector would at create; a module is loaded with dlopen the first time any
 *  navigator asks for it (intentnav_selector_module.h: naming, search path, contract). The
 *  module instance gets selection.model and selection.seed. In-flight decisions behave as
 *  with intentnav_navigator_set_selector. On failure the current selector stays.
 *  \return INTENTNAV_ERROR_INVALID_ARGUMENT for a malformed name,
 *          INTENTNAV_ERROR_MODULE_NOT_FOUND when no loadable libintentnav-NAME.so.MAJOR is
 *          found (the message names the package for the project's own modules),
 *          INTENTNAV_ERROR_MODULE_VERSION for a module of another ABI, or the module's own
 *          status (IO for a missing model, ...). (0.6) */
INTENTNAV_API intentnav_status intentnav_navigator_load_selector(intentnav_navigator* navigator,
                                                                 const char* selector);

/* ---------------------------------------------------------------- waypoint events ----- */
typedef enum intentnav_waypoint_event_kind {
  INTENTNAV_EVENT_NEW_WAYPOINT = 0,    /**< a decision chose a new waypoint */
  INTENTNAV_EVENT_TARGET_ACCEPTED = 1, /**< a target was verified */
  INTENTNAV_EVENT_TARGET_LOST = 2,     /**< the accepted target was removed */
  INTENTNAV_EVENT_STOP = 3,            /**< the target is reached */
  INTENTNAV_EVENT_EXHAUSTED = 4        /**< nothing is left to explore */
} intentnav_waypoint_event_kind;

typedef struct intentnav_waypoint_event {
  uint32_t struct_size; /**< sizeof(intentnav_waypoint_event) of the library */
  int32_t kind;         /**< intentnav_waypoint_event_kind */
  double stamp;         /**< s, the `now` of the update that emitted it */
  double x;             /**< m, world: the waypoint */
  double y;
  int32_t is_target;
  uint64_t decision; /**< id of the decision */
} intentnav_waypoint_event;

/** Waypoint event sink. Runs on the thread calling intentnav_navigator_update, before that
 *  call returns and while the navigator is not locked (it may call back into the navigator,
 *  but not destroy it); the event is valid during the callback only. */
typedef void (*intentnav_waypoint_fn)(const intentnav_waypoint_event* event, void* user_data);

/** Registers the waypoint callback (one per navigator); NULL fn unregisters. */
INTENTNAV_API intentnav_status intentnav_navigator_set_waypoint_callback(
    intentnav_navigator* navigator, intentnav_waypoint_fn fn, void* user_data);

/* ---------------------------------------------------------------- planning ------------ */
/** Plans a path from the agent to (goal_x, goal_y) on the current map (obstacles inflated by
 *  planner.robot_radius, poses checked against the robot footprint; a colliding path is cut
 *  before the first collision).
 *  \param[out] xy capacity_points (x, y) pairs, m, world, agent first; NULL with
 *              capacity_points 0: only *count is set (a size query).
 *  \param[out] count points of the path.
 *  \return INTENTNAV_ERROR_NOT_READY when the goal is unreachable (or before the first
 *          pose); INTENTNAV_ERROR_BUFFER_TOO_SMALL (with *count) when capacity is too small. */
INTENTNAV_API intentnav_status intentnav_navigator_plan_path(const intentnav_navigator* navigator,
                                                             double goal_x, double goal_y,
                                                             double* xy, size_t capacity_points,
                                                             size_t* count);

/* ---------------------------------------------------------------- latency ------------- */
/** Modules timed by the navigator; the values equal the C++ runtime::LatencyModule. */
typedef enum intentnav_latency_module {
  INTENTNAV_LATENCY_MAP_UPDATE = 0, /**< one depth or LiDAR frame integrated */
  INTENTNAV_LATENCY_FRONTIERS = 1,  /**< frontier extraction and birth-frame bookkeeping */
  INTENTNAV_LATENCY_RENDER = 2,     /**< BEV render of a decision */
  INTENTNAV_LATENCY_SELECTION = 3,  /**< the selector call on the worker thread */
  INTENTNAV_LATENCY_CYCLE = 4,      /**< one decision cycle on the caller's thread */
  /* The stages of a selector module that talks to a server (the VLM selector; a module's
   * optional last_timing, intentnav_selector_module.h); count 0 for other selectors. */
  INTENTNAV_LATENCY_SELECTOR_ENCODE = 5,    /**< building the request (images included) */
  INTENTNAV_LATENCY_SELECTOR_TRANSPORT = 6, /**< network and the server's work */
  INTENTNAV_LATENCY_SELECTOR_PARSE = 7      /**< reading and checking the answer */
} intentnav_latency_module;

typedef struct intentnav_latency {
  uint32_t struct_size; /**< sizeof(intentnav_latency) */
  uint64_t count;       /**< samples */
  double mean_ms;
  double std_ms;
  double median_ms; /**< over a bounded reservoir of samples */
  double max_ms;
} intentnav_latency;

/** Latency of one module since creation or intentnav_navigator_reset_latency (a reset of
 *  the episode keeps it). \return INTENTNAV_ERROR_INVALID_ARGUMENT for an unknown module. */
INTENTNAV_API intentnav_status intentnav_navigator_get_latency(const intentnav_navigator* navigator,
                                                               int32_t module,
                                                               intentnav_latency* latency);

/** Clears the latency statistics of every module. */
INTENTNAV_API intentnav_status intentnav_navigator_reset_latency(intentnav_navigator* navigator);

/* ---------------------------------------------------------------- selector health ----- */
/** Selector health since creation (a reset of the episode keeps it, like the latency): how
 *  many selections went to the worker and how each ended. A plug-in that errs, answers
 *  garbage or hangs shows here long before it shows in the robot's behaviour. (0.4) */
typedef struct intentnav_selector_stats {
  uint32_t struct_size;  /**< sizeof(intentnav_selector_stats) */
  uint64_t requests;     /**< selections handed to the worker */
  uint64_t answered;     /**< valid answers applied */
  uint64_t errors;       /**< the selector returned an error status or threw */
  uint64_t invalid;      /**< wrong size, non-finite, negative or not summing to 1 */
  uint64_t timeouts;     /**< abandoned after selection.timeout */
  uint64_t fallbacks;    /**< decisions made by selection.fallback instead */
  uint64_t stale;        /**< answers for an older decision or episode (discarded) */
  uint64_t late_answers; /**< answers of abandoned selectors that arrived later (discarded) */
  uint64_t hung_workers; /**< abandoned worker threads still blocked in a selector */
} intentnav_selector_stats;

INTENTNAV_API intentnav_status intentnav_navigator_get_selector_stats(
    const intentnav_navigator* navigator, intentnav_selector_stats* stats);

/* ---------------------------------------------------------------- waypoint follower --- */
/** Turns the navigator's decisions into motion: plans a path to the followed waypoint
 *  (intentnav_navigator_plan_path), follows it and replans when the waypoint changes,
 *  periodically and when stuck; turns in place while sweeping or deciding, stops on STOP
 *  or EXHAUSTED. A follower is bound to one navigator, which must outlive it. Errors of
 *  follower calls are recorded in that navigator's last error
 *  (intentnav_last_error(navigator)); with a NULL follower, in this thread's. Calls on one
 *  follower are serialised internally. */
typedef struct intentnav_follower intentnav_follower;

/** Habitat discrete actions. */
typedef enum intentnav_action {
  INTENTNAV_ACTION_STOP = 0,
  INTENTNAV_ACTION_MOVE_FORWARD = 1,
  INTENTNAV_ACTION_TURN_LEFT = 2,
  INTENTNAV_ACTION_TURN_RIGHT = 3
} intentnav_action;

typedef enum intentnav_follow_outcome {
  INTENTNAV_FOLLOW_MOVING = 0,     /**< a command toward the waypoint */
  INTENTNAV_FOLLOW_TURNING = 1,    /**< sweeping or waiting for a decision */
  INTENTNAV_FOLLOW_STOPPED = 2,    /**< STOP (target reached) or nothing left to explore */
  INTENTNAV_FOLLOW_UNREACHABLE = 3 /**< no path to the waypoint now: a turn in place */
} intentnav_follow_outcome;

typedef struct intentnav_follower_options {
  uint32_t struct_size;     /**< sizeof(intentnav_follower_options) */
  double lookahead;         /**< m along the path (> 0; default 0.5) */
  double turn_angle;        /**< rad, the discrete turn step (0 .. pi; default 30 deg) */
  double goal_tolerance;    /**< m: path end reached (> 0; default 0.25) */
  double max_speed;         /**< m/s, velocity mode (> 0; default 0.5) */
  double max_turn_rate;     /**< rad/s (> 0; default 1.0) */
  double heading_gain;      /**< 1/s (> 0; default 1.5) */
  int32_t stuck_steps;      /**< commands without progress -> stuck (>= 1; default 8) */
  double stuck_distance;    /**< m of progress that counts (>= 0; default 0.05) */
  int32_t replan_period;    /**< commands between replans of one waypoint (>= 1; default 8) */
  int32_t max_failed_plans; /**< planning failures before a new decision is wanted (>= 1; 3) */
  double sweep_turn_rate;   /**< rad/s while sweeping, velocity mode (> 0; default 0.8) */
} intentnav_follower_options;

/** Fills `options` with the defaults (struct_size must be set). */
INTENTNAV_API intentnav_status
intentnav_follower_options_default(intentnav_follower_options* options);

/** Creates a follower for `navigator`.
 *  \param[in] options NULL for the defaults.
 *  \param[out] out the new follower, NULL on failure.
 *  \return INTENTNAV_ERROR_INVALID_ARGUMENT / NON_FINITE for an option out of range. */
INTENTNAV_API intentnav_status intentnav_follower_create(intentnav_navigator* navigator,
                                                         const intentnav_follower_options* options,
                                                         intentnav_follower** out);
/** Destroys a follower; NULL is accepted and ignored. */
INTENTNAV_API void intentnav_follower_destroy(intentnav_follower* follower);

/** Next discrete action for the agent at (x, y, yaw) given the latest update result. When
 *  the path to a frontier ends short of it, the follower turns and requests a new decision
 *  on the navigator (intentnav_navigator_request_decision), which the next update makes.
 *  \param[in] update as filled by intentnav_navigator_update.
 *  \param[out] action intentnav_action.
 *  \param[out] outcome intentnav_follow_outcome; may be NULL. */
INTENTNAV_API intentnav_status intentnav_follower_next_action(intentnav_follower* follower,
                                                              const intentnav_update_result* update,
                                                              double x, double y, double yaw,
                                                              int32_t* action, int32_t* outcome);

/** Same as body velocities (pure pursuit with limits): vx forward, vy left (m/s), wz (rad/s).
 *  \param[out] outcome intentnav_follow_outcome; may be NULL. */
INTENTNAV_API intentnav_status intentnav_follower_next_velocity(
    intentnav_follower* follower, const intentnav_update_result* update, double x, double y,
    double yaw, double* vx, double* vy, double* wz, int32_t* outcome);

typedef struct intentnav_follower_info {
  uint32_t struct_size;       /**< sizeof(intentnav_follower_info) */
  int32_t wants_new_decision; /**< 1: call intentnav_navigator_request_decision(nav, 1) */
  int32_t replans;
  int32_t stuck_events;
  uint32_t path_points; /**< points of the path being followed */
} intentnav_follower_info;

INTENTNAV_API intentnav_status intentnav_follower_get_info(const intentnav_follower* follower,
                                                           intentnav_follower_info* info);

/** Forgets the path and counters (a new episode). */
INTENTNAV_API intentnav_status intentnav_follower_reset(intentnav_follower* follower);

/* ------------------------------------------------ base controller (CAN wheeled bases) -- */
/* A wheeled base on a CAN bus, driven safely: velocity commands or the navigator's
 * waypoints (followed with the SDK planner and path follower) become protocol frames at the
 * command rate, after velocity and acceleration limits. A watchdog commands zero velocity
 * when the command / navigator update, the pose (waypoint mode) or the base's feedback is
 * older than its timeout (default 0.3 s, below the bases' own 0.5 s); an e-stop latches zero
 * until released. State changes and faults go to the log callback and to
 * intentnav_base_get_status. Time is the caller's clock in seconds (monotonic).
 * Threading: one thread per base handle; the navigator may be used from other threads. */
typedef struct intentnav_base intentnav_base;

typedef enum intentnav_base_protocol {
  INTENTNAV_BASE_AGILEX = 0,        /**< AgileX UGV protocol v2 (Scout, Tracer, Hunter, Ranger) */
  INTENTNAV_BASE_CIA402_MECANUM = 1 /**< two CANopen CiA 402 dual-channel drives, mecanum */
} intentnav_base_protocol;

typedef enum intentnav_base_state {
  INTENTNAV_BASE_DISCONNECTED = 0, /**< nothing heard yet, or disabled */
  INTENTNAV_BASE_ENABLING = 1,     /**< enable sequence running */
  INTENTNAV_BASE_READY = 2,        /**< accepts motion commands */
  INTENTNAV_BASE_FAULT = 3,        /**< the base reports a fault (see fault, fault_code) */
  INTENTNAV_BASE_OVERRIDDEN = 4,   /**< a remote control has taken over */
  INTENTNAV_BASE_ESTOP = 5         /**< the base's own emergency stop is engaged */
} intentnav_base_state;

typedef enum intentnav_base_stop {
  INTENTNAV_BASE_STOP_NONE = 0,             /**< driving */
  INTENTNAV_BASE_STOP_ESTOP = 1,            /**< intentnav_base_estop(base, 1, ...) */
  INTENTNAV_BASE_STOP_COMMAND_STALE = 2,    /**< no velocity / update within command_timeout */
  INTENTNAV_BASE_STOP_POSE_STALE = 3,       /**< waypoint mode: no pose within pose_timeout */
  INTENTNAV_BASE_STOP_FEEDBACK_STALE = 4,   /**< no feedback frame within feedback_timeout */
  INTENTNAV_BASE_STOP_DRIVER_NOT_READY = 5, /**< enabling, fault, override or base e-stop */
  INTENTNAV_BASE_STOP_IDLE = 6              /**< no command yet */
} intentnav_base_stop;

typedef struct intentnav_base_config {
  uint32_t struct_size; /**< sizeof(intentnav_base_config) */
  int32_t protocol;     /**< intentnav_base_protocol */
  /** "socketcan:<interface>" (e.g. "socketcan:can0") or "slcan:<device>" (e.g.
   *  "slcan:/dev/ttyACM0"). Any other bus, including the simulator's in-process base, is a
   *  transport plug-in (intentnav_base_create_with_transport); 1.0 removed "sim". */
  const char* transport;
  uint32_t slcan_bitrate;        /**< bit/s for slcan, default 500000 */
  double max_vx, max_vy, max_wz; /**< |limits|: m/s, m/s, rad/s (0.5, 0, 1.0) */
  double max_ax, max_ay, max_aw; /**< acceleration limits: m/s^2, m/s^2, rad/s^2 (1, 1, 2) */
  double command_rate;           /**< Hz, default 50 (raised to the protocol's minimum) */
  double command_timeout;        /**< s, default 0.3 */
  double pose_timeout;           /**< s, default 0.3 */
  double feedback_timeout;       /**< s, default 0.3 */
} intentnav_base_config;

/** Defaults for every field (AgileX, transport "socketcan:can0"); sets struct_size. */
INTENTNAV_API void intentnav_base_config_init(intentnav_base_config* config);

typedef struct intentnav_base_status {
  uint32_t struct_size; /**< sizeof(intentnav_base_status), set by the caller */
  int32_t state;        /**< intentnav_base_state */
  int32_t stop;         /**< intentnav_base_stop */
  uint32_t fault_code;  /**< AgileX 0x211 error bits / CiA 402 0x603F; 0 none */
  char fault[160];      /**< NUL-terminated reason for FAULT / OVERRIDDEN / ESTOP */
  double commanded_vx, commanded_vy, commanded_wz; /**< last twist sent */
  double measured_vx, measured_vy, measured_wz;    /**< twist reported by the base */
  double odometry_x, odometry_y, odometry_yaw;     /**< wheel odometry (base's own frame) */
  double last_feedback; /**< caller time of the newest feedback frame; -1 none */
  uint64_t commands_sent;
  uint64_t watchdog_trips; /**< entries into a stale-data stop */
  double last_trip_time;   /**< caller time of the latest trip; -1 none */
  int32_t bus_state;       /**< 0 active, 1 warning, 2 passive, 3 bus-off, 4 closed */
  uint64_t bus_tx_frames, bus_rx_frames, bus_error_frames;
} intentnav_base_status;

/** Opens the transport and creates the controller (velocity mode). INVALID_ARGUMENT for a
 *  bad protocol, transport string or limit; IO / NOT_READY when the interface cannot be
 *  opened (e.g. "kernel has no CAN support"); errors are readable with
 *  intentnav_last_error(NULL). api_version: INTENTNAV_API_VERSION (VERSION_MISMATCH as for
 *  navigators). */
INTENTNAV_API intentnav_status intentnav_base_create(const intentnav_base_config* config,
                                                     uint32_t api_version, intentnav_base** out);
/** Same from a YAML base configuration file (the files in configs/platform: protocol, transport,
 *  limits, watchdog and every driver option; strict keys, errors name the key). */
INTENTNAV_API intentnav_status intentnav_base_create_from_file(const char* path,
                                                               uint32_t api_version,
                                                               intentnav_base** out);
INTENTNAV_API void intentnav_base_destroy(intentnav_base* base);
/** The base's most recent error message ("" when none); valid until the next call. */
INTENTNAV_API const char* intentnav_base_last_error(const intentnav_base* base);

/** Starts (or restarts) the protocol's enable sequence; progress happens in tick. */
INTENTNAV_API intentnav_status intentnav_base_enable(intentnav_base* base, double now);
/** Velocity mode: the latest body twist (vx forward, vy left m/s, wz rad/s). */
INTENTNAV_API intentnav_status intentnav_base_set_velocity(intentnav_base* base, double vx,
                                                           double vy, double wz, double now);
/** Waypoint mode: follow `navigator`'s waypoints (it must outlive the base). Then feed every
 *  intentnav_update result with set_update and every pose with set_pose. When the follower
 *  gives a waypoint up (its plans keep failing), tick asks the navigator for a new decision
 *  with that frontier blacklisted (intentnav_navigator_request_decision(nav, 1)); call tick
 *  on the thread that calls intentnav_navigator_update. */
INTENTNAV_API intentnav_status intentnav_base_follow(intentnav_base* base,
                                                     intentnav_navigator* navigator);
INTENTNAV_API intentnav_status intentnav_base_set_update(intentnav_base* base,
                                                         const intentnav_update_result* update,
                                                         double now);
INTENTNAV_API intentnav_status intentnav_base_set_pose(intentnav_base* base, double x, double y,
                                                       double yaw, double stamp);
/** Reads the bus, runs the watchdog and sends a command when due. Call at >= 50 Hz. */
INTENTNAV_API intentnav_status intentnav_base_tick(intentnav_base* base, double now);
/** Host e-stop: engaged != 0 sends zero at once and latches it until released. */
INTENTNAV_API intentnav_status intentnav_base_estop(intentnav_base* base, int32_t engaged,
                                                    double now);
/** Asks the base to clear a latched fault (AgileX 0x441, CiA 402 controlword 0x80). */
INTENTNAV_API intentnav_status intentnav_base_clear_fault(intentnav_base* base, double now);
INTENTNAV_API intentnav_status intentnav_base_get_status(const intentnav_base* base,
                                                         intentnav_base_status* status);

/* ------------------------------------------------ CAN transport plug-in ------------------ */
/* A CAN bus the library does not open itself: a vendor's own CAN stack (a vendor SDK, an RTOS
 * driver, a gateway over UDP) or the simulator's in-process base (intentnav_sim.h). The base
 * controller calls the callbacks on the thread that calls intentnav_base_* for that base
 * (one thread per base handle), never concurrently. The struct is copied; `user` must stay
 * valid until intentnav_base_destroy returns. (1.0) */
typedef struct intentnav_can_frame {
  uint32_t id;      /**< 11- or 29-bit identifier, no flag bits */
  uint8_t extended; /**< 1: 29-bit identifier */
  uint8_t remote;   /**< 1: remote transmission request (no data) */
  uint8_t dlc;      /**< 0..8 */
  uint8_t data[8];
} intentnav_can_frame;

typedef struct intentnav_can_transport {
  uint32_t struct_size; /**< sizeof(intentnav_can_transport) */
  void* user;           /**< passed to every callback */
  /** Queues one frame; never blocks. OK, NOT_READY (bus off or closed) or BUFFER_TOO_SMALL
   *  (queue full): a failed send is counted as dropped and reported by the controller. */
  intentnav_status (*send)(void* user, const intentnav_can_frame* frame);
  /** Copies up to `capacity` frames received since the last call into `frames` and sets
   *  *count; never blocks. Frames beyond capacity stay queued for the next call. */
  intentnav_status (*receive)(void* user, intentnav_can_frame* frames, size_t capacity,
                              size_t* count);
  /** Optional (NULL): called first in every intentnav_base_tick with its `now`, before the
   *  bus is read (a transport that pumps its own I/O, or a simulated peer that steps). An
   *  error fails that tick with the same status. */
  intentnav_status (*poll)(void* user, double now);
  /** Optional (NULL: always 0): the bus state, 0 active, 1 warning, 2 passive, 3 bus-off,
   *  4 closed (intentnav_base_status.bus_state). */
  int32_t (*bus_state)(void* user);
  /** Optional (NULL): called once by intentnav_base_destroy, after the last other callback. */
  void (*close)(void* user);
} intentnav_can_transport;

/** Creates a base controller whose bus is `transport` (send and receive required);
 *  config->transport is ignored and may be NULL. Otherwise as intentnav_base_create. (1.0) */
INTENTNAV_API intentnav_status intentnav_base_create_with_transport(
    const intentnav_base_config* config, const intentnav_can_transport* transport,
    uint32_t api_version, intentnav_base** out);
/** Same from a YAML base configuration file; its `transport` key is ignored. (1.0) */
INTENTNAV_API intentnav_status intentnav_base_create_from_file_with_transport(
    const char* path, const intentnav_can_transport* transport, uint32_t api_version,
    intentnav_base** out);

#ifdef __cplusplus
}
#endif

#endif /* INTENTNAV_INTENTNAV_H */
