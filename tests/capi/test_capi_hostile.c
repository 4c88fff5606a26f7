/*
 * Hostile and careless input through the C API, in C99 (only intentnav.h, only the .so):
 * over-claimed buffers and overflowing strides, configuration paths that are not regular
 * files, far-future stamps, absurd intrinsics, echoes of file contents and long input,
 * not-quite-strict YAML, and the documented contracts of detections, selector stats, the
 * BEV file and the panoramic sweep. Each case checks the exact status and, for sensor
 * input, that the map is unchanged. docs/reliability.md lists them ("Hostile input").
 *
 * Cases that crashed the library before it checked them run in a forked child, so a
 * regression is reported as a failed check instead of killing the suite.
 */
#define _POSIX_C_SOURCE 200809L /* fork(), mkfifo(), ftruncate() under -std=c99 */

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "intentnav/intentnav.h"

#include "capi_check.h"
#include "capi_inputs.h"

/* ------------------------------------------------------------------ helpers ----------- */

#define W 64
#define H 48
#define FX 40.0 /* 77 degrees horizontal field of view at 64 px */
static float g_depth[W * H];
static uint8_t g_rgb[W * H * 3];
static float g_points[3 * 16];

static intentnav_navigator* create_yaml(const char* yaml) {
  intentnav_navigator* nav = NULL;
  CHECK_OK(NULL, intentnav_navigator_create(yaml, INTENTNAV_API_VERSION, &nav));
  return nav;
}

static intentnav_depth_frame make_depth(double stamp) {
  intentnav_depth_frame f =
      make_float_depth(stamp, g_depth, W, H, FX, 0.5 * (W - 1), 0.5 * (H - 1));
  f.data_size = sizeof g_depth;
  return f;
}

static intentnav_rgb_frame make_rgb(double stamp) {
  intentnav_rgb_frame f;
  memset(&f, 0, sizeof f);
  f.struct_size = (uint32_t)sizeof f;
  f.stamp = stamp;
  f.data = g_rgb;
  f.width = W;
  f.height = H;
  f.encoding = INTENTNAV_PIXEL_RGB8;
  f.data_size = sizeof g_rgb;
  return f;
}

static intentnav_lidar_scan make_scan(double stamp) {
  intentnav_lidar_scan s;
  memset(&s, 0, sizeof s);
  s.struct_size = (uint32_t)sizeof s;
  s.stamp = stamp;
  s.points = g_points;
  s.count = 16;
  s.frame = INTENTNAV_POINTS_SENSOR;
  s.data_size = sizeof g_points;
  return s;
}

/* The map as a fingerprint: explored and occupied cells of the global window, tiles. */
typedef struct map_print {
  intentnav_status status;
  long explored, occupied;
  uint64_t tiles;
} map_print;

static map_print fingerprint(const intentnav_navigator* nav) {
  map_print p;
  intentnav_window_info info;
  intentnav_map_stats stats;
  memset(&p, 0, sizeof p);
  memset(&info, 0, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  p.status = intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_GLOBAL, &info);
  if (p.status == INTENTNAV_OK) {
    const size_t n = (size_t)info.width * (size_t)info.height;
    uint8_t* layer = (uint8_t*)malloc(n);
    size_t i;
    int l;
    for (l = 0; l < 2 && layer != NULL; ++l) {
      long count = 0;
      if (intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_GLOBAL, l, layer, n, 0) !=
          INTENTNAV_OK)
        count = -1;
      for (i = 0; i < n && count >= 0; ++i) count += layer[i] != 0;
      if (l == INTENTNAV_LAYER_OCCUPANCY) p.occupied = count;
      if (l == INTENTNAV_LAYER_EXPLORED) p.explored = count;
    }
    free(layer);
  }
  memset(&stats, 0, sizeof stats);
  stats.struct_size = (uint32_t)sizeof stats;
  if (intentnav_navigator_get_map_stats(nav, &stats) == INTENTNAV_OK) p.tiles = stats.tiles;
  return p;
}

static int same_map(map_print a, map_print b) {
  return a.status == b.status && a.explored == b.explored && a.occupied == b.occupied &&
         a.tiles == b.tiles;
}

/* A rejected sensor call: status `want`, message containing `needle`, map unchanged. */
#define EXPECT_REFUSED(nav, expr, want, needle)                            \
  do {                                                                     \
    const map_print before_ = fingerprint(nav);                            \
    EXPECT_ERROR_MSG(nav, expr, want, needle);                             \
    report(same_map(before_, fingerprint(nav)), (nav), __FILE__, __LINE__, \
           "map unchanged after " #expr);                                  \
  } while (0)

/* Runs `body(nav)` in a child; the child's exit status is its number of failed checks
 * (a signal, e.g. SIGSEGV from an unchecked stride, counts as one failure here). */
static void in_child(const char* what, void (*body)(void)) {
  pid_t pid;
  int status = 0;
  fflush(stdout);
  fflush(stderr);
  pid = fork();
  if (pid == 0) {
    g_failed = 0;
    body();
    fflush(stdout);
    fflush(stderr);
    _exit(g_failed > 255 ? 255 : g_failed);
  }
  if (pid < 0 || waitpid(pid, &status, 0) != pid) {
    report(0, NULL, __FILE__, __LINE__, "fork for a crash-prone case");
    return;
  }
  if (WIFSIGNALED(status)) {
    fprintf(stderr, "  %s: the child died of signal %d\n", what, WTERMSIG(status));
    report(0, NULL, __FILE__, __LINE__, what);
  } else {
    report(WEXITSTATUS(status) == 0, NULL, __FILE__, __LINE__, what);
  }
}

/* ------------------------------------------------------------------ memory safety ----- */

static void depth_strides_body(void) {
  intentnav_navigator* nav = create_with_poses();
  intentnav_depth_frame f = make_depth(0.5);
  if (nav == NULL) return;
  g_nav = nav;
  /* A stride far beyond any row (it crashed inside the depth preprocessor). */
  f.stride_bytes = (size_t)1 << 40;
  f.data_size = 0;
  EXPECT_REFUSED(nav, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_SIZE_MISMATCH,
                 "stride");
  /* stride * height wraps around (it read ~1.9 KB before the buffer). */
  f.stride_bytes = SIZE_MAX - 3;
  EXPECT_REFUSED(nav, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_SIZE_MISMATCH,
                 "stride");
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static void test_depth_extent(void) {
  intentnav_navigator* nav;
  intentnav_depth_frame f;
  printf("depth: strides and data_size\n");
  in_child("oversized and wrapping depth strides are SIZE_MISMATCH", depth_strides_body);
  nav = create_with_poses();
  if (nav == NULL) return;
  g_nav = nav;
  /* The claimed geometry does not fit in data_size. */
  f = make_depth(0.5);
  f.data_size = sizeof g_depth - 1;
  EXPECT_REFUSED(nav, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_BUFFER_TOO_SMALL,
                 "data_size");
  f = make_depth(0.5);
  f.stride_bytes = W * 4 + 8; /* padded rows the buffer does not have */
  EXPECT_REFUSED(nav, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_BUFFER_TOO_SMALL,
                 "data_size");
  /* An older caller's struct ends before data_size: garbage there is never read. */
  f = make_depth(0.5);
  f.data_size = 1;
  f.struct_size = (uint32_t)offsetof(intentnav_depth_frame, data_size);
  CHECK_OK(nav, intentnav_navigator_push_depth(nav, &f));
  /* data_size exactly the extent is accepted. */
  f = make_depth(0.6);
  CHECK_OK(nav, intentnav_navigator_push_depth(nav, &f));
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static void lidar_stride_body(void) {
  intentnav_navigator* nav = create_with_poses();
  intentnav_lidar_scan scan = make_scan(0.5);
  if (nav == NULL) return;
  g_nav = nav;
  scan.stride_floats = (size_t)1 << 40; /* points 4 TiB apart */
  scan.data_size = 0;
  EXPECT_REFUSED(nav, intentnav_navigator_push_lidar(nav, &scan), INTENTNAV_ERROR_SIZE_MISMATCH,
                 "stride");
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static void test_rgb_and_lidar_extent(void) {
  intentnav_navigator* nav = create_with_poses();
  intentnav_rgb_frame rgb;
  intentnav_lidar_scan scan;
  printf("RGB and LiDAR: data_size and strides\n");
  if (nav == NULL) return;
  g_nav = nav;
  rgb = make_rgb(0.5);
  rgb.data_size = sizeof g_rgb - 1;
  EXPECT_ERROR_MSG(nav, intentnav_navigator_push_rgb(nav, &rgb), INTENTNAV_ERROR_BUFFER_TOO_SMALL,
                   "data_size");
  rgb = make_rgb(0.5);
  rgb.stride_bytes = SIZE_MAX - 3;
  rgb.data_size = 0;
  EXPECT_ERROR_MSG(nav, intentnav_navigator_push_rgb(nav, &rgb), INTENTNAV_ERROR_SIZE_MISMATCH,
                   "stride");
  rgb = make_rgb(0.5);
  rgb.struct_size = (uint32_t)offsetof(intentnav_rgb_frame, data_size);
  rgb.data_size = 1;
  CHECK_OK(nav, intentnav_navigator_push_rgb(nav, &rgb));

  scan = make_scan(0.5);
  scan.data_size = sizeof g_points - 4;
  EXPECT_REFUSED(nav, intentnav_navigator_push_lidar(nav, &scan), INTENTNAV_ERROR_BUFFER_TOO_SMALL,
                 "data_size");
  in_child("a LiDAR stride of 2^40 floats is SIZE_MISMATCH", lidar_stride_body);
  scan = make_scan(0.5);
  scan.count = SIZE_MAX / 2;
  scan.data_size = 0;
  EXPECT_REFUSED(nav, intentnav_navigator_push_lidar(nav, &scan), INTENTNAV_ERROR_SIZE_MISMATCH,
                 NULL);
  scan = make_scan(0.5);
  CHECK_OK(nav, intentnav_navigator_push_lidar(nav, &scan));
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static void test_mask_size(void) {
  intentnav_navigator* nav = create_with_poses();
  intentnav_detection d;
  uint8_t mask[16];
  printf("detections: mask_size\n");
  if (nav == NULL) return;
  g_nav = nav;
  memset(mask, 1, sizeof mask);
  memset(&d, 0, sizeof d);
  d.struct_size = (uint32_t)sizeof d;
  d.label = "chair";
  d.confidence = 0.9;
  d.x0 = 0;
  d.y0 = 0;
  d.x1 = 8;
  d.y1 = 8; /* 64 mask bytes claimed, 16 handed over */
  d.mask = mask;
  d.mask_size = sizeof mask;
  EXPECT_ERROR_MSG(nav, intentnav_navigator_push_detections(nav, 0.5, &d, 1),
                   INTENTNAV_ERROR_BUFFER_TOO_SMALL, "mask_size");
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

/* ------------------------------------------------------------------ configuration files */

static void test_config_paths(void) {
  char fifo[128], big[128];
  intentnav_navigator* nav = NULL;
  FILE* f;
  printf("configuration paths that are not small regular files\n");
  /* /dev/zero was read until memory ran out. */
  EXPECT_THREAD_ERROR_MSG(
      intentnav_navigator_create_from_file("/dev/zero", INTENTNAV_API_VERSION, &nav),
      INTENTNAV_ERROR_CONFIG_FILE_REJECTED, "not a regular file");
  CHECK(nav == NULL);
  /* A FIFO without a writer: refused at once, never blocks. */
  snprintf(fifo, sizeof fifo, "/tmp/intentnav_hostile_%ld.fifo", (long)getpid());
  remove(fifo);
  CHECK(mkfifo(fifo, 0600) == 0);
  EXPECT_THREAD_ERROR_MSG(intentnav_navigator_create_from_file(fifo, INTENTNAV_API_VERSION, &nav),
                          INTENTNAV_ERROR_CONFIG_FILE_REJECTED, "not a regular file");
  remove(fifo);
  /* A (sparse) 2 MiB file: over the 1 MiB limit, refused before reading. */
  snprintf(big, sizeof big, "/tmp/intentnav_hostile_%ld_big.yaml", (long)getpid());
  f = fopen(big, "wb");
  CHECK(f != NULL);
  if (f != NULL) {
    CHECK(ftruncate(fileno(f), (off_t)2 << 20) == 0);
    fclose(f);
  }
  EXPECT_THREAD_ERROR_MSG(intentnav_navigator_create_from_file(big, INTENTNAV_API_VERSION, &nav),
                          INTENTNAV_ERROR_CONFIG_FILE_REJECTED, "1048576");
  CHECK(nav == NULL);
  remove(big);
  /* Base configuration files are read the same way. */
  {
    intentnav_base* base = NULL;
    EXPECT_THREAD_ERROR(intentnav_base_create_from_file("/dev/zero", INTENTNAV_API_VERSION, &base),
                        INTENTNAV_ERROR_CONFIG_FILE_REJECTED);
    CHECK(base == NULL);
  }
}

/* ------------------------------------------------------------------ stamps ------------ */

static void test_time_jump(void) {
  intentnav_navigator* nav = create_with_poses();
  intentnav_pose p;
  intentnav_update_result r;
  intentnav_depth_frame f;
  printf("far-future stamps and pose gaps\n");
  if (nav == NULL) return;
  g_nav = nav;
  /* One pose from the far future is refused, and real poses keep flowing. */
  p = make_pose(1e12, 0.0, 0.0, 0.0);
  EXPECT_ERROR_MSG(nav, intentnav_navigator_push_pose(nav, &p), INTENTNAV_ERROR_TIME_JUMP,
                   "max_time_jump");
  p = make_pose(1.1, 0.1, 0.0, 0.0);
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
  f = make_depth(1.1);
  CHECK_OK(nav, intentnav_navigator_push_depth(nav, &f));

  /* The same for update's now. */
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, "chair"));
  memset(&r, 0, sizeof r);
  r.struct_size = (uint32_t)sizeof r;
  CHECK_OK(nav, intentnav_navigator_update(nav, 1.1, &r));
  EXPECT_ERROR(nav, intentnav_navigator_update(nav, 1e12, &r), INTENTNAV_ERROR_TIME_JUMP);
  CHECK_OK(nav, intentnav_navigator_update(nav, 1.2, &r));

  /* A gap of 29 s in the poses: a frame in the middle has no pose near it. */
  p = make_pose(30.0, 0.2, 0.0, 0.0);
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
  f = make_depth(15.0);
  EXPECT_REFUSED(nav, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_POSE_UNAVAILABLE,
                 "max_interpolation_gap");
  {
    intentnav_lidar_scan s = make_scan(15.0);
    EXPECT_REFUSED(nav, intentnav_navigator_push_lidar(nav, &s), INTENTNAV_ERROR_POSE_UNAVAILABLE,
                   "max_interpolation_gap");
  }
  /* A frame next to a pose is fine. */
  f = make_depth(29.9);
  CHECK_OK(nav, intentnav_navigator_push_depth(nav, &f));
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

/* Occupied cells of the global window west of `x_min` (world x), and in total. */
static void count_occupied(const intentnav_navigator* nav, double x_min, long* west, long* all) {
  intentnav_window_info info;
  uint8_t* layer;
  size_t n;
  int32_t row, col;
  *west = *all = -1;
  memset(&info, 0, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  if (intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_GLOBAL, &info) != INTENTNAV_OK) return;
  n = (size_t)info.width * (size_t)info.height;
  layer = (uint8_t*)malloc(n);
  if (layer == NULL) return;
  if (intentnav_navigator_read_layer(nav, INTENTNAV_WINDOW_GLOBAL, INTENTNAV_LAYER_OCCUPANCY, layer,
                                     n, 0) == INTENTNAV_OK) {
    *west = *all = 0;
    for (row = 0; row < info.height; ++row) {
      for (col = 0; col < info.width; ++col) {
        const double x = info.origin_x + (col + 0.5) * info.resolution;
        if (layer[(size_t)row * info.width + col] == 0) continue;
        ++*all;
        if (x < x_min) ++*west;
      }
    }
  }
  free(layer);
}

static void test_stale_pose_phantoms(void) {
  /* The robot drives along +x towards a wall at x = 3 m (its depth image: z-depth 3 - x
     everywhere). One pose stamped 1e12 arrives on the way. 0.4 accepted it, refused every
     later pose and integrated the frames at the stale pose, drawing the approaching wall as
     obstacles on open floor. Ground truth: every occupied cell lies at the wall. */
  intentnav_navigator* nav = create_yaml(NULL);
  static float wall[W * H];
  long west = 0, all = 0;
  int k, i;
  printf("no phantom obstacles after a far-future pose\n");
  if (nav == NULL) return;
  g_nav = nav;
  for (k = 0; k < 25; ++k) {
    const double t = 0.1 * k, x = 0.1 * k;
    intentnav_pose p = make_pose(t, x, 0.0, 0.0);
    intentnav_depth_frame f = make_float_depth(t, wall, W, H, FX, 0.5 * (W - 1), 0.5 * (H - 1));
    CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
    if (k == 4) {
      intentnav_pose future = make_pose(1e12, x, 0.0, 0.0);
      CHECK_STATUS(nav, intentnav_navigator_push_pose(nav, &future), INTENTNAV_ERROR_TIME_JUMP);
    }
    for (i = 0; i < W * H; ++i) wall[i] = (float)(3.0 - x);
    f.data_size = sizeof wall;
    CHECK_OK(nav, intentnav_navigator_push_depth(nav, &f));
  }
  count_occupied(nav, 2.85, &west, &all);
  if (g_verbose) printf("    occupied cells: %ld, west of x = 2.85 m: %ld\n", all, west);
  CHECK(all > 0);   /* the wall was mapped */
  CHECK(west == 0); /* and nothing on the floor before it */
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

/* ------------------------------------------------------------------ intrinsics -------- */

static void test_intrinsics(void) {
  intentnav_navigator* nav = create_with_poses();
  intentnav_depth_frame f;
  intentnav_rgb_frame rgb;
  printf("implausible intrinsics\n");
  if (nav == NULL) return;
  g_nav = nav;
  f = make_depth(0.5);
  f.fx = f.fy = 1e300; /* a field of view of 0 degrees */
  EXPECT_REFUSED(nav, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_INVALID_ARGUMENT,
                 "field of view");
  f = make_depth(0.5);
  f.fy = 10.0 * f.fx;
  EXPECT_REFUSED(nav, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_INVALID_ARGUMENT,
                 "fy / fx");
  f = make_depth(0.5);
  f.cx = 1e9;
  EXPECT_REFUSED(nav, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_INVALID_ARGUMENT,
                 "principal point");
  f = make_depth(0.5);
  f.fx = f.fy = 0.01; /* 179.9 degrees */
  EXPECT_REFUSED(nav, intentnav_navigator_push_depth(nav, &f), INTENTNAV_ERROR_INVALID_ARGUMENT,
                 "field of view");
  rgb = make_rgb(0.5);
  rgb.fx = rgb.fy = 1e300;
  rgb.cx = 0.5 * (W - 1);
  rgb.cy = 0.5 * (H - 1);
  EXPECT_ERROR_MSG(nav, intentnav_navigator_push_rgb(nav, &rgb), INTENTNAV_ERROR_INVALID_ARGUMENT,
                   "field of view");
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

/* ------------------------------------------------------------------ echoes ------------ */

static int printable_ascii(const char* s) {
  for (; *s; ++s) {
    if ((unsigned char)*s < 0x20 || (unsigned char)*s > 0x7e) return 0;
  }
  return 1;
}

static void test_echoes(void) {
  char path[128];
  intentnav_navigator* nav = NULL;
  FILE* f;
  char* long_goal;
  const char* message;
  printf("echoes of file contents and long input\n");
  /* A shadow-like file: the message must not quote its first line. */
  snprintf(path, sizeof path, "/tmp/intentnav_hostile_%ld_shadow", (long)getpid());
  f = fopen(path, "wb");
  CHECK(f != NULL);
  if (f != NULL) {
    fputs("root:$6$SALTSALT$SECRETHASHSECRETHASH:19000:0:99999:7:::\n", f);
    fputs("daemon: *:19000:0:99999:7:::\n", f);
    fclose(f);
  }
  CHECK(intentnav_navigator_create_from_file(path, INTENTNAV_API_VERSION, &nav) != INTENTNAV_OK);
  message = intentnav_last_error(NULL);
  CHECK(strstr(message, "SECRETHASH") == NULL && strstr(message, "SALTSALT") == NULL);
  CHECK(strstr(message, "19000") == NULL);
  if (g_verbose) printf("    shadow-like file -> \"%s\"\n", message);
  remove(path);

  nav = create_yaml(NULL);
  if (nav == NULL) return;
  g_nav = nav;
  /* A 1 MB goal is quoted as at most 64 bytes. */
  long_goal = (char*)malloc(1u << 20);
  CHECK(long_goal != NULL);
  if (long_goal != NULL) {
    memset(long_goal, 'x', (1u << 20) - 1);
    long_goal[(1u << 20) - 1] = '\0';
    EXPECT_ERROR_MSG(nav, intentnav_navigator_set_goal(nav, long_goal),
                     INTENTNAV_ERROR_UNKNOWN_CATEGORY, "...");
    CHECK(strlen(intentnav_last_error(nav)) < 200);
    free(long_goal);
  }
  /* Control bytes are escaped: a terminal escape in a goal reaches no log raw. */
  EXPECT_ERROR_MSG(nav, intentnav_navigator_set_goal(nav, "chair\033[2J\n"),
                   INTENTNAV_ERROR_UNKNOWN_CATEGORY, "\\x1b");
  CHECK(printable_ascii(intentnav_last_error(nav)));
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

/* ------------------------------------------------------------------ strict YAML ------- */

#define EXPECT_YAML_ERROR(yaml, want, needle)                                               \
  do {                                                                                      \
    intentnav_navigator* n_ = NULL;                                                         \
    EXPECT_THREAD_ERROR_MSG(intentnav_navigator_create((yaml), INTENTNAV_API_VERSION, &n_), \
                            (want), (needle));                                              \
    CHECK(n_ == NULL);                                                                      \
    intentnav_navigator_destroy(n_);                                                        \
  } while (0)

static void test_strict_yaml(void) {
  printf("strict YAML\n");
  EXPECT_YAML_ERROR("map:\n  resolution: 0.1\n  resolution: 0.2\n",
                    INTENTNAV_ERROR_CONFIG_INVALID_VALUE, "map.resolution");
  EXPECT_YAML_ERROR("map: {resolution: 0.1}\nmap: {resolution: 0.2}\n",
                    INTENTNAV_ERROR_CONFIG_INVALID_VALUE, "duplicate");
  EXPECT_YAML_ERROR("map: {resolution: 0.1}\n---\nmap: {resolution: 0.2}\n",
                    INTENTNAV_ERROR_CONFIG_PARSE, "documents");
  EXPECT_YAML_ERROR("target:\n  category_max_shift: {zebra: 1}\n",
                    INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY, "zebra");
  EXPECT_YAML_ERROR("target:\n  aliases: {zebra: [horse]}\n", INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY,
                    "zebra");
  EXPECT_YAML_ERROR("frontier:\n  max_count: '8'\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                    "frontier.max_count");
  EXPECT_YAML_ERROR("map:\n  resolution: \"0.1\"\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                    "map.resolution");
  EXPECT_YAML_ERROR("depth:\n  near_field: yes\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                    "depth.near_field");
  EXPECT_YAML_ERROR("depth:\n  near_field: True\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                    "depth.near_field");
  EXPECT_YAML_ERROR("depth:\n  near_field: 1\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                    "depth.near_field");
  EXPECT_YAML_ERROR("selection:\n  seed: -1\n", INTENTNAV_ERROR_CONFIG_INVALID_VALUE,
                    "selection.seed");
  /* The strict forms are accepted. */
  {
    intentnav_navigator* nav = create_yaml(
        "depth:\n  near_field: false\nfrontier:\n  max_count: 8\n"
        "target:\n  category_max_shift: {chair: 1.0}\n");
    CHECK(nav != NULL);
    intentnav_navigator_destroy(nav);
  }
}

/* ------------------------------------------------------------------ contracts --------- */

static void test_contracts(void) {
  intentnav_navigator* nav = create_yaml(NULL);
  intentnav_detection d;
  char before[1024];
  printf("documented contracts\n");
  if (nav == NULL) return;
  g_nav = nav;
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, "chair"));
  /* No depth nearby and no LiDAR map: NOT_READY, as documented (was POSE_UNAVAILABLE). */
  memset(&d, 0, sizeof d);
  d.struct_size = (uint32_t)sizeof d;
  d.label = "chair";
  d.confidence = 0.9;
  d.x1 = d.y1 = 4;
  EXPECT_ERROR_MSG(nav, intentnav_navigator_push_detections(nav, 3.0, &d, 1),
                   INTENTNAV_ERROR_NOT_READY, "depth");
  /* A successful call keeps the last error (documented in intentnav.h). */
  copy_text(before, sizeof before, intentnav_last_error(nav));
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, "bed"));
  CHECK(strcmp(before, intentnav_last_error(nav)) == 0);
  {
    intentnav_pose p = make_pose(0.0, 0.0, 0.0, 0.0);
    CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
  }
  /* The BEV file is PNG only: another extension is refused, nothing is written. */
  {
    char jpg[128];
    snprintf(jpg, sizeof jpg, "/tmp/intentnav_hostile_%ld_bev.jpg", (long)getpid());
    remove(jpg);
    EXPECT_ERROR_MSG(nav, intentnav_navigator_save_bev_png(nav, 0, jpg),
                     INTENTNAV_ERROR_INVALID_ARGUMENT, ".png");
    CHECK(access(jpg, F_OK) != 0);
  }
  /* A long unwritable path is echoed cut to 64 bytes. */
  {
    char path[600];
    memset(path, 'd', sizeof path);
    memcpy(path, "/nonexistent/", 13);
    memcpy(path + sizeof path - 5, ".png", 5);
    EXPECT_ERROR_MSG(nav, intentnav_navigator_save_bev_png(nav, 0, path), INTENTNAV_ERROR_IO,
                     "...");
    CHECK(strlen(intentnav_last_error(nav)) < 200);
  }
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static intentnav_status nan_selector(const intentnav_selector_request* request,
                                     double* probabilities, void* user_data) {
  (void)user_data;
  probabilities[0] = NAN;
  return request->candidate_count > 0 ? INTENTNAV_OK : INTENTNAV_ERROR_INTERNAL;
}

static void test_plugin_name_echo(void) {
  /* A 1000-byte plug-in name with a terminal escape reaches the message cut and escaped. */
  static char name[1001];
  intentnav_navigator* nav = create_yaml("selection:\n  sweep_angle: 0\n");
  intentnav_selector_plugin plugin;
  intentnav_update_result r;
  intentnav_pose p = make_pose(0.0, 0.0, 0.0, 0.0);
  intentnav_depth_frame f = make_depth(0.0);
  const char* message;
  size_t k;
  printf("plug-in names in messages\n");
  if (nav == NULL) return;
  g_nav = nav;
  memset(name, 'n', 1000);
  name[0] = '\033';
  memset(&plugin, 0, sizeof plugin);
  plugin.struct_size = (uint32_t)sizeof plugin;
  plugin.name = name;
  plugin.select = nan_selector;
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
  CHECK_OK(nav, intentnav_navigator_push_depth(nav, &f));
  CHECK_OK(nav, intentnav_navigator_set_selector(nav, &plugin));
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, "chair"));
  memset(&r, 0, sizeof r);
  r.struct_size = (uint32_t)sizeof r;
  CHECK_OK(nav, intentnav_navigator_update(nav, 0.0, &r));
  CHECK(r.candidate_count > 0);
  CHECK_OK(nav, intentnav_navigator_wait_for_decision(nav, 30.0));
  CHECK_STATUS(nav, intentnav_navigator_update(nav, 0.25, &r), INTENTNAV_ERROR_SELECTOR_FAILED);
  message = intentnav_last_error(nav);
  CHECK(strlen(message) < 300 && strstr(message, "\\x1bnnn") != NULL);
  for (k = 0; message[k] != '\0'; ++k) CHECK((unsigned char)message[k] >= 0x20);
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

typedef struct sweep_log {
  int timeouts;
} sweep_log;

static void count_sweep_timeouts(int32_t level, const char* message, void* user_data) {
  sweep_log* log = (sweep_log*)user_data;
  if (level == INTENTNAV_LOG_WARN && strstr(message, "sweep timed out") != NULL) ++log->timeouts;
}

static void test_sweep_timeout(void) {
  /* A robot that never turns: the sweep ends after selection.sweep_timeout s, logged. */
  intentnav_navigator* nav = create_yaml("selection:\n  sweep_timeout: 5\n");
  intentnav_update_result r;
  sweep_log log = {0};
  int k, sweeping_at_4 = 0, sweeping_at_6 = 1;
  printf("panoramic sweep timeout\n");
  if (nav == NULL) return;
  g_nav = nav;
  CHECK_OK(NULL, intentnav_set_log_callback(count_sweep_timeouts, &log, INTENTNAV_LOG_WARN));
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, "chair"));
  for (k = 0; k <= 12; ++k) {
    const double t = 0.5 * k;
    intentnav_pose p = make_pose(t, 0.0, 0.0, 0.0);
    CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
    memset(&r, 0, sizeof r);
    r.struct_size = (uint32_t)sizeof r;
    CHECK_OK(nav, intentnav_navigator_update(nav, t, &r));
    if (t == 4.0) sweeping_at_4 = r.state == INTENTNAV_STATE_SWEEPING;
    if (t == 6.0) sweeping_at_6 = r.state == INTENTNAV_STATE_SWEEPING;
  }
  CHECK(sweeping_at_4);
  CHECK(!sweeping_at_6);
  CHECK(log.timeouts == 1);
  CHECK_OK(NULL, intentnav_set_log_callback(NULL, NULL, INTENTNAV_LOG_WARN));
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

int main(void) {
  const char* verbose = getenv("CAPI_TEST_VERBOSE");
  int i;
  g_verbose = verbose != NULL && verbose[0] != '\0' && verbose[0] != '0';
  for (i = 0; i < W * H; ++i) g_depth[i] = 2.0f;
  memset(g_rgb, 128, sizeof g_rgb);
  for (i = 0; i < 16; ++i) {
    g_points[3 * i + 0] = 2.0f;
    g_points[3 * i + 1] = -0.4f + 0.05f * (float)i;
    g_points[3 * i + 2] = 0.5f;
  }
  intentnav_set_log_callback(NULL, NULL, INTENTNAV_LOG_WARN);

  test_depth_extent();
  test_rgb_and_lidar_extent();
  test_mask_size();
  test_config_paths();
  test_time_jump();
  test_stale_pose_phantoms();
  test_intrinsics();
  test_echoes();
  test_strict_yaml();
  test_contracts();
  test_sweep_timeout();
  test_plugin_name_echo();

  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
