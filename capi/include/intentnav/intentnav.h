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
 *    on one handle are serialised internally. The log callback runs on the calling thread.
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
#define INTENTNAV_VERSION_MAJOR 0
#define INTENTNAV_VERSION_MINOR 1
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
  INTENTNAV_ERROR_NOT_READY = 18, /**< the call needs data not received yet (a pose) */
  /* Reserved: make the enum a full signed 32-bit type, so any int is a valid value. */
  INTENTNAV_STATUS_RESERVED_MIN_ = -2147483647 - 1,
  INTENTNAV_STATUS_RESERVED_MAX_ = 2147483647
} intentnav_status;

/** \return the upper-case name of a status ("TIME_BACKWARDS"); "UNKNOWN_STATUS" otherwise. */
INTENTNAV_API const char* intentnav_status_name(intentnav_status status);

typedef struct intentnav_navigator intentnav_navigator;

/** Message of the most recent failed call on `navigator` (any thread), or, with NULL, of
 *  this thread's most recent failed call that had no handle (create, log setup).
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

/** Pushes a pose into the pose history and moves the agent on the map. Quaternions whose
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
} intentnav_depth_frame;

/** Integrates a depth frame (paper algorithm 1). Stamps may not go backwards. */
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
  size_t stride_floats; /**< floats between consecutive points; 0 means 3 */
  int32_t frame;        /**< intentnav_point_frame */
} intentnav_lidar_scan;

/** Integrates a LiDAR scan (paper appendix D). Non-finite points are dropped. */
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

#ifdef __cplusplus
}
#endif

#endif /* INTENTNAV_INTENTNAV_H */
