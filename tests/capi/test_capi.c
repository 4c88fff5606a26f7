/*
 * C API test suite, in C99: it sees only intentnav.h and links only libintentnav.so.
 *
 * Covers every entry point of intentnav.h, every documented bad-input path with the exact
 * status expected, that state is unchanged after each error, and analytic ground truth for
 * depth and LiDAR integration (a vertical wall 3 m in front of the robot).
 *
 * Set CAPI_TEST_VERBOSE=1 to print the message of every expected error.
 */
#define _POSIX_C_SOURCE 200809L /* getpid() under -std=c99 */

#include <math.h> /* NAN, INFINITY and isfinite() only: nothing here needs libm */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "intentnav/intentnav.h"

#ifdef __cplusplus
#error "test_capi.c is the C99 test of the C API: compile it as C"
#endif
#if !defined(__STDC_VERSION__) || __STDC_VERSION__ < 199901L
#error "test_capi.c needs C99"
#endif

#include "capi_check.h"
#include "capi_inputs.h"

/* ------------------------------------------------------------------ helpers ----------- */

/* A pointer value create must overwrite with NULL on failure (never dereferenced). */
static int g_dummy_object;
#define NOT_NULL_SENTINEL ((intentnav_navigator*)(void*)&g_dummy_object)

static long floor_to_long(double v) {
  long i = (long)v;
  if ((double)i > v) --i;
  return i;
}

/* tan() without libm: Taylor series of sin and cos, exact to double precision here. */
static double tan_degrees(double degrees) {
  const double x = degrees * 3.14159265358979323846 / 180.0;
  double s = 0.0, c = 0.0, term_s = x, term_c = 1.0;
  int k;
  for (k = 0; k < 30; ++k) {
    s += term_s;
    c += term_c;
    term_s *= -x * x / ((2.0 * k + 2.0) * (2.0 * k + 3.0));
    term_c *= -x * x / ((2.0 * k + 1.0) * (2.0 * k + 2.0));
  }
  return s / c;
}

static intentnav_window_info get_window_info(const intentnav_navigator* nav, int32_t window) {
  intentnav_window_info info;
  memset(&info, 0, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  CHECK_OK(nav, intentnav_navigator_get_window(nav, window, &info));
  return info;
}

static int info_equal(const intentnav_window_info* a, const intentnav_window_info* b) {
  return a->struct_size == b->struct_size && a->width == b->width && a->height == b->height &&
         a->row0 == b->row0 && a->col0 == b->col0 && a->resolution == b->resolution &&
         a->origin_x == b->origin_x && a->origin_y == b->origin_y && a->agent_row == b->agent_row &&
         a->agent_col == b->agent_col;
}

/* A whole layer of a window, tightly packed (malloc'd; NULL on failure). */
static uint8_t* read_layer_alloc(const intentnav_navigator* nav, int32_t window, int32_t layer,
                                 intentnav_window_info* info_out) {
  const intentnav_window_info info = get_window_info(nav, window);
  const size_t size = (size_t)info.width * (size_t)info.height;
  uint8_t* buffer = (uint8_t*)malloc(size ? size : 1);
  if (info_out) *info_out = info;
  if (buffer == NULL) return NULL;
  CHECK_OK(nav, intentnav_navigator_read_layer(nav, window, layer, buffer, size, 0));
  return buffer;
}

/* Value (0 / 255) of the cell holding world (x, y), or -1 outside the window. */
static int cell_at(const uint8_t* layer, const intentnav_window_info* info, double x, double y) {
  const long row = floor_to_long(-y / info->resolution) - info->row0;
  const long col = floor_to_long(x / info->resolution) - info->col0;
  if (layer == NULL || row < 0 || col < 0 || row >= info->height || col >= info->width) return -1;
  return layer[row * info->width + col];
}

/* Everything observable about a navigator's map: both windows, all layers, the stats. */
typedef struct map_snapshot {
  intentnav_status window_status[2];
  intentnav_window_info info[2];
  uint8_t* layer[2][4];
  intentnav_status stats_status;
  intentnav_map_stats stats;
} map_snapshot;

static void snapshot_take(const intentnav_navigator* nav, map_snapshot* s) {
  int w, l;
  memset(s, 0, sizeof *s);
  for (w = 0; w < 2; ++w) {
    s->info[w].struct_size = (uint32_t)sizeof s->info[w];
    s->window_status[w] = intentnav_navigator_get_window(nav, w, &s->info[w]);
    if (s->window_status[w] != INTENTNAV_OK) continue;
    for (l = 0; l < 4; ++l) {
      const size_t size = (size_t)s->info[w].width * (size_t)s->info[w].height;
      s->layer[w][l] = (uint8_t*)malloc(size);
      if (s->layer[w][l] == NULL ||
          intentnav_navigator_read_layer(nav, w, l, s->layer[w][l], size, 0) != INTENTNAV_OK) {
        free(s->layer[w][l]);
        s->layer[w][l] = NULL;
      }
    }
  }
  s->stats.struct_size = (uint32_t)sizeof s->stats;
  s->stats_status = intentnav_navigator_get_map_stats(nav, &s->stats);
}

static void snapshot_free(map_snapshot* s) {
  int w, l;
  for (w = 0; w < 2; ++w) {
    for (l = 0; l < 4; ++l) {
      free(s->layer[w][l]);
      s->layer[w][l] = NULL;
    }
  }
}

static int snapshot_equal(const map_snapshot* a, const map_snapshot* b) {
  int w, l;
  if (a->stats_status != b->stats_status || a->stats.tiles != b->stats.tiles ||
      a->stats.memory_bytes != b->stats.memory_bytes) {
    return 0;
  }
  for (w = 0; w < 2; ++w) {
    if (a->window_status[w] != b->window_status[w]) return 0;
    if (a->window_status[w] != INTENTNAV_OK) continue;
    if (!info_equal(&a->info[w], &b->info[w])) return 0;
    for (l = 0; l < 4; ++l) {
      const size_t size = (size_t)a->info[w].width * (size_t)a->info[w].height;
      if (a->layer[w][l] == NULL || b->layer[w][l] == NULL) return 0;
      if (memcmp(a->layer[w][l], b->layer[w][l], size) != 0) return 0;
    }
  }
  return 1;
}

/* Layer `l` of window `w` identical in two snapshots. */
static int snapshot_layer_equal(const map_snapshot* a, const map_snapshot* b, int w, int l) {
  if (a->window_status[w] != INTENTNAV_OK || b->window_status[w] != INTENTNAV_OK) return 0;
  if (!info_equal(&a->info[w], &b->info[w])) return 0;
  if (a->layer[w][l] == NULL || b->layer[w][l] == NULL) return 0;
  return memcmp(a->layer[w][l], b->layer[w][l],
                (size_t)a->info[w].width * (size_t)a->info[w].height) == 0;
}

/* A failing call leaves the map exactly as in `ref`. */
#define EXPECT_REJECTED(nav, ref, expr, want)                         \
  do {                                                                \
    map_snapshot after_;                                              \
    EXPECT_ERROR(nav, expr, want);                                    \
    snapshot_take((nav), &after_);                                    \
    report(snapshot_equal((ref), &after_), (nav), __FILE__, __LINE__, \
           "map layers, windows and stats unchanged after " #expr);   \
    snapshot_free(&after_);                                           \
  } while (0)

/* A successful call that must not change the map (idempotent or empty input). */
#define EXPECT_OK_UNCHANGED(nav, ref, expr)                           \
  do {                                                                \
    map_snapshot after_;                                              \
    CHECK_OK(nav, expr);                                              \
    snapshot_take((nav), &after_);                                    \
    report(snapshot_equal((ref), &after_), (nav), __FILE__, __LINE__, \
           "map layers, windows and stats unchanged after " #expr);   \
    snapshot_free(&after_);                                           \
  } while (0)

/* ------------------------------------------------------------------ scene ------------- */

/* Default camera: 0.88 m above the body origin, looking along body +x, 640 x 480, hfov 79. */
#define IMG_W 640
#define IMG_H 480
#define CAM_HEIGHT 0.88
#define WALL_X 3.0
#define IMG_CX 319.5
#define IMG_CY 239.5
static double g_fx; /* 320 / tan(39.5 deg); fy = fx */

/* z-depth of pixel row v (every column alike): the floor where the downward ray meets it
 * before the wall x = 3 m, otherwise the wall (the optical axis is +x, so z-depth = 3). */
static double wall_depth(int v) {
  const double slope = (v - IMG_CY) / g_fx;
  if (slope > 0.0 && CAM_HEIGHT / slope < WALL_X) return CAM_HEIGHT / slope;
  return WALL_X;
}

static float g_wall_f32[IMG_H * IMG_W];
#define U16_STRIDE_PX (IMG_W + 24) /* padded rows: exercises stride_bytes */
static uint16_t g_wall_u16[IMG_H * U16_STRIDE_PX];

static void build_wall_images(void) {
  int u, v;
  for (v = 0; v < IMG_H; ++v) {
    const double d = wall_depth(v);
    for (u = 0; u < IMG_W; ++u) g_wall_f32[v * IMG_W + u] = (float)d;
    for (u = 0; u < U16_STRIDE_PX; ++u) {
      /* Padding holds a valid-looking 1 m so a stride bug would put obstacles at 1 m. */
      g_wall_u16[v * U16_STRIDE_PX + u] = u < IMG_W ? (uint16_t)(d * 1000.0 + 0.5) : (uint16_t)1000;
    }
  }
}

static intentnav_depth_frame make_depth_frame(double stamp) {
  return make_float_depth(stamp, g_wall_f32, IMG_W, IMG_H, g_fx, IMG_CX, IMG_CY);
}

/* LiDAR: a wall x = 3.02 m, |y| < 1, heights 0.3 .. 1.0 (>= 4 points per 0.10 m voxel),
 * plus points that the filters must drop or treat as floor. x, y, z, intensity per point. */
#define LIDAR_WALL_Y 100
#define LIDAR_WALL_Z 8
#define LIDAR_EXTRA 13
#define LIDAR_POINTS (LIDAR_WALL_Y * LIDAR_WALL_Z + LIDAR_EXTRA)
static float g_lidar[LIDAR_POINTS * 4];

static void set_point(int i, double x, double y, double z) {
  g_lidar[4 * i + 0] = (float)x;
  g_lidar[4 * i + 1] = (float)y;
  g_lidar[4 * i + 2] = (float)z;
  g_lidar[4 * i + 3] = 42.0f; /* intensity: skipped by stride_floats = 4 */
}

static void build_lidar_points(void) {
  int i = 0, j, k;
  for (k = 0; k < LIDAR_WALL_Y; ++k) {
    for (j = 0; j < LIDAR_WALL_Z; ++j) set_point(i++, 3.02, -0.99 + 0.02 * k, 0.3 + 0.1 * j);
  }
  /* Above the band (z 1.65 > 1.2): dropped, though four share a voxel. */
  for (j = 0; j < 4; ++j) set_point(i++, 2.52, 1.52, 1.65);
  /* Below the band (z -0.6 < -0.4): floor, so the ray to it is explored but not occupied. */
  for (j = 0; j < 4; ++j) set_point(i++, 1.02, -0.62, -0.6);
  /* Alone in its voxel: speckle, removed. */
  set_point(i++, 2.02, -1.52, 0.5);
  /* Outside the 79 degree sector (bearing 60 degrees): ignored. */
  for (j = 0; j < 3; ++j) set_point(i++, 1.02, 1.77, 0.5);
  /* Non-finite: dropped. */
  set_point(i++, NAN, 0.0, 0.5);
  if (i != LIDAR_POINTS) {
    fprintf(stderr, "internal: %d LiDAR points, expected %d\n", i, LIDAR_POINTS);
    ++g_failed;
  }
}

static intentnav_lidar_scan make_scan(double stamp) {
  intentnav_lidar_scan s;
  memset(&s, 0, sizeof s);
  s.struct_size = (uint32_t)sizeof s;
  s.stamp = stamp;
  s.points = g_lidar;
  s.count = LIDAR_POINTS;
  s.stride_floats = 4;
  s.frame = INTENTNAV_POINTS_SENSOR;
  return s;
}

/* ------------------------------------------------------------------ tests ------------- */

static void test_version(void) {
  char expected[32];
  intentnav_navigator* nav = NOT_NULL_SENTINEL;
  printf("version and handshake\n");
  CHECK(intentnav_version() == INTENTNAV_VERSION_NUMBER);
  CHECK(intentnav_version() == 10000u);
  CHECK(INTENTNAV_API_VERSION == INTENTNAV_VERSION_NUMBER);
  CHECK(intentnav_version_string() != NULL);
  CHECK(strcmp(intentnav_version_string(), "1.0.0") == 0);
  snprintf(expected, sizeof expected, "%d.%d.%d", INTENTNAV_VERSION_MAJOR, INTENTNAV_VERSION_MINOR,
           INTENTNAV_VERSION_PATCH);
  CHECK(strcmp(intentnav_version_string(), expected) == 0);

  CHECK_OK(NULL, intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, &nav));
  CHECK(nav != NULL && nav != NOT_NULL_SENTINEL);
  intentnav_navigator_destroy(nav);

  /* A newer major, and a newer minor, than the library: refused. */
  nav = NOT_NULL_SENTINEL;
  EXPECT_THREAD_ERROR(intentnav_navigator_create(NULL, INTENTNAV_API_VERSION + 10000, &nav),
                      INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK(nav == NULL);
  CHECK(intentnav_last_error(NULL)[0] != '\0');
  nav = NOT_NULL_SENTINEL;
  EXPECT_THREAD_ERROR(intentnav_navigator_create(NULL, INTENTNAV_API_VERSION + 100, &nav),
                      INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK(nav == NULL);
  CHECK(intentnav_last_error(NULL)[0] != '\0');
  nav = NOT_NULL_SENTINEL;
  EXPECT_THREAD_ERROR(intentnav_navigator_create(NULL, UINT32_MAX, &nav),
                      INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK(nav == NULL);
  nav = NOT_NULL_SENTINEL;
  EXPECT_THREAD_ERROR(intentnav_navigator_create_from_file("/nonexistent/intentnav.yaml",
                                                           INTENTNAV_API_VERSION + 10000, &nav),
                      INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK(nav == NULL);

  /* An older major (callers built against a 0.x header: 1.0 removed the simulated base from
   * this library) is refused; a different patch is compatible. */
  nav = NOT_NULL_SENTINEL;
  EXPECT_THREAD_ERROR(intentnav_navigator_create(NULL, 600u, &nav),
                      INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK(nav == NULL);
  nav = NOT_NULL_SENTINEL;
  EXPECT_THREAD_ERROR(intentnav_navigator_create(NULL, 100u, &nav),
                      INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK(nav == NULL);
  nav = NULL;
  CHECK_OK(NULL, intentnav_navigator_create(NULL, INTENTNAV_API_VERSION + 1, &nav));
  CHECK(nav != NULL);
  intentnav_navigator_destroy(nav);
}

static void test_status_names(void) {
  static const char* const names[26] = {"OK",
                                        "NULL_ARGUMENT",
                                        "INVALID_ARGUMENT",
                                        "NON_FINITE",
                                        "BUFFER_TOO_SMALL",
                                        "SIZE_MISMATCH",
                                        "UNSUPPORTED_ENCODING",
                                        "TIME_BACKWARDS",
                                        "POSE_UNAVAILABLE",
                                        "CONFIG_PARSE",
                                        "CONFIG_UNKNOWN_KEY",
                                        "CONFIG_INVALID_VALUE",
                                        "VERSION_MISMATCH",
                                        "STRUCT_SIZE",
                                        "IO",
                                        "OUT_OF_MEMORY",
                                        "INTERNAL",
                                        "INDEX_OUT_OF_RANGE",
                                        "NOT_READY",
                                        "UNKNOWN_CATEGORY",
                                        "TIMEOUT",
                                        "SELECTOR_FAILED",
                                        "TIME_JUMP",
                                        "CONFIG_FILE_REJECTED",
                                        "MODULE_NOT_FOUND",
                                        "MODULE_VERSION"};
  int i;
  printf("status names\n");
  for (i = 0; i < 26; ++i) {
    const char* name = intentnav_status_name((intentnav_status)i);
    if (name == NULL || strcmp(name, names[i]) != 0) {
      fprintf(stderr, "  status %d: got \"%s\", expected \"%s\"\n", i, name ? name : "(null)",
              names[i]);
    }
    CHECK(name != NULL && strcmp(name, names[i]) == 0);
  }
  /* Pinned values. */
  CHECK(INTENTNAV_OK == 0 && INTENTNAV_ERROR_NULL_ARGUMENT == 1 &&
        INTENTNAV_ERROR_TIME_BACKWARDS == 7 && INTENTNAV_ERROR_VERSION_MISMATCH == 12 &&
        INTENTNAV_ERROR_STRUCT_SIZE == 13 && INTENTNAV_ERROR_NOT_READY == 18 &&
        INTENTNAV_ERROR_UNKNOWN_CATEGORY == 19 && INTENTNAV_ERROR_TIMEOUT == 20 &&
        INTENTNAV_ERROR_SELECTOR_FAILED == 21 && INTENTNAV_ERROR_TIME_JUMP == 22 &&
        INTENTNAV_ERROR_CONFIG_FILE_REJECTED == 23 && INTENTNAV_ERROR_MODULE_NOT_FOUND == 24 &&
        INTENTNAV_ERROR_MODULE_VERSION == 25);
  CHECK(strcmp(intentnav_status_name(INTENTNAV_ERROR_TIME_BACKWARDS), "TIME_BACKWARDS") == 0);
  CHECK(strcmp(intentnav_status_name((intentnav_status)-1), "UNKNOWN_STATUS") == 0);
  CHECK(strcmp(intentnav_status_name((intentnav_status)26), "UNKNOWN_STATUS") == 0);
  CHECK(strcmp(intentnav_status_name((intentnav_status)99), "UNKNOWN_STATUS") == 0);
  CHECK(strcmp(intentnav_status_name((intentnav_status)INT32_MIN), "UNKNOWN_STATUS") == 0);
}

/* create(yaml) must fail with `want` naming `needle`, leaving *out NULL. */
#define EXPECT_CONFIG_ERROR(yaml, want, needle)                                               \
  do {                                                                                        \
    intentnav_navigator* out_ = NOT_NULL_SENTINEL;                                            \
    EXPECT_THREAD_ERROR_MSG(intentnav_navigator_create((yaml), INTENTNAV_API_VERSION, &out_), \
                            (want), (needle));                                                \
    CHECK(out_ == NULL);                                                                      \
  } while (0)

static void test_config(void) {
  intentnav_navigator* nav = NULL;
  intentnav_window_info local, global;
  intentnav_pose pose = make_pose(0.0, 0.0, 0.0, 0.0);
  printf("configuration text\n");

  /* NULL, "" and comment-only text give the defaults. */
  CHECK_OK(NULL, intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, &nav));
  CHECK(nav != NULL);
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &pose));
  local = get_window_info(nav, INTENTNAV_WINDOW_LOCAL);
  global = get_window_info(nav, INTENTNAV_WINDOW_GLOBAL);
  CHECK(local.width == 448 && local.height == 448 && local.resolution == 0.05);
  CHECK(global.width == 1344 && global.height == 1344 && global.resolution == 0.05);
  intentnav_navigator_destroy(nav);
  nav = NULL;
  CHECK_OK(NULL, intentnav_navigator_create("", INTENTNAV_API_VERSION, &nav));
  CHECK(nav != NULL);
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &pose));
  local = get_window_info(nav, INTENTNAV_WINDOW_LOCAL);
  CHECK(local.width == 448 && local.resolution == 0.05);
  intentnav_navigator_destroy(nav);
  nav = NULL;
  CHECK_OK(NULL,
           intentnav_navigator_create("# nothing but a comment\n", INTENTNAV_API_VERSION, &nav));
  CHECK(nav != NULL);
  intentnav_navigator_destroy(nav);

  /* Values are applied. */
  nav = NULL;
  CHECK_OK(NULL, intentnav_navigator_create("map:\n  resolution: 0.1\n  local_window: 200\n",
                                            INTENTNAV_API_VERSION, &nav));
  CHECK(nav != NULL);
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &pose));
  local = get_window_info(nav, INTENTNAV_WINDOW_LOCAL);
  global = get_window_info(nav, INTENTNAV_WINDOW_GLOBAL);
  CHECK(local.width == 200 && local.height == 200 && local.resolution == 0.1);
  CHECK(local.agent_row == 100 && local.agent_col == 100);
  CHECK(global.width == 1344 && global.resolution == 0.1);
  intentnav_navigator_destroy(nav);

  /* Malformed YAML. */
  EXPECT_CONFIG_ERROR("map: [1, 2\n", INTENTNAV_ERROR_CONFIG_PARSE, NULL);
  EXPECT_CONFIG_ERROR("map:\n  resolution: 0.05\n bad indent: 1\n", INTENTNAV_ERROR_CONFIG_PARSE,
                      NULL);
  EXPECT_CONFIG_ERROR("{", INTENTNAV_ERROR_CONFIG_PARSE, NULL);

  /* Unknown keys, named in full. */
  EXPECT_CONFIG_ERROR("bogus_top: 1\n", INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY, "bogus_top");
  EXPECT_CONFIG_ERROR("frontier:\n  bogus: 1\n", INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY,
                      "frontier.bogus");
  EXPECT_CONFIG_ERROR("map:\n  resolution: 0.05\n  resolutoin: 0.1\n",
                      INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY, "map.resolutoin");
  EXPECT_CONFIG_ERROR("camera:\n  mount:\n    height: 1.0\n", INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY,
                      "camera.mount.height");

  /* Wrong types and out-of-range values, naming the key. */
  EXPECT_CONFIG_ERROR("map:\n  resolution: abc\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "map.resolution");
  EXPECT_CONFIG_ERROR("frontier:\n  max_count: 99\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "frontier.max_count");
  EXPECT_CONFIG_ERROR("frontier:\n  max_count: 0\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "frontier.max_count");
  EXPECT_CONFIG_ERROR("frontier:\n  max_count: 1.5\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "frontier.max_count");
  EXPECT_CONFIG_ERROR("map:\n  resolution: .nan\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "map.resolution");
  EXPECT_CONFIG_ERROR("map:\n  resolution: [0.05]\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "map.resolution");
  EXPECT_CONFIG_ERROR("map:\n  local_window: 447\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "map.local_window");
  EXPECT_CONFIG_ERROR("map:\n  footprint_marks_explored: maybe\n",
                      INTENTNAV_ERROR_CONFIG_INVALID_VALUE, "map.footprint_marks_explored");
  EXPECT_CONFIG_ERROR("frontier:\n  window: sideways\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "frontier.window");
  EXPECT_CONFIG_ERROR("pose_history:\n  capacity: 1\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "pose_history.capacity");
  EXPECT_CONFIG_ERROR("lidar:\n  band_min: 2.0\n  band_max: 1.0\n",
                      INTENTNAV_ERROR_CONFIG_INVALID_VALUE, "lidar.band_max");
  EXPECT_CONFIG_ERROR("camera:\n  mount:\n    z: .inf\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                      "camera.mount");
  EXPECT_CONFIG_ERROR("map: 5\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE, "map");
  EXPECT_CONFIG_ERROR("- 1\n- 2\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE, NULL);

  /* NULL out. */
  EXPECT_THREAD_ERROR(intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, NULL),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_create("bogus: 1\n", INTENTNAV_API_VERSION, NULL),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
}

static int write_file(const char* path, const char* text) {
  FILE* f = fopen(path, "wb");
  size_t n;
  if (f == NULL) return 0;
  n = fwrite(text, 1, strlen(text), f);
  return fclose(f) == 0 && n == strlen(text);
}

static void test_config_file(void) {
  char path[256], bad_path[256], empty_path[256];
  intentnav_navigator* nav = NOT_NULL_SENTINEL;
  intentnav_pose pose = make_pose(0.0, 0.0, 0.0, 0.0);
  printf("configuration files\n");
  snprintf(path, sizeof path, "/tmp/intentnav_capi_test_%ld.yaml", (long)getpid());
  snprintf(bad_path, sizeof bad_path, "/tmp/intentnav_capi_test_%ld_bad.yaml", (long)getpid());
  snprintf(empty_path, sizeof empty_path, "/tmp/intentnav_capi_test_%ld_empty.yaml",
           (long)getpid());

  EXPECT_THREAD_ERROR(intentnav_navigator_create_from_file("/nonexistent-intentnav-dir/config.yaml",
                                                           INTENTNAV_API_VERSION, &nav),
                      INTENTNAV_ERROR_IO);
  CHECK(nav == NULL);
  nav = NOT_NULL_SENTINEL;
  /* A directory is not a regular file: refused before reading. */
  EXPECT_THREAD_ERROR(intentnav_navigator_create_from_file("/tmp", INTENTNAV_API_VERSION, &nav),
                      INTENTNAV_ERROR_CONFIG_FILE_REJECTED);
  CHECK(nav == NULL);
  nav = NOT_NULL_SENTINEL;
  EXPECT_THREAD_ERROR(intentnav_navigator_create_from_file(NULL, INTENTNAV_API_VERSION, &nav),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(nav == NULL);
  EXPECT_THREAD_ERROR(
      intentnav_navigator_create_from_file("/tmp/x.yaml", INTENTNAV_API_VERSION, NULL),
      INTENTNAV_ERROR_NULL_ARGUMENT);

  CHECK(write_file(path, "# test config\nmap:\n  resolution: 0.1\nfrontier:\n  max_count: 8\n"));
  nav = NULL;
  CHECK_OK(NULL, intentnav_navigator_create_from_file(path, INTENTNAV_API_VERSION, &nav));
  CHECK(nav != NULL);
  if (nav != NULL) {
    intentnav_window_info info;
    CHECK_OK(nav, intentnav_navigator_push_pose(nav, &pose));
    info = get_window_info(nav, INTENTNAV_WINDOW_LOCAL);
    CHECK(info.resolution == 0.1 && info.width == 448);
  }
  intentnav_navigator_destroy(nav);

  CHECK(write_file(bad_path, "frontier:\n  bogus: 1\n"));
  nav = NOT_NULL_SENTINEL;
  EXPECT_THREAD_ERROR_MSG(
      intentnav_navigator_create_from_file(bad_path, INTENTNAV_API_VERSION, &nav),
      INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY, "frontier.bogus");
  CHECK(nav == NULL);

  CHECK(write_file(empty_path, ""));
  nav = NULL;
  CHECK_OK(NULL, intentnav_navigator_create_from_file(empty_path, INTENTNAV_API_VERSION, &nav));
  CHECK(nav != NULL);
  intentnav_navigator_destroy(nav);

  remove(path);
  remove(bad_path);
  remove(empty_path);
}

typedef struct log_sink {
  int calls;
  int32_t last_level;
  char last_message[512];
} log_sink;

static void log_to_sink(int32_t level, const char* message, void* user_data) {
  log_sink* sink = (log_sink*)user_data;
  ++sink->calls;
  sink->last_level = level;
  copy_text(sink->last_message, sizeof sink->last_message, message);
}

static void trigger_handleless_error(void) {
  intentnav_navigator* nav = NULL;
  const intentnav_status s = intentnav_navigator_create(NULL, INTENTNAV_API_VERSION + 10000, &nav);
  report(s == INTENTNAV_ERROR_VERSION_MISMATCH, NULL, __FILE__, __LINE__,
         "trigger a VERSION_MISMATCH error");
}

static void test_log_callback(void) {
  log_sink a, b;
  int calls;
  printf("log callback\n");
  memset(&a, 0, sizeof a);
  memset(&b, 0, sizeof b);
  a.last_level = -1;

  CHECK_OK(NULL, intentnav_set_log_callback(log_to_sink, &a, INTENTNAV_LOG_DEBUG));
  trigger_handleless_error();
  CHECK(a.calls >= 1);
  CHECK(a.last_message[0] != '\0');
  CHECK(a.last_level >= INTENTNAV_LOG_DEBUG && a.last_level <= INTENTNAV_LOG_ERROR);

  /* Invalid levels are refused and leave the installed callback in place. */
  EXPECT_THREAD_ERROR(intentnav_set_log_callback(log_to_sink, &b, 7),
                      INTENTNAV_ERROR_INVALID_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_set_log_callback(log_to_sink, &b, -1),
                      INTENTNAV_ERROR_INVALID_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_set_log_callback(log_to_sink, &b, INTENTNAV_LOG_ERROR + 1),
                      INTENTNAV_ERROR_INVALID_ARGUMENT);
  calls = a.calls;
  a.last_message[0] = '\0';
  trigger_handleless_error();
  CHECK(a.calls > calls);
  CHECK(a.last_message[0] != '\0');
  CHECK(b.calls == 0);

  /* min_level filters: errors are reported below ERROR, so nothing reaches the sink. */
  CHECK_OK(NULL, intentnav_set_log_callback(log_to_sink, &b, INTENTNAV_LOG_ERROR));
  calls = a.calls;
  trigger_handleless_error();
  CHECK(a.calls == calls);
  CHECK(b.calls == 0 || b.last_level >= INTENTNAV_LOG_ERROR);

  /* NULL restores the default sink: neither callback is called any more. */
  CHECK_OK(NULL, intentnav_set_log_callback(log_to_sink, &a, INTENTNAV_LOG_DEBUG));
  CHECK_OK(NULL, intentnav_set_log_callback(NULL, NULL, INTENTNAV_LOG_WARN));
  calls = a.calls;
  trigger_handleless_error();
  CHECK(a.calls == calls);
}

static void test_destroy_null(void) {
  printf("destroy(NULL)\n");
  intentnav_navigator_destroy(NULL);
  intentnav_navigator_destroy(NULL);
  CHECK(1);
}

static void test_null_navigator(void) {
  intentnav_pose pose = make_pose(0.0, 0.0, 0.0, 0.0);
  intentnav_depth_frame frame = make_depth_frame(0.0);
  intentnav_lidar_scan scan = make_scan(0.0);
  intentnav_window_info info;
  intentnav_map_stats stats;
  intentnav_frontier frontiers[4];
  int32_t cells[8];
  uint8_t buffer[16];
  size_t count = 777;
  printf("NULL navigator\n");
  memset(&info, 0x5a, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  memset(&stats, 0x5a, sizeof stats);
  stats.struct_size = (uint32_t)sizeof stats;
  memset(frontiers, 0, sizeof frontiers);
  frontiers[0].struct_size = (uint32_t)sizeof frontiers[0];
  memset(buffer, 0x5a, sizeof buffer);

  EXPECT_THREAD_ERROR(intentnav_navigator_push_pose(NULL, &pose), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_push_pose(NULL, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_push_depth(NULL, &frame), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_push_depth(NULL, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_push_lidar(NULL, &scan), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_push_lidar(NULL, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_window(NULL, INTENTNAV_WINDOW_LOCAL, &info),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(info.width == 0x5a5a5a5a);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_window(NULL, INTENTNAV_WINDOW_LOCAL, NULL),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(
      intentnav_navigator_read_layer(NULL, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_OCCUPANCY,
                                     buffer, sizeof buffer, 0),
      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(buffer[0] == 0x5a && buffer[15] == 0x5a);
  EXPECT_THREAD_ERROR(intentnav_navigator_read_layer(NULL, 0, 0, NULL, 0, 0),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_update_frontiers(NULL, &count),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(count == 777);
  EXPECT_THREAD_ERROR(intentnav_navigator_update_frontiers(NULL, NULL),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_frontiers(NULL, frontiers, 4, &count),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_frontiers(NULL, NULL, 0, &count),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(count == 777);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_frontier_cells(NULL, 0, cells, 4, &count),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_frontier_cells(NULL, 0, NULL, 0, &count),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(count == 777);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_map_stats(NULL, &stats),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(stats.tiles == UINT64_C(0x5a5a5a5a5a5a5a5a));
  EXPECT_THREAD_ERROR(intentnav_navigator_get_map_stats(NULL, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  /* With NULL, last_error is this thread's handle-less message: valid, never NULL. */
  CHECK(intentnav_last_error(NULL) != NULL);
}

static void test_before_pose(void) {
  intentnav_navigator* nav = create_default();
  intentnav_window_info info;
  intentnav_map_stats stats;
  intentnav_depth_frame frame = make_depth_frame(0.0);
  intentnav_lidar_scan scan = make_scan(0.0);
  uint8_t* buffer = (uint8_t*)malloc(1344 * 1344);
  size_t count = 777;
  map_snapshot ref;
  printf("before the first pose\n");
  if (nav == NULL || buffer == NULL) {
    free(buffer);
    intentnav_navigator_destroy(nav);
    return;
  }
  g_nav = nav;
  /* A fresh handle has no error yet. */
  CHECK(strcmp(intentnav_last_error(nav), "") == 0);
  snapshot_take(nav, &ref);
  CHECK(ref.window_status[0] == INTENTNAV_ERROR_NOT_READY);
  CHECK(ref.window_status[1] == INTENTNAV_ERROR_NOT_READY);
  CHECK(ref.stats_status == INTENTNAV_OK && ref.stats.tiles == 0 && ref.stats.memory_bytes == 0);

  memset(&info, 0x5a, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &info),
                  INTENTNAV_ERROR_NOT_READY);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_GLOBAL, &info),
                  INTENTNAV_ERROR_NOT_READY);
  CHECK(info.width == 0x5a5a5a5a);
  memset(buffer, 0x5a, 1344 * 1344);
  EXPECT_REJECTED(nav, &ref,
                  intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL,
                                                 INTENTNAV_LAYER_OCCUPANCY, buffer, 1344 * 1344, 0),
                  INTENTNAV_ERROR_NOT_READY);
  EXPECT_REJECTED(nav, &ref,
                  intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_GLOBAL,
                                                 INTENTNAV_LAYER_FOOTPRINT, buffer, 1344 * 1344, 0),
                  INTENTNAV_ERROR_NOT_READY);
  CHECK(buffer[0] == 0x5a && buffer[1344 * 1344 - 1] == 0x5a);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_update_frontiers(nav, &count),
                  INTENTNAV_ERROR_NOT_READY);
  CHECK(count == 777);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_update_frontiers(nav, NULL),
                  INTENTNAV_ERROR_NOT_READY);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &frame),
                  INTENTNAV_ERROR_POSE_UNAVAILABLE);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &scan),
                  INTENTNAV_ERROR_POSE_UNAVAILABLE);

  /* Getters that need no pose. */
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, NULL, 0, &count));
  CHECK(count == 0);
  count = 777;
  EXPECT_ERROR(nav, intentnav_navigator_get_frontier_cells(nav, 0, NULL, 0, &count),
               INTENTNAV_ERROR_INDEX_OUT_OF_RANGE);
  memset(&stats, 0, sizeof stats);
  stats.struct_size = (uint32_t)sizeof stats;
  CHECK_OK(nav, intentnav_navigator_get_map_stats(nav, &stats));
  CHECK(stats.tiles == 0 && stats.memory_bytes == 0);

  snapshot_free(&ref);
  free(buffer);
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static void test_push_pose(void) {
  intentnav_navigator* nav = create_default();
  intentnav_pose p;
  map_snapshot empty, ref;
  struct {
    intentnav_pose pose;
    double future_field[2];
  } bigger;
  printf("push_pose\n");
  if (nav == NULL) return;
  g_nav = nav;
  snapshot_take(nav, &empty);

  /* Rejected before the first pose: the navigator stays NOT_READY with an empty map. */
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, NULL),
                  INTENTNAV_ERROR_NULL_ARGUMENT);
  p = make_pose(0.0, 0.0, 0.0, 0.0);
  p.struct_size = 0;
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_STRUCT_SIZE);
  p.struct_size = (uint32_t)(sizeof p - 1);
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_STRUCT_SIZE);
  p.struct_size = (uint32_t)offsetof(intentnav_pose, orientation);
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_STRUCT_SIZE);
  p = make_pose(0.0, NAN, 0.0, 0.0);
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_NON_FINITE);
  p = make_pose(0.0, 0.0, 0.0, INFINITY);
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_NON_FINITE);
  p = make_pose(INFINITY, 0.0, 0.0, 0.0);
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_NON_FINITE);
  p = make_pose(NAN, 0.0, 0.0, 0.0);
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_NON_FINITE);
  p = make_pose(0.0, 0.0, 0.0, 0.0);
  p.orientation[2] = NAN;
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_NON_FINITE);
  p = make_pose(0.0, 0.0, 0.0, 0.0);
  p.orientation[0] = 2.0; /* norm 2 */
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  p.orientation[0] = 0.0; /* norm 0 */
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  p.orientation[0] = 1.002; /* off by more than 1e-3 */
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  p.orientation[0] = 1e200; /* the norm overflows to inf */
  EXPECT_REJECTED(nav, &empty, intentnav_navigator_push_pose(nav, &p),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);

  /* Off by less than 1e-3: normalised and accepted. */
  p = make_pose(0.0, 0.0, 0.0, 0.0);
  p.orientation[0] = 1.0005;
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
  snapshot_take(nav, &ref);
  CHECK(ref.window_status[0] == INTENTNAV_OK && ref.window_status[1] == INTENTNAV_OK);
  CHECK(ref.stats.tiles >= 1);

  /* Rejected after the first pose: agent, windows, layers and stats stay put (the stamp 5 and
   * the position (1, 1) would otherwise move the agent). */
  p = make_pose(5.0, 1.0, 1.0, 0.0);
  p.struct_size = 4;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_STRUCT_SIZE);
  p = make_pose(5.0, 1.0, NAN, 0.0);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_NON_FINITE);
  p = make_pose(INFINITY, 1.0, 1.0, 0.0);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_NON_FINITE);
  p = make_pose(5.0, 1.0, 1.0, 0.0);
  p.orientation[0] = 2.0;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_pose(nav, &p),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  /* Equal and older stamps. */
  p = make_pose(0.0, 1.0, 1.0, 0.0);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_pose(nav, &p),
                  INTENTNAV_ERROR_TIME_BACKWARDS);
  p = make_pose(-1.0, 1.0, 1.0, 0.0);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_pose(nav, &p),
                  INTENTNAV_ERROR_TIME_BACKWARDS);

  /* None of the rejected stamps (5) entered the history: t = 0.5 is still accepted. */
  p = make_pose(0.5, 0.0, 0.0, 0.0);
  EXPECT_OK_UNCHANGED(nav, &ref, intentnav_navigator_push_pose(nav, &p));
  p = make_pose(0.25, 0.0, 0.0, 0.0);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_pose(nav, &p),
                  INTENTNAV_ERROR_TIME_BACKWARDS);
  p = make_pose(0.5, 0.0, 0.0, 0.0);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_pose(nav, &p),
                  INTENTNAV_ERROR_TIME_BACKWARDS);

  /* A newer, larger struct (as a later header would pass) is accepted. */
  memset(&bigger, 0x5a, sizeof bigger);
  bigger.pose = make_pose(0.75, 0.0, 0.0, 0.0);
  bigger.pose.struct_size = (uint32_t)sizeof bigger;
  EXPECT_OK_UNCHANGED(nav, &ref, intentnav_navigator_push_pose(nav, &bigger.pose));

  snapshot_free(&empty);
  snapshot_free(&ref);
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static void test_windows_and_layers(void) {
  intentnav_navigator* nav = create_default();
  intentnav_pose p = make_pose(0.0, 1.025, -2.025, 0.0); /* cell (row 40, col 20) */
  intentnav_window_info local, global, info;
  struct {
    intentnav_window_info info;
    unsigned char future_fields[16];
  } bigger;
  uint8_t *packed, *occupancy, *explored, *footprint, *trajectory, *arena, *padded;
  const size_t local_size = 448 * 448, stride = 500;
  const size_t padded_need = stride * 447 + 448;
  size_t i, j, n_footprint = 0;
  map_snapshot ref;
  printf("get_window and read_layer\n");
  if (nav == NULL) return;
  g_nav = nav;
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));

  local = get_window_info(nav, INTENTNAV_WINDOW_LOCAL);
  CHECK(local.struct_size == sizeof local);
  CHECK(local.width == 448 && local.height == 448 && local.resolution == 0.05);
  CHECK(local.row0 == 40 - 224 && local.col0 == 20 - 224);
  CHECK(local.agent_row == 224 && local.agent_col == 224);
  CHECK(local.origin_x > local.col0 * 0.05 - 1e-9 && local.origin_x < local.col0 * 0.05 + 1e-9);
  CHECK(local.origin_y > -local.row0 * 0.05 - 1e-9 && local.origin_y < -local.row0 * 0.05 + 1e-9);
  global = get_window_info(nav, INTENTNAV_WINDOW_GLOBAL);
  CHECK(global.width == 1344 && global.height == 1344 && global.resolution == 0.05);
  CHECK(global.row0 == 40 - 672 && global.col0 == 20 - 672);
  CHECK(global.agent_row == 672 && global.agent_col == 672);

  snapshot_take(nav, &ref);
  memset(&info, 0x5a, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_window(nav, 7, &info),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_window(nav, -1, &info),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(info.width == 0x5a5a5a5a && info.agent_col == 0x5a5a5a5a);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, NULL),
                  INTENTNAV_ERROR_NULL_ARGUMENT);
  info.struct_size = 0;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &info),
                  INTENTNAV_ERROR_STRUCT_SIZE);
  info.struct_size = (uint32_t)offsetof(intentnav_window_info, agent_col);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &info),
                  INTENTNAV_ERROR_STRUCT_SIZE);
  CHECK(info.width == 0x5a5a5a5a);
  /* A larger caller struct: the known fields are filled, the rest left alone. */
  memset(&bigger, 0x5a, sizeof bigger);
  bigger.info.struct_size = (uint32_t)sizeof bigger;
  CHECK_OK(nav, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &bigger.info));
  CHECK(bigger.info.width == 448 && bigger.info.row0 == local.row0 && bigger.info.agent_col == 224);
  CHECK(bigger.future_fields[0] == 0x5a && bigger.future_fields[15] == 0x5a);

  /* Layers right after one pose: footprint disc at the agent, inside trajectory, inside
   * explored; no occupancy. */
  occupancy = read_layer_alloc(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_OCCUPANCY, NULL);
  explored = read_layer_alloc(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_EXPLORED, NULL);
  footprint = read_layer_alloc(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_FOOTPRINT, NULL);
  trajectory = read_layer_alloc(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_TRAJECTORY, NULL);
  if (occupancy && explored && footprint && trajectory) {
    int values_ok = 1, nested = 1, occupied = 0;
    for (i = 0; i < local_size; ++i) {
      const uint8_t* layers[4];
      layers[0] = occupancy;
      layers[1] = explored;
      layers[2] = footprint;
      layers[3] = trajectory;
      for (j = 0; j < 4; ++j) values_ok &= layers[j][i] == 0 || layers[j][i] == 255;
      if (footprint[i]) ++n_footprint;
      if (footprint[i] && !trajectory[i]) nested = 0;
      if (trajectory[i] && !explored[i]) nested = 0;
      if (occupancy[i]) occupied = 1;
    }
    CHECK(values_ok);
    CHECK(nested);
    CHECK(!occupied);
    CHECK(footprint[224 * 448 + 224] == 255);
    CHECK(cell_at(footprint, &local, 1.025, -2.025) == 255);
    /* Radius 0.18 m: about pi (0.18 / 0.05)^2 = 41 cells. */
    CHECK(n_footprint >= 30 && n_footprint <= 60);
    CHECK(cell_at(footprint, &local, 1.025 + 0.5, -2.025) == 0);
    CHECK(cell_at(explored, &local, 1.025 + 0.5, -2.025) == 0);
  }

  /* read_layer argument checks; the buffer is untouched on error. */
  packed = (uint8_t*)malloc(local_size);
  /* Spare room in front of the buffer keeps an unchecked stride from corrupting the heap. */
  arena = (uint8_t*)malloc(padded_need + 4096);
  padded = arena ? arena + 2048 : NULL;
  if (packed && padded) {
    memset(packed, 0x5a, local_size);
    EXPECT_REJECTED(nav, &ref,
                    intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL,
                                                   INTENTNAV_LAYER_OCCUPANCY, NULL, local_size, 0),
                    INTENTNAV_ERROR_NULL_ARGUMENT);
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, 7, INTENTNAV_LAYER_OCCUPANCY, packed, local_size, 0),
        INTENTNAV_ERROR_INVALID_ARGUMENT);
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, -1, INTENTNAV_LAYER_OCCUPANCY, packed, local_size, 0),
        INTENTNAV_ERROR_INVALID_ARGUMENT);
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL, 9, packed, local_size, 0),
        INTENTNAV_ERROR_INVALID_ARGUMENT);
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL, -1, packed, local_size, 0),
        INTENTNAV_ERROR_INVALID_ARGUMENT);
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_OCCUPANCY,
                                       packed, local_size, 447),
        INTENTNAV_ERROR_BUFFER_TOO_SMALL);
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_OCCUPANCY,
                                       packed, local_size - 1, 0),
        INTENTNAV_ERROR_BUFFER_TOO_SMALL);
    EXPECT_REJECTED(nav, &ref,
                    intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL,
                                                   INTENTNAV_LAYER_OCCUPANCY, packed, 0, 0),
                    INTENTNAV_ERROR_BUFFER_TOO_SMALL);
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_GLOBAL, INTENTNAV_LAYER_OCCUPANCY,
                                       packed, local_size, 0),
        INTENTNAV_ERROR_BUFFER_TOO_SMALL);
    CHECK(packed[0] == 0x5a && packed[local_size - 1] == 0x5a);
    memset(padded, 0x5a, padded_need);
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_EXPLORED,
                                       padded, padded_need - 1, stride),
        INTENTNAV_ERROR_BUFFER_TOO_SMALL);
    /* stride * (height - 1) + width overflows size_t: must not pass the size check. */
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_EXPLORED,
                                       padded, local_size, SIZE_MAX),
        INTENTNAV_ERROR_BUFFER_TOO_SMALL);
    EXPECT_REJECTED(
        nav, &ref,
        intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_EXPLORED,
                                       padded, local_size, SIZE_MAX / 447 + 1),
        INTENTNAV_ERROR_BUFFER_TOO_SMALL);
    CHECK(padded[0] == 0x5a && padded[padded_need - 1] == 0x5a);

    /* Exactly stride * (height - 1) + width bytes with a padded stride: the same rows. */
    CHECK_OK(nav,
             intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_EXPLORED,
                                            padded, padded_need, stride));
    CHECK_OK(nav,
             intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_EXPLORED,
                                            packed, local_size, 448));
    {
      int same = 1, padding_kept = 1;
      for (i = 0; i < 448; ++i) {
        same &= memcmp(padded + i * stride, packed + i * 448, 448) == 0;
        if (i < 447) {
          for (j = 448; j < stride; ++j) padding_kept &= padded[i * stride + j] == 0x5a;
        }
      }
      CHECK(same);
      CHECK(padding_kept);
      CHECK(explored != NULL && memcmp(packed, explored, local_size) == 0);
    }
  }

  /* Moving 1 m east: footprint follows, trajectory keeps the swept corridor, the global
   * window stays (drift below a sixth of it), the local window recentres. */
  p = make_pose(1.0, 2.025, -2.025, 0.0);
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
  info = get_window_info(nav, INTENTNAV_WINDOW_GLOBAL);
  CHECK(info.row0 == global.row0 && info.col0 == global.col0);
  CHECK(info.agent_row == 672 && info.agent_col == 672 + 20);
  info = get_window_info(nav, INTENTNAV_WINDOW_LOCAL);
  CHECK(info.row0 == local.row0 && info.col0 == local.col0 + 20);
  CHECK(info.agent_row == 224 && info.agent_col == 224);
  free(footprint);
  free(trajectory);
  footprint = read_layer_alloc(nav, INTENTNAV_WINDOW_GLOBAL, INTENTNAV_LAYER_FOOTPRINT, &info);
  trajectory = read_layer_alloc(nav, INTENTNAV_WINDOW_GLOBAL, INTENTNAV_LAYER_TRAJECTORY, NULL);
  CHECK(cell_at(footprint, &info, 2.025, -2.025) == 255);
  CHECK(cell_at(footprint, &info, 1.025, -2.025) == 0);
  CHECK(cell_at(trajectory, &info, 1.025, -2.025) == 255);
  CHECK(cell_at(trajectory, &info, 1.525, -2.025) == 255);
  CHECK(cell_at(trajectory, &info, 2.025, -2.025) == 255);
  CHECK(cell_at(trajectory, &info, 1.525, -2.025 + 0.5) == 0);

  free(occupancy);
  free(explored);
  free(footprint);
  free(trajectory);
  free(packed);
  free(arena);
  snapshot_free(&ref);
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

/* Frontiers of the last update agree with each other: sizes, cells, representatives. */
static size_t check_frontiers_consistent(intentnav_navigator* nav) {
  intentnav_frontier frontiers[40];
  intentnav_window_info global;
  uint8_t* occupancy;
  size_t n = 777, queried = 777, copied = 777, i, k;
  g_nav = nav;
  CHECK_OK(nav, intentnav_navigator_update_frontiers(nav, &n));
  CHECK(n <= 32);
  if (n > 32) return 0;
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, NULL, 0, &queried));
  CHECK(queried == n);
  memset(frontiers, 0, sizeof frontiers);
  frontiers[0].struct_size = (uint32_t)sizeof frontiers[0];
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, frontiers, 40, &copied));
  CHECK(copied == n);
  occupancy = read_layer_alloc(nav, INTENTNAV_WINDOW_GLOBAL, INTENTNAV_LAYER_OCCUPANCY, &global);
  for (i = 0; i < n; ++i) {
    const intentnav_frontier* f = &frontiers[i];
    const double res = global.resolution;
    size_t cells_n = 777;
    int32_t* cells;
    int rep_found = 0, inside = 1, free_cells = 1;
    CHECK(f->struct_size == sizeof *f);
    CHECK(f->size_cells >= 1);
    if (i > 0) CHECK(f->size_cells <= frontiers[i - 1].size_cells); /* largest first */
    /* The representative point lies in the representative cell. */
    CHECK(f->x >= f->col * res - 1e-9 && f->x <= (f->col + 1) * res + 1e-9);
    CHECK(f->y <= -f->row * res + 1e-9 && f->y >= -(f->row + 1) * res - 1e-9);
    CHECK_OK(nav, intentnav_navigator_get_frontier_cells(nav, i, NULL, 0, &cells_n));
    CHECK(cells_n == f->size_cells);
    cells = (int32_t*)malloc(2 * sizeof(int32_t) * (cells_n ? cells_n : 1));
    if (cells == NULL) continue;
    CHECK_OK(nav, intentnav_navigator_get_frontier_cells(nav, i, cells, cells_n, &cells_n));
    CHECK(cells_n == f->size_cells);
    for (k = 0; k < cells_n; ++k) {
      const int32_t row = cells[2 * k], col = cells[2 * k + 1];
      const int32_t wr = row - global.row0, wc = col - global.col0;
      if (row == f->row && col == f->col) rep_found = 1;
      if (wr < 0 || wc < 0 || wr >= global.height || wc >= global.width) {
        inside = 0;
      } else if (occupancy && occupancy[(size_t)wr * global.width + wc]) {
        free_cells = 0;
      }
    }
    CHECK(rep_found);
    CHECK(inside);     /* in the (default, global) frontier window */
    CHECK(free_cells); /* a frontier is free space, never an obstacle */
    free(cells);
  }
  EXPECT_ERROR(nav, intentnav_navigator_get_frontier_cells(nav, n, NULL, 0, &queried),
               INTENTNAV_ERROR_INDEX_OUT_OF_RANGE);
  free(occupancy);
  return n;
}

static void test_depth(void) {
  intentnav_navigator *nav = create_with_poses(), *nav_u16 = create_with_poses(),
                      *nav_cam = create_with_poses();
  intentnav_depth_frame f;
  intentnav_window_info local;
  uint8_t *occupancy, *explored;
  map_snapshot ref, wall, other;
  double y;
  printf("push_depth\n");
  if (nav == NULL || nav_u16 == NULL || nav_cam == NULL) return;
  g_nav = nav;
  snapshot_take(nav, &ref);

  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, NULL),
                  INTENTNAV_ERROR_NULL_ARGUMENT);
  f = make_depth_frame(0.5);
  f.struct_size = 0;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_STRUCT_SIZE);
  /* One byte short of the first released layout (which ends at camera_orientation). */
  f.struct_size = (uint32_t)(offsetof(intentnav_depth_frame, data_size) - 1);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_STRUCT_SIZE);
  f.struct_size = (uint32_t)offsetof(intentnav_depth_frame, camera_orientation);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_STRUCT_SIZE);
  f = make_depth_frame(0.5);
  f.data = NULL;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_NULL_ARGUMENT);
  f = make_depth_frame(0.5);
  f.width = 0;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  f.width = -640;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  f = make_depth_frame(0.5);
  f.height = 9000;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  f = make_depth_frame(0.5);
  f.width = 9000;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  f = make_depth_frame(0.5);
  f.stride_bytes = IMG_W * 4 - 4; /* smaller than a row */
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  f.stride_bytes = 1;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  f.stride_bytes = IMG_W * 4 + 2; /* not a whole number of pixels */
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  f = make_depth_frame(0.5);
  f.data = g_wall_u16;
  f.encoding = INTENTNAV_DEPTH_UINT16_MM;
  f.stride_bytes = IMG_W * 2 - 2;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  f = make_depth_frame(0.5);
  f.encoding = 5;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_UNSUPPORTED_ENCODING);
  f.encoding = -1;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_UNSUPPORTED_ENCODING);
  f = make_depth_frame(0.5);
  f.fx = 0.0;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  f = make_depth_frame(0.5);
  f.fy = -1.0;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  f = make_depth_frame(0.5);
  f.fx = NAN;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_NON_FINITE);
  f = make_depth_frame(0.5);
  f.cy = INFINITY;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_NON_FINITE);
  f = make_depth_frame(0.5);
  f.has_camera_pose = 1;
  f.camera_position[2] = NAN;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_NON_FINITE);
  f = make_depth_frame(0.5);
  f.has_camera_pose = 1;
  f.camera_orientation[1] = INFINITY;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_NON_FINITE);
  f = make_depth_frame(0.5);
  f.has_camera_pose = 1;
  f.camera_orientation[0] = 2.0;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  f = make_depth_frame(NAN);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_NON_FINITE);
  f = make_depth_frame(INFINITY);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_NON_FINITE);
  /* Poses cover [0, 1] plus max_extrapolation 0.1 s. */
  f = make_depth_frame(1.2);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_POSE_UNAVAILABLE);
  f = make_depth_frame(-0.5);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_POSE_UNAVAILABLE);

  /* The wall frame. */
  f = make_depth_frame(0.5);
  CHECK_OK(nav, intentnav_navigator_push_depth(nav, &f));
  snapshot_take(nav, &wall);
  CHECK(!snapshot_equal(&ref, &wall));
  occupancy = read_layer_alloc(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_OCCUPANCY, &local);
  explored = read_layer_alloc(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_EXPLORED, NULL);
  CHECK(local.width == 448 && local.height == 448);
  CHECK(local.agent_row == 224 && local.agent_col == 224);
  CHECK(local.row0 == -224 && local.col0 == -224);
  if (occupancy && explored) {
    int wall_ok = 1, free_ok = 1;
    /* The wall: x in [3.0, 3.05), |y| < 1 m (cell centres); in front of it and behind it, at
     * x in [2.95, 3.0) and [3.05, 3.1), nothing. */
    for (y = -0.975; y < 1.0; y += 0.05) {
      wall_ok &= cell_at(occupancy, &local, 3.025, y) == 255;
      wall_ok &= cell_at(explored, &local, 3.025, y) == 255;
      free_ok &= cell_at(occupancy, &local, 2.975, y) == 0;
      free_ok &= cell_at(occupancy, &local, 3.075, y) == 0;
    }
    CHECK(wall_ok);
    CHECK(free_ok);
    CHECK(cell_at(occupancy, &local, 3.025, 0.0) == 255);
    CHECK(cell_at(occupancy, &local, 3.0, 0.0) == 255);
    /* Floor in front of the wall: explored and free. */
    CHECK(cell_at(explored, &local, 2.0, 0.0) == 255);
    CHECK(cell_at(occupancy, &local, 2.0, 0.0) == 0);
    CHECK(cell_at(explored, &local, 2.9, 0.5) == 255);
    CHECK(cell_at(occupancy, &local, 2.9, 0.5) == 0);
    CHECK(cell_at(explored, &local, 1.0, 0.0) == 255); /* near-field fill */
    CHECK(cell_at(occupancy, &local, 1.0, 0.0) == 0);
    /* Behind the robot and behind the wall: unexplored. */
    CHECK(cell_at(explored, &local, -2.0, 0.0) == 0);
    CHECK(cell_at(occupancy, &local, -2.0, 0.0) == 0);
    CHECK(cell_at(explored, &local, 6.0, 0.0) == 0);
    CHECK(cell_at(occupancy, &local, 6.0, 0.0) == 0);
    /* Outside the 79 degree field of view. */
    CHECK(cell_at(explored, &local, 1.0, 2.0) == 0);
  }
  free(occupancy);
  free(explored);

  /* Rejected after a frame: an older stamp, and one past the pose history. */
  f = make_depth_frame(0.4);
  EXPECT_REJECTED(nav, &wall, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_TIME_BACKWARDS);
  f = make_depth_frame(1.2);
  EXPECT_REJECTED(nav, &wall, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_POSE_UNAVAILABLE);
  f = make_depth_frame(-0.5);
  EXPECT_REJECTED(nav, &wall, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_TIME_BACKWARDS);
  f = make_depth_frame(0.6);
  f.encoding = 5;
  EXPECT_REJECTED(nav, &wall, intentnav_navigator_push_depth(nav, &f),
                  INTENTNAV_ERROR_UNSUPPORTED_ENCODING);
  /* The rejected 1.2 did not become the last depth stamp: 0.6 is accepted. The camera pose
   * fields are ignored without has_camera_pose, and the same frame from the same pose
   * changes nothing. An equal stamp is not "backwards"; 1.05 is within max_extrapolation. */
  f = make_depth_frame(0.6);
  f.camera_position[0] = NAN;
  f.camera_orientation[0] = 7.0;
  EXPECT_OK_UNCHANGED(nav, &wall, intentnav_navigator_push_depth(nav, &f));
  EXPECT_OK_UNCHANGED(nav, &wall, intentnav_navigator_push_depth(nav, &f));
  f = make_depth_frame(1.05);
  EXPECT_OK_UNCHANGED(nav, &wall, intentnav_navigator_push_depth(nav, &f));

  /* The same wall as UINT16_MM (3000 mm) with padded rows: identical occupancy. */
  g_nav = nav_u16;
  f = make_depth_frame(0.5);
  f.data = g_wall_u16;
  f.encoding = INTENTNAV_DEPTH_UINT16_MM;
  f.stride_bytes = U16_STRIDE_PX * sizeof(uint16_t);
  CHECK_OK(nav_u16, intentnav_navigator_push_depth(nav_u16, &f));
  snapshot_take(nav_u16, &other);
  CHECK(snapshot_layer_equal(&wall, &other, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_OCCUPANCY));
  CHECK(snapshot_layer_equal(&wall, &other, INTENTNAV_WINDOW_GLOBAL, INTENTNAV_LAYER_OCCUPANCY));
  snapshot_free(&other);

  /* The same wall with an explicit camera pose equal to body * mount (0.88 m up, optical z
   * along world x): identical map. World <- optical is the quaternion (0.5, -0.5, 0.5, -0.5). */
  g_nav = nav_cam;
  f = make_depth_frame(0.5);
  f.has_camera_pose = 1;
  f.camera_position[0] = 0.0;
  f.camera_position[1] = 0.0;
  f.camera_position[2] = CAM_HEIGHT;
  f.camera_orientation[0] = 0.5;
  f.camera_orientation[1] = -0.5;
  f.camera_orientation[2] = 0.5;
  f.camera_orientation[3] = -0.5;
  CHECK_OK(nav_cam, intentnav_navigator_push_depth(nav_cam, &f));
  snapshot_take(nav_cam, &other);
  CHECK(snapshot_equal(&wall, &other));
  snapshot_free(&other);

  /* Frontiers of the wall scene: the two sides of the viewing wedge at least. */
  g_nav = nav;
  {
    size_t n = check_frontiers_consistent(nav);
    CHECK(n >= 1);
  }

  snapshot_free(&ref);
  snapshot_free(&wall);
  intentnav_navigator_destroy(nav);
  intentnav_navigator_destroy(nav_u16);
  intentnav_navigator_destroy(nav_cam);
  g_nav = NULL;
}

static void test_lidar(void) {
  intentnav_navigator *nav = create_with_poses(), *nav_world = create_with_poses();
  intentnav_lidar_scan s;
  intentnav_window_info local;
  uint8_t *occupancy, *explored;
  map_snapshot ref, wall, other;
  float one_point[3] = {3.0f, 0.0f, 0.5f};
  double x, y;
  printf("push_lidar\n");
  if (nav == NULL || nav_world == NULL) return;
  g_nav = nav;
  snapshot_take(nav, &ref);

  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, NULL),
                  INTENTNAV_ERROR_NULL_ARGUMENT);
  s = make_scan(0.5);
  s.struct_size = 0;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s), INTENTNAV_ERROR_STRUCT_SIZE);
  s.struct_size = (uint32_t)offsetof(intentnav_lidar_scan, frame);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s), INTENTNAV_ERROR_STRUCT_SIZE);
  s = make_scan(0.5);
  s.points = NULL;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_NULL_ARGUMENT);
  s = make_scan(0.5);
  s.stride_floats = 2;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  s.stride_floats = 1;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  /* Over the 4 194 304 point limit (checked before any point is read). */
  s = make_scan(0.5);
  s.points = one_point;
  s.stride_floats = 3;
  s.count = 5000000;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  s.count = 4194305;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  s = make_scan(0.5);
  s.frame = 3;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  s.frame = -1;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_INVALID_ARGUMENT);
  s = make_scan(NAN);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s), INTENTNAV_ERROR_NON_FINITE);
  s = make_scan(-INFINITY);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s), INTENTNAV_ERROR_NON_FINITE);
  s = make_scan(1.2);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_POSE_UNAVAILABLE);
  s = make_scan(-0.5);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_POSE_UNAVAILABLE);

  /* An empty scan (NULL points, count 0) is valid and changes nothing. */
  s = make_scan(0.45);
  s.points = NULL;
  s.count = 0;
  EXPECT_OK_UNCHANGED(nav, &ref, intentnav_navigator_push_lidar(nav, &s));

  /* The wall scan, in the sensor frame (identity mount at the body origin). */
  s = make_scan(0.5);
  CHECK_OK(nav, intentnav_navigator_push_lidar(nav, &s));
  snapshot_take(nav, &wall);
  occupancy = read_layer_alloc(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_OCCUPANCY, &local);
  explored = read_layer_alloc(nav, INTENTNAV_WINDOW_LOCAL, INTENTNAV_LAYER_EXPLORED, NULL);
  if (occupancy && explored) {
    int wall_ok = 1, ray_ok = 1;
    for (y = -0.975; y < 0.99; y += 0.05) {
      wall_ok &= cell_at(occupancy, &local, 3.025, y) == 255;
      wall_ok &= cell_at(explored, &local, 3.025, y) == 255;
    }
    /* Cells on the ray to the wall along y = 0 (and y = +-0.5): explored, free. */
    for (x = 0.025; x < 3.0; x += 0.05) {
      ray_ok &= cell_at(explored, &local, x, -0.025) == 255;
      ray_ok &= cell_at(occupancy, &local, x, -0.025) == 0;
    }
    for (x = 0.525; x < 2.95; x += 0.05) {
      ray_ok &= cell_at(explored, &local, x, x * 0.5 / 3.02) == 255;
      ray_ok &= cell_at(explored, &local, x, -x * 0.5 / 3.02) == 255;
    }
    CHECK(wall_ok);
    CHECK(ray_ok);
    CHECK(cell_at(occupancy, &local, 2.975, 0.0) == 0);
    CHECK(cell_at(occupancy, &local, 3.075, 0.0) == 0);
    /* Behind the wall and behind the robot: unexplored. */
    CHECK(cell_at(explored, &local, 3.525, 0.0) == 0);
    CHECK(cell_at(explored, &local, 6.0, 0.0) == 0);
    CHECK(cell_at(explored, &local, -2.0, 0.0) == 0);
    /* Above the band: dropped. Below it: floor (explored, free). Speckle, out of sector: gone. */
    CHECK(cell_at(explored, &local, 2.525, 1.525) == 0);
    CHECK(cell_at(occupancy, &local, 2.525, 1.525) == 0);
    CHECK(cell_at(explored, &local, 1.025, -0.625) == 255);
    CHECK(cell_at(occupancy, &local, 1.025, -0.625) == 0);
    CHECK(cell_at(explored, &local, 2.025, -1.525) == 0);
    CHECK(cell_at(occupancy, &local, 2.025, -1.525) == 0);
    CHECK(cell_at(explored, &local, 1.025, 1.775) == 0);
    CHECK(cell_at(occupancy, &local, 1.025, 1.775) == 0);
  }
  free(occupancy);
  free(explored);

  /* Rejected after a scan. */
  s = make_scan(0.4);
  EXPECT_REJECTED(nav, &wall, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_TIME_BACKWARDS);
  s = make_scan(1.2);
  EXPECT_REJECTED(nav, &wall, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_POSE_UNAVAILABLE);
  s = make_scan(0.6);
  s.stride_floats = 2;
  EXPECT_REJECTED(nav, &wall, intentnav_navigator_push_lidar(nav, &s),
                  INTENTNAV_ERROR_SIZE_MISMATCH);
  /* The rejected 1.2 did not become the last LiDAR stamp; the same scan changes nothing. */
  s = make_scan(0.6);
  EXPECT_OK_UNCHANGED(nav, &wall, intentnav_navigator_push_lidar(nav, &s));

  /* The same points given in the WORLD frame (the body sits at the origin): same map. */
  g_nav = nav_world;
  s = make_scan(0.5);
  s.frame = INTENTNAV_POINTS_WORLD;
  CHECK_OK(nav_world, intentnav_navigator_push_lidar(nav_world, &s));
  snapshot_take(nav_world, &other);
  CHECK(snapshot_equal(&wall, &other));
  snapshot_free(&other);

  g_nav = nav;
  check_frontiers_consistent(nav);

  snapshot_free(&ref);
  snapshot_free(&wall);
  intentnav_navigator_destroy(nav);
  intentnav_navigator_destroy(nav_world);
  g_nav = NULL;
}

static int frontiers_equal(const intentnav_frontier* a, const intentnav_frontier* b, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i) {
    if (a[i].struct_size != b[i].struct_size || a[i].x != b[i].x || a[i].y != b[i].y ||
        a[i].row != b[i].row || a[i].col != b[i].col || a[i].size_cells != b[i].size_cells) {
      return 0;
    }
  }
  return 1;
}

static void test_frontier_api(void) {
  intentnav_navigator* nav = create_with_poses();
  intentnav_depth_frame f = make_depth_frame(0.5);
  intentnav_frontier first[32], again[32], sentinel[32];
  struct bigger_frontier {
    intentnav_frontier f;
    double future_fields[2];
  } bigger[32];
  int32_t* cells = NULL;
  int32_t cells_sentinel[4] = {0x5a, 0x5a, 0x5a, 0x5a};
  size_t n = 0, count, cells_n = 0, i, j;
  printf("frontier getters\n");
  if (nav == NULL) return;
  g_nav = nav;

  /* Before any update: no frontiers, which is not an error. */
  count = 777;
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, NULL, 0, &count));
  CHECK(count == 0);
  memset(first, 0, sizeof first);
  first[0].struct_size = (uint32_t)sizeof first[0];
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, first, 32, &count));
  CHECK(count == 0);
  count = 777;
  EXPECT_ERROR(nav, intentnav_navigator_get_frontier_cells(nav, 0, NULL, 0, &count),
               INTENTNAV_ERROR_INDEX_OUT_OF_RANGE);

  CHECK_OK(nav, intentnav_navigator_push_depth(nav, &f));
  CHECK_OK(nav, intentnav_navigator_update_frontiers(nav, NULL)); /* count may be NULL */
  CHECK_OK(nav, intentnav_navigator_update_frontiers(nav, &n));
  CHECK(n >= 1 && n <= 32);
  if (n < 1 || n > 32) {
    intentnav_navigator_destroy(nav);
    return;
  }
  memset(first, 0, sizeof first);
  first[0].struct_size = (uint32_t)sizeof first[0];
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, first, n, &count));
  CHECK(count == n);

  /* get_frontiers errors; the caller's array is untouched. */
  EXPECT_ERROR(nav, intentnav_navigator_get_frontiers(nav, again, 32, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_frontiers(nav, NULL, 3, &count),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  memset(sentinel, 0x5a, sizeof sentinel);
  sentinel[0].struct_size = (uint32_t)sizeof sentinel[0];
  memcpy(again, sentinel, sizeof again);
  count = 777;
  EXPECT_ERROR(nav, intentnav_navigator_get_frontiers(nav, again, n - 1, &count),
               INTENTNAV_ERROR_BUFFER_TOO_SMALL);
  CHECK(count == n);
  CHECK(memcmp(again, sentinel, sizeof again) == 0);
  count = 777;
  EXPECT_ERROR(nav, intentnav_navigator_get_frontiers(nav, again, 0, &count),
               INTENTNAV_ERROR_BUFFER_TOO_SMALL);
  CHECK(count == n);
  CHECK(memcmp(again, sentinel, sizeof again) == 0);
  again[0].struct_size = 0;
  EXPECT_ERROR(nav, intentnav_navigator_get_frontiers(nav, again, 32, &count),
               INTENTNAV_ERROR_STRUCT_SIZE);
  again[0].struct_size = (uint32_t)offsetof(intentnav_frontier, size_cells);
  EXPECT_ERROR(nav, intentnav_navigator_get_frontiers(nav, again, 32, &count),
               INTENTNAV_ERROR_STRUCT_SIZE);
  CHECK(memcmp(&again[1], &sentinel[1], sizeof again - sizeof again[0]) == 0);
  /* The count query. */
  count = 777;
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, NULL, 0, &count));
  CHECK(count == n);

  /* Larger caller elements (a later header): laid out with the caller's struct_size. */
  memset(bigger, 0x5a, sizeof bigger);
  bigger[0].f.struct_size = (uint32_t)sizeof bigger[0];
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, &bigger[0].f, 32, &count));
  CHECK(count == n);
  {
    int same = 1, extras_kept = 1;
    for (i = 0; i < n; ++i) {
      same &= bigger[i].f.struct_size == sizeof bigger[0] && bigger[i].f.x == first[i].x &&
              bigger[i].f.y == first[i].y && bigger[i].f.row == first[i].row &&
              bigger[i].f.col == first[i].col && bigger[i].f.size_cells == first[i].size_cells;
      const unsigned char* extra = (const unsigned char*)bigger[i].future_fields;
      for (j = 0; j < sizeof bigger[i].future_fields; ++j) extras_kept &= extra[j] == 0x5a;
    }
    CHECK(same);
    CHECK(extras_kept);
  }

  /* get_frontier_cells errors. */
  EXPECT_ERROR(nav, intentnav_navigator_get_frontier_cells(nav, 0, NULL, 0, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_frontier_cells(nav, 0, NULL, 2, &count),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  count = 777;
  EXPECT_ERROR(nav, intentnav_navigator_get_frontier_cells(nav, n, NULL, 0, &count),
               INTENTNAV_ERROR_INDEX_OUT_OF_RANGE);
  CHECK(count == 777);
  EXPECT_ERROR(nav, intentnav_navigator_get_frontier_cells(nav, n + 100, cells_sentinel, 2, &count),
               INTENTNAV_ERROR_INDEX_OUT_OF_RANGE);
  CHECK_OK(nav, intentnav_navigator_get_frontier_cells(nav, 0, NULL, 0, &cells_n));
  CHECK(cells_n == first[0].size_cells && cells_n >= 2);
  cells = (int32_t*)malloc(2 * sizeof(int32_t) * (cells_n + 1));
  if (cells != NULL && cells_n >= 2) {
    memset(cells, 0x5a, 2 * sizeof(int32_t) * (cells_n + 1));
    count = 777;
    EXPECT_ERROR(nav, intentnav_navigator_get_frontier_cells(nav, 0, cells, cells_n - 1, &count),
                 INTENTNAV_ERROR_BUFFER_TOO_SMALL);
    CHECK(count == cells_n);
    CHECK(cells[0] == 0x5a5a5a5a && cells[1] == 0x5a5a5a5a);
    /* Exactly enough, with a guard pair after it. */
    CHECK_OK(nav, intentnav_navigator_get_frontier_cells(nav, 0, cells, cells_n, &count));
    CHECK(count == cells_n);
    CHECK(cells[2 * cells_n] == 0x5a5a5a5a && cells[2 * cells_n + 1] == 0x5a5a5a5a);
  }
  free(cells);

  /* None of the errors disturbed the stored frontiers; a second update is deterministic. */
  memset(again, 0, sizeof again);
  again[0].struct_size = (uint32_t)sizeof again[0];
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, again, 32, &count));
  CHECK(count == n && frontiers_equal(first, again, n));
  CHECK_OK(nav, intentnav_navigator_update_frontiers(nav, &count));
  CHECK(count == n);
  memset(again, 0, sizeof again);
  again[0].struct_size = (uint32_t)sizeof again[0];
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, again, 32, &count));
  CHECK(count == n && frontiers_equal(first, again, n));

  /* frontier.max_count caps the number of frontiers. */
  {
    intentnav_navigator* capped = NULL;
    intentnav_pose p0 = make_pose(0.0, 0.0, 0.0, 0.0), p1 = make_pose(1.0, 0.0, 0.0, 0.0);
    CHECK_OK(NULL, intentnav_navigator_create("frontier:\n  max_count: 1\n", INTENTNAV_API_VERSION,
                                              &capped));
    if (capped != NULL) {
      g_nav = capped;
      CHECK_OK(capped, intentnav_navigator_push_pose(capped, &p0));
      CHECK_OK(capped, intentnav_navigator_push_pose(capped, &p1));
      CHECK_OK(capped, intentnav_navigator_push_depth(capped, &f));
      CHECK(check_frontiers_consistent(capped) == 1);
      intentnav_navigator_destroy(capped);
    }
  }

  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static void test_map_stats(void) {
  intentnav_navigator* nav = create_default();
  intentnav_pose p = make_pose(0.0, 0.0, 0.0, 0.0);
  intentnav_map_stats stats;
  struct {
    intentnav_map_stats stats;
    unsigned char future_fields[16];
  } bigger;
  map_snapshot ref;
  printf("get_map_stats\n");
  if (nav == NULL) return;
  g_nav = nav;
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
  snapshot_take(nav, &ref);

  memset(&stats, 0x5a, sizeof stats);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_map_stats(nav, NULL),
                  INTENTNAV_ERROR_NULL_ARGUMENT);
  stats.struct_size = 0;
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_map_stats(nav, &stats),
                  INTENTNAV_ERROR_STRUCT_SIZE);
  stats.struct_size = (uint32_t)offsetof(intentnav_map_stats, memory_bytes);
  EXPECT_REJECTED(nav, &ref, intentnav_navigator_get_map_stats(nav, &stats),
                  INTENTNAV_ERROR_STRUCT_SIZE);
  CHECK(stats.tiles == UINT64_C(0x5a5a5a5a5a5a5a5a));

  memset(&stats, 0, sizeof stats);
  stats.struct_size = (uint32_t)sizeof stats;
  CHECK_OK(nav, intentnav_navigator_get_map_stats(nav, &stats));
  CHECK(stats.struct_size == sizeof stats);
  /* The footprint at the origin touches the four tiles around it; 64 x 64 one-byte cells. */
  CHECK(stats.tiles >= 1 && stats.tiles <= 4);
  CHECK(stats.memory_bytes >= stats.tiles * 64u * 64u);

  memset(&bigger, 0x5a, sizeof bigger);
  bigger.stats.struct_size = (uint32_t)sizeof bigger;
  CHECK_OK(nav, intentnav_navigator_get_map_stats(nav, &bigger.stats));
  CHECK(bigger.stats.tiles == stats.tiles && bigger.stats.memory_bytes == stats.memory_bytes);
  CHECK(bigger.future_fields[0] == 0x5a && bigger.future_fields[15] == 0x5a);

  snapshot_free(&ref);
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

int main(void) {
  const char* verbose = getenv("CAPI_TEST_VERBOSE");
  g_verbose = verbose != NULL && verbose[0] != '\0' && verbose[0] != '0';
  g_fx = 320.0 / tan_degrees(39.5);
  build_wall_images();
  build_lidar_points();
  /* Errors are logged at DEBUG; keep the default (stderr, WARN and up) quiet. */
  intentnav_set_log_callback(NULL, NULL, INTENTNAV_LOG_WARN);

  test_version();
  test_status_names();
  test_config();
  test_config_file();
  test_log_callback();
  test_destroy_null();
  test_null_navigator();
  test_before_pose();
  test_push_pose();
  test_windows_and_layers();
  test_depth();
  test_lidar();
  test_frontier_api();
  test_map_stats();

  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
