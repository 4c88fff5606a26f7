/*
 * C API test of the decision loop, in C99: it sees only intentnav.h and links only
 * libintentnav.so (the map and frontier entry points are covered by test_capi.c).
 *
 * A box room with three doorways, seen by an analytic depth camera while the robot turns
 * in place: the panoramic sweep, the first decision, the candidates, BEV, prompt and memory
 * images of a decision, C selector plug-ins (honoured, failing, slow), waypoint events, path
 * planning, latency statistics and the waypoint follower; every documented bad-input path
 * with the exact status expected, and that state is unchanged after each error.
 *
 * Set CAPI_TEST_VERBOSE=1 to print the message of every expected error.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h> /* NAN, INFINITY and isfinite() only: nothing here needs libm */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "intentnav/intentnav.h"

#ifdef __cplusplus
#error "test_capi_loop.c is a C99 test of the C API: compile it as C"
#endif
#if !defined(__STDC_VERSION__) || __STDC_VERSION__ < 199901L
#error "test_capi_loop.c needs C99"
#endif

#include "capi_check.h"

/* ------------------------------------------------------------------ math without libm -- */

#define PI 3.14159265358979323846

/* sin and cos by Taylor series, exact to double precision for |x| <= 2 pi. */
static void sin_cos(double x, double* s_out, double* c_out) {
  double s = 0.0, c = 0.0, term_s = x, term_c = 1.0;
  int k;
  for (k = 0; k < 40; ++k) {
    s += term_s;
    c += term_c;
    term_s *= -x * x / ((2.0 * k + 2.0) * (2.0 * k + 3.0));
    term_c *= -x * x / ((2.0 * k + 1.0) * (2.0 * k + 2.0));
  }
  *s_out = s;
  *c_out = c;
}

static double tan_degrees(double degrees) {
  double s, c;
  sin_cos(degrees * PI / 180.0, &s, &c);
  return s / c;
}

static double sq(double v) { return v * v; }

/* ------------------------------------------------------------------ scene ------------- */

/* A 5.5 x 5.5 m room around the origin (x -3 .. 2.5, y -2.5 .. 3), walls of unbounded
 * height on a floor at z = 0, with 1.2 m doorways in the east, north and west walls. The
 * robot stands at the origin; the default camera is 0.88 m up, 640 x 480, hfov 79 deg, and
 * sees the floor out to 4.9 m: through each doorway, a strip of floor whose far edge is a
 * frontier. The whole room is within range, so frontiers are only beyond the doorways. */
#define IMG_W 640
#define IMG_H 480
#define CAM_HEIGHT 0.88
#define IMG_CX 319.5
#define IMG_CY 239.5
#define ROOM_X0 (-3.0)
#define ROOM_X1 2.5
#define ROOM_Y0 (-2.5)
#define ROOM_Y1 3.0
#define SCENE_MARGIN 2.6 /* doorway strips reach at most this far outside the room */

typedef struct wall_segment {
  double x0, y0, x1, y1;
} wall_segment;

static const wall_segment g_walls[] = {
    {ROOM_X1, ROOM_Y0, ROOM_X1, -0.6},    {ROOM_X1, 0.6, ROOM_X1, ROOM_Y1}, /* east, door */
    {ROOM_X0, ROOM_Y1, -0.6, ROOM_Y1},    {0.6, ROOM_Y1, ROOM_X1, ROOM_Y1}, /* north, door */
    {ROOM_X0, ROOM_Y0, ROOM_X0, 0.4},     {ROOM_X0, 1.6, ROOM_X0, ROOM_Y1}, /* west, door */
    {ROOM_X0, ROOM_Y0, ROOM_X1, ROOM_Y0},                                   /* south */
};
#define N_WALLS ((int)(sizeof g_walls / sizeof g_walls[0]))

static double g_fx; /* 320 / tan(39.5 deg); fy = fx */
static float g_depth[IMG_H * IMG_W];
static uint8_t g_rgb[IMG_H * IMG_W * 3];
#define RGB_R 200
#define RGB_G 100
#define RGB_B 50

/* Ray parameter t > 0 at which (px, py) + t (dx, dy) meets the segment, or -1. */
static double hit_segment(double px, double py, double dx, double dy, const wall_segment* w) {
  const double ex = w->x1 - w->x0, ey = w->y1 - w->y0;
  const double denom = dx * ey - dy * ex;
  double wx, wy, t, s;
  if (denom > -1e-12 && denom < 1e-12) return -1.0;
  wx = w->x0 - px;
  wy = w->y0 - py;
  t = (wx * ey - wy * ex) / denom;
  s = (wx * dy - wy * dx) / denom;
  if (t <= 1e-9 || s < 0.0 || s > 1.0) return -1.0;
  return t;
}

/* z-depth image of the robot at the origin with body yaw `yaw` (0 where nothing is hit). */
static void render_depth(double yaw) {
  double sy, cy;
  int u, v, k;
  sin_cos(yaw, &sy, &cy);
  for (v = 0; v < IMG_H; ++v) {
    const double yn = (v - IMG_CY) / g_fx;
    for (u = 0; u < IMG_W; ++u) {
      const double xn = (u - IMG_CX) / g_fx;
      /* Optical ray (xn, yn, 1) in the world: forward (cos, sin), right (sin, -cos), down -z.
       * Its forward component is 1, so the ray parameter is the z-depth. */
      const double dx = cy + xn * sy, dy = sy - xn * cy;
      double best = yn > 0.0 ? CAM_HEIGHT / yn : -1.0;
      for (k = 0; k < N_WALLS; ++k) {
        const double t = hit_segment(0.0, 0.0, dx, dy, &g_walls[k]);
        if (t > 0.0 && (best < 0.0 || t < best)) best = t;
      }
      g_depth[v * IMG_W + u] = best > 0.0 ? (float)best : 0.0f;
    }
  }
}

static void build_rgb(void) {
  int i;
  for (i = 0; i < IMG_W * IMG_H; ++i) {
    g_rgb[3 * i + 0] = RGB_R;
    g_rgb[3 * i + 1] = RGB_G;
    g_rgb[3 * i + 2] = RGB_B;
  }
}

static intentnav_pose make_pose_yaw(double stamp, double x, double y, double yaw) {
  intentnav_pose p;
  double s, c;
  memset(&p, 0, sizeof p);
  p.struct_size = (uint32_t)sizeof p;
  p.stamp = stamp;
  p.position[0] = x;
  p.position[1] = y;
  sin_cos(0.5 * yaw, &s, &c);
  p.orientation[0] = c;
  p.orientation[3] = s;
  return p;
}

static intentnav_depth_frame make_depth_frame(double stamp) {
  intentnav_depth_frame f;
  memset(&f, 0, sizeof f);
  f.struct_size = (uint32_t)sizeof f;
  f.stamp = stamp;
  f.data = g_depth;
  f.width = IMG_W;
  f.height = IMG_H;
  f.encoding = INTENTNAV_DEPTH_FLOAT32_M;
  f.fx = g_fx;
  f.fy = g_fx;
  f.cx = IMG_CX;
  f.cy = IMG_CY;
  f.camera_orientation[0] = 1.0;
  return f;
}

static intentnav_rgb_frame make_rgb_frame(double stamp) {
  intentnav_rgb_frame f;
  memset(&f, 0, sizeof f);
  f.struct_size = (uint32_t)sizeof f;
  f.stamp = stamp;
  f.data = g_rgb;
  f.width = IMG_W;
  f.height = IMG_H;
  f.encoding = INTENTNAV_PIXEL_RGB8;
  return f;
}

static intentnav_detection make_detection(const char* label, double confidence) {
  intentnav_detection d;
  memset(&d, 0, sizeof d);
  d.struct_size = (uint32_t)sizeof d;
  d.label = label;
  d.confidence = confidence;
  d.x0 = 300;
  d.y0 = 200;
  d.x1 = 340;
  d.y1 = 260;
  return d;
}

static intentnav_update_result blank_result(void) {
  intentnav_update_result r;
  memset(&r, 0x5a, sizeof r);
  r.struct_size = (uint32_t)sizeof r;
  return r;
}

static intentnav_candidate blank_candidate(void) {
  intentnav_candidate c;
  memset(&c, 0x5a, sizeof c);
  c.struct_size = (uint32_t)sizeof c;
  return c;
}

static intentnav_navigator* create_default(void) {
  intentnav_navigator* nav = NULL;
  const intentnav_status s = intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, &nav);
  report(s == INTENTNAV_OK && nav != NULL, NULL, __FILE__, __LINE__,
         "intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, &nav)");
  return nav;
}

/* Pushes pose, depth and RGB of the robot at the origin facing `yaw` at time `t`. */
static void observe(intentnav_navigator* nav, double t, double yaw) {
  intentnav_pose p = make_pose_yaw(t, 0.0, 0.0, yaw);
  intentnav_depth_frame d = make_depth_frame(t);
  intentnav_rgb_frame c = make_rgb_frame(t);
  render_depth(yaw);
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
  CHECK_OK(nav, intentnav_navigator_push_depth(nav, &d));
  CHECK_OK(nav, intentnav_navigator_push_rgb(nav, &c));
}

#define SWEEP_STEPS 12 /* 30 degree turns: a full turn completes the sweep */

/* The episode start: observe at yaw 0, goal "chair", then the 12-step sweep. The last
 * update requests the first decision (DECIDING). Time ends at SWEEP_STEPS. */
static void run_sweep(intentnav_navigator* nav) {
  intentnav_update_result r;
  int k;
  observe(nav, 0.0, 0.0);
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, "chair"));
  r = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, 0.0, &r));
  CHECK(r.state == INTENTNAV_STATE_SWEEPING);
  CHECK(r.has_waypoint == 0 && r.decision == 0 && r.new_decision == 0);
  for (k = 1; k <= SWEEP_STEPS; ++k) {
    observe(nav, (double)k, k * PI / 6.0);
    r = blank_result();
    CHECK_OK(nav, intentnav_navigator_update(nav, (double)k, &r));
    if (k < SWEEP_STEPS) {
      CHECK(r.state == INTENTNAV_STATE_SWEEPING);
      CHECK(r.has_waypoint == 0 && r.trigger == INTENTNAV_TRIGGER_NONE);
    }
  }
  CHECK(r.state == INTENTNAV_STATE_DECIDING);
  CHECK(r.trigger == INTENTNAV_TRIGGER_FIRST);
  CHECK(r.has_waypoint == 0 && r.new_decision == 0 && r.decision == 0);
  CHECK(r.candidate_count >= 2);
}

/* Runs one requested decision to completion: update (queues), wait, update (applies). */
static intentnav_status decide(intentnav_navigator* nav, double t, intentnav_update_result* r) {
  intentnav_update_result q = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, t, &q));
  CHECK(q.trigger == INTENTNAV_TRIGGER_REQUESTED);
  CHECK_OK(nav, intentnav_navigator_wait_for_decision(nav, 30.0));
  *r = blank_result();
  return intentnav_navigator_update(nav, t + 0.25, r);
}

static int inside_scene(double x, double y) {
  return x > ROOM_X0 - SCENE_MARGIN && x < ROOM_X1 + SCENE_MARGIN && y > ROOM_Y0 - SCENE_MARGIN &&
         y < ROOM_Y1 + SCENE_MARGIN;
}

/* ------------------------------------------------------------------ callbacks --------- */

typedef struct event_log {
  int count;
  intentnav_waypoint_event last;
} event_log;

static void on_waypoint(const intentnav_waypoint_event* e, void* user_data) {
  event_log* log = (event_log*)user_data;
  ++log->count;
  log->last = *e;
}

typedef enum plugin_mode {
  PICK_LAST = 0,
  RETURN_NAN,
  RETURN_ERROR,
  RETURN_NEGATIVE,
  RETURN_HALF,
  SLOW_LAST
} plugin_mode;

typedef struct plugin_state {
  plugin_mode mode;
  int calls;
  size_t candidate_count;
  intentnav_candidate last_candidate;
  int ids_ok;
  int prompt_ok;
  int bev_ok;
  int goal_ok;
  int images_ok;
  int agent_ok;
} plugin_state;

static intentnav_status plugin_select(const intentnav_selector_request* request,
                                      double* probabilities, void* user_data) {
  plugin_state* st = (plugin_state*)user_data;
  size_t k, n = request->candidate_count, followed = 0;
  ++st->calls;
  st->candidate_count = n;
  st->ids_ok = n >= 1 && request->candidate_stride >= sizeof(intentnav_candidate);
  for (k = 0; k < n; ++k) {
    const intentnav_candidate* c = (const intentnav_candidate*)((const char*)request->candidates +
                                                                k * request->candidate_stride);
    if (c->id != (int32_t)k || c->type != INTENTNAV_CANDIDATE_FRONTIER || probabilities[k] != 0.0)
      st->ids_ok = 0;
    if (c->followed != 0 && c->followed != 1) st->ids_ok = 0;
    followed += (size_t)c->followed;
    /* Never farther from the trajectory than from the agent, which is on it (0.1 m spacing of
       stored points); NaN (no trajectory) fails too. Squared, so no libm. */
    {
      const double dx = c->x - request->agent_x, dy = c->y - request->agent_y;
      const double over = c->trajectory_distance - 0.15;
      if (!(c->trajectory_distance >= 0.0) || (over > 0.0 && over * over > dx * dx + dy * dy))
        st->ids_ok = 0;
    }
    if (k + 1 == n) st->last_candidate = *c;
  }
  /* At most one frontier continues the followed waypoint's intent. */
  if (followed > 1) st->ids_ok = 0;
  st->prompt_ok = request->prompt != NULL && strstr(request->prompt, "<id_0>") != NULL &&
                  strlen(request->prompt) == request->prompt_length;
  st->bev_ok = request->bev.data != NULL && request->bev.width == 448 &&
               request->bev.height == 448 && request->bev.stride_bytes >= 448 * 3;
  st->goal_ok = request->goal != NULL && strcmp(request->goal, "chair") == 0;
  st->agent_ok =
      request->agent_x == 0.0 && request->agent_y == 0.0 && request->struct_size == sizeof *request;
  st->images_ok = request->images == NULL;
  switch (st->mode) {
    case RETURN_NAN:
      for (k = 0; k < n; ++k) probabilities[k] = NAN;
      return INTENTNAV_OK;
    case RETURN_ERROR:
      return INTENTNAV_ERROR_INVALID_ARGUMENT;
    case RETURN_NEGATIVE:
      probabilities[0] = -1.0;
      probabilities[n - 1] = 2.0;
      return n >= 2 ? INTENTNAV_OK : INTENTNAV_ERROR_INTERNAL;
    case RETURN_HALF:
      probabilities[n - 1] = 0.5;
      return INTENTNAV_OK;
    case SLOW_LAST: {
      /* Busy for 0.3 s of CPU time, so a zero-timeout wait sees it running. */
      const clock_t start = clock();
      while ((double)(clock() - start) / CLOCKS_PER_SEC < 0.3) {
      }
      probabilities[n - 1] = 1.0;
      return INTENTNAV_OK;
    }
    case PICK_LAST:
    default:
      probabilities[n - 1] = 1.0;
      return INTENTNAV_OK;
  }
}

/* A plug-in that asks for images and checks them. */
static intentnav_status image_plugin_select(const intentnav_selector_request* request,
                                            double* probabilities, void* user_data) {
  plugin_state* st = (plugin_state*)user_data;
  size_t k;
  ++st->calls;
  st->images_ok = request->images != NULL;
  for (k = 0; st->images_ok && k < request->candidate_count; ++k) {
    const intentnav_image_view* im = &request->images[k];
    if (im->data == NULL || im->width <= 0 || im->height <= 0 ||
        im->stride_bytes < (size_t)im->width * 3) {
      st->images_ok = 0;
    }
  }
  probabilities[0] = 1.0;
  return INTENTNAV_OK;
}

static intentnav_selector_plugin make_plugin(const char* name, plugin_state* st) {
  intentnav_selector_plugin p;
  memset(&p, 0, sizeof p);
  p.struct_size = (uint32_t)sizeof p;
  p.name = name;
  p.select = plugin_select;
  p.user_data = st;
  return p;
}

/* ------------------------------------------------------------------ tests ------------- */

static void test_version_and_status(void) {
  printf("version and new status codes\n");
  /* The decision loop is part of the API since 0.2. */
  CHECK(INTENTNAV_VERSION_MAJOR == 0 && INTENTNAV_VERSION_MINOR >= 2);
  CHECK(intentnav_version() == INTENTNAV_VERSION_NUMBER);
  CHECK(INTENTNAV_ERROR_UNKNOWN_CATEGORY == 19 && INTENTNAV_ERROR_TIMEOUT == 20 &&
        INTENTNAV_ERROR_SELECTOR_FAILED == 21);
  CHECK(strcmp(intentnav_status_name(INTENTNAV_ERROR_UNKNOWN_CATEGORY), "UNKNOWN_CATEGORY") == 0);
  CHECK(strcmp(intentnav_status_name(INTENTNAV_ERROR_TIMEOUT), "TIMEOUT") == 0);
  CHECK(strcmp(intentnav_status_name(INTENTNAV_ERROR_SELECTOR_FAILED), "SELECTOR_FAILED") == 0);
  CHECK(strcmp(intentnav_status_name((intentnav_status)24), "UNKNOWN_STATUS") == 0);
  /* Pinned enum values (equal to the C++ ones). */
  CHECK(INTENTNAV_STATE_IDLE == 0 && INTENTNAV_STATE_SWEEPING == 1 &&
        INTENTNAV_STATE_DECIDING == 2 && INTENTNAV_STATE_NAVIGATING == 3 &&
        INTENTNAV_STATE_STOP == 4 && INTENTNAV_STATE_EXHAUSTED == 5);
  CHECK(INTENTNAV_TRIGGER_NONE == 0 && INTENTNAV_TRIGGER_FIRST == 1 &&
        INTENTNAV_TRIGGER_REACHED_WAYPOINT == 2 && INTENTNAV_TRIGGER_PERIODIC == 3 &&
        INTENTNAV_TRIGGER_NEW_TARGET == 4 && INTENTNAV_TRIGGER_REQUESTED == 5);
  CHECK(INTENTNAV_PIXEL_RGB8 == 0 && INTENTNAV_PIXEL_BGR8 == 1);
  CHECK(INTENTNAV_CANDIDATE_FRONTIER == 0 && INTENTNAV_CANDIDATE_TARGET == 1);
  CHECK(INTENTNAV_LATENCY_MAP_UPDATE == 0 && INTENTNAV_LATENCY_CYCLE == 4);
  CHECK(INTENTNAV_ACTION_STOP == 0 && INTENTNAV_ACTION_MOVE_FORWARD == 1 &&
        INTENTNAV_ACTION_TURN_LEFT == 2 && INTENTNAV_ACTION_TURN_RIGHT == 3);
  CHECK(INTENTNAV_EVENT_NEW_WAYPOINT == 0 && INTENTNAV_EVENT_EXHAUSTED == 4);
}

static void test_null_navigator(void) {
  intentnav_rgb_frame rgb = make_rgb_frame(0.0);
  intentnav_detection det = make_detection("tv", 0.9);
  intentnav_update_result r = blank_result();
  intentnav_candidate c = blank_candidate();
  intentnav_decision_info info;
  intentnav_latency lat;
  intentnav_selector_plugin plugin;
  plugin_state st;
  intentnav_follower* follower = (intentnav_follower*)(void*)&st;
  intentnav_follower_info finfo;
  uint8_t buffer[16];
  char text[16];
  double xy[8], vx = 7.0, vy = 7.0, wz = 7.0;
  size_t count = 777;
  int32_t w = 7, h = 7, action = 7, outcome = 7;
  printf("NULL navigator and follower\n");
  memset(&st, 0, sizeof st);
  plugin = make_plugin("p", &st);
  memset(&info, 0, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  memset(&lat, 0, sizeof lat);
  lat.struct_size = (uint32_t)sizeof lat;
  memset(&finfo, 0, sizeof finfo);
  finfo.struct_size = (uint32_t)sizeof finfo;

  EXPECT_THREAD_ERROR(intentnav_navigator_push_rgb(NULL, &rgb), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_push_detections(NULL, 0.0, &det, 1),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_set_goal(NULL, "chair"), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_reset(NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_update(NULL, 0.0, &r), INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(r.state == 0x5a5a5a5a);
  EXPECT_THREAD_ERROR(intentnav_navigator_wait_for_decision(NULL, 1.0),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_request_decision(NULL, 1), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_decision(NULL, &info), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_candidate_count(NULL, &count),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(count == 777);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_candidate(NULL, 0, &c),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(c.id == 0x5a5a5a5a);
  EXPECT_THREAD_ERROR(
      intentnav_navigator_get_candidate_image(NULL, 0, buffer, sizeof buffer, &w, &h),
      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(w == 7 && h == 7);
  EXPECT_THREAD_ERROR(intentnav_navigator_render_bev(NULL, 0, NULL, 0, &w, &h),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(w == 7 && h == 7);
  EXPECT_THREAD_ERROR(intentnav_navigator_save_bev_png(NULL, 0, "/tmp/x.png"),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_prompt(NULL, text, sizeof text, &count),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_set_selector(NULL, &plugin),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_set_selector(NULL, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_set_waypoint_callback(NULL, on_waypoint, NULL),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_plan_path(NULL, 1.0, 1.0, xy, 4, &count),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(count == 777);
  EXPECT_THREAD_ERROR(intentnav_navigator_get_latency(NULL, INTENTNAV_LATENCY_CYCLE, &lat),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_navigator_reset_latency(NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  {
    intentnav_selector_stats sel;
    memset(&sel, 0, sizeof sel);
    sel.struct_size = (uint32_t)sizeof sel;
    EXPECT_THREAD_ERROR(intentnav_navigator_get_selector_stats(NULL, &sel),
                        INTENTNAV_ERROR_NULL_ARGUMENT);
  }
  EXPECT_THREAD_ERROR(intentnav_follower_create(NULL, NULL, &follower),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(follower == (intentnav_follower*)(void*)&st); /* untouched: no handle to fail on */
  EXPECT_THREAD_ERROR(intentnav_follower_next_action(NULL, &r, 0.0, 0.0, 0.0, &action, &outcome),
                      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(action == 7 && outcome == 7);
  EXPECT_THREAD_ERROR(
      intentnav_follower_next_velocity(NULL, &r, 0.0, 0.0, 0.0, &vx, &vy, &wz, &outcome),
      INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(vx == 7.0 && vy == 7.0 && wz == 7.0);
  EXPECT_THREAD_ERROR(intentnav_follower_get_info(NULL, &finfo), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_follower_reset(NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_THREAD_ERROR(intentnav_follower_options_default(NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  intentnav_follower_destroy(NULL);
  CHECK(st.calls == 0);
}

/* Everything that needs a decision, before one exists; and the ingest paths. */
static void test_before_decision(void) {
  intentnav_navigator* nav = create_default();
  intentnav_update_result r;
  intentnav_candidate c;
  intentnav_decision_info info;
  intentnav_rgb_frame f;
  intentnav_detection dets[3];
  uint8_t* big;
  uint8_t mask[40 * 60];
  char text[64];
  size_t count = 777, i;
  int32_t w = 7, h = 7;
  double xy[8];
  printf("ingest, goal and getters before the first decision\n");
  if (nav == NULL) return;
  g_nav = nav;
  big = (uint8_t*)malloc(448 * 448 * 3);
  if (big == NULL) return;
  memset(&info, 0x5a, sizeof info);
  info.struct_size = (uint32_t)sizeof info;

  /* Before any pose: update without a goal is IDLE; queries need a pose. */
  r = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, 0.0, &r));
  CHECK(r.state == INTENTNAV_STATE_IDLE && r.has_waypoint == 0 && r.decision == 0 &&
        r.trigger == INTENTNAV_TRIGGER_NONE && r.candidate_count == 0);
  EXPECT_ERROR(nav, intentnav_navigator_render_bev(nav, 0, NULL, 0, &w, &h),
               INTENTNAV_ERROR_NOT_READY);
  CHECK(w == 7 && h == 7);
  EXPECT_ERROR(nav, intentnav_navigator_plan_path(nav, 1.0, 0.0, NULL, 0, &count),
               INTENTNAV_ERROR_NOT_READY);
  CHECK(count == 777);
  EXPECT_ERROR(nav, intentnav_navigator_request_decision(nav, 0), INTENTNAV_ERROR_NOT_READY);
  EXPECT_ERROR_MSG(nav, intentnav_navigator_set_goal(nav, "unicorn"),
                   INTENTNAV_ERROR_UNKNOWN_CATEGORY, "unicorn");
  EXPECT_ERROR(nav, intentnav_navigator_set_goal(nav, ""), INTENTNAV_ERROR_UNKNOWN_CATEGORY);
  EXPECT_ERROR(nav, intentnav_navigator_set_goal(nav, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  /* A goal without a pose: update is NOT_READY and leaves the result alone. */
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, "chair"));
  r = blank_result();
  EXPECT_ERROR(nav, intentnav_navigator_update(nav, 0.0, &r), INTENTNAV_ERROR_NOT_READY);
  CHECK(r.state == 0x5a5a5a5a);

  /* update argument checks. */
  EXPECT_ERROR(nav, intentnav_navigator_update(nav, 0.0, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  r = blank_result();
  r.struct_size = 0;
  EXPECT_ERROR(nav, intentnav_navigator_update(nav, 0.0, &r), INTENTNAV_ERROR_STRUCT_SIZE);
  r.struct_size = (uint32_t)offsetof(intentnav_update_result, candidate_count);
  EXPECT_ERROR(nav, intentnav_navigator_update(nav, 0.0, &r), INTENTNAV_ERROR_STRUCT_SIZE);
  r = blank_result();
  EXPECT_ERROR(nav, intentnav_navigator_update(nav, NAN, &r), INTENTNAV_ERROR_NON_FINITE);
  EXPECT_ERROR(nav, intentnav_navigator_update(nav, INFINITY, &r), INTENTNAV_ERROR_NON_FINITE);
  CHECK(r.state == 0x5a5a5a5a && r.decision == UINT64_C(0x5a5a5a5a5a5a5a5a));

  /* wait_for_decision: nothing in flight returns at once; bad timeouts are refused. */
  CHECK_OK(nav, intentnav_navigator_wait_for_decision(nav, 0.0));
  EXPECT_ERROR(nav, intentnav_navigator_wait_for_decision(nav, NAN), INTENTNAV_ERROR_NON_FINITE);
  EXPECT_ERROR(nav, intentnav_navigator_wait_for_decision(nav, INFINITY),
               INTENTNAV_ERROR_NON_FINITE);
  EXPECT_ERROR(nav, intentnav_navigator_wait_for_decision(nav, -1.0),
               INTENTNAV_ERROR_INVALID_ARGUMENT);

  /* push_rgb: every documented rejection, then valid RGB8 and BGR8 frames. */
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  f = make_rgb_frame(0.0);
  f.struct_size = 0;
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_STRUCT_SIZE);
  f.struct_size = (uint32_t)offsetof(intentnav_rgb_frame, cy);
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_STRUCT_SIZE);
  f = make_rgb_frame(0.0);
  f.data = NULL;
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_NULL_ARGUMENT);
  f = make_rgb_frame(0.0);
  f.encoding = 2;
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_UNSUPPORTED_ENCODING);
  f.encoding = -1;
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_UNSUPPORTED_ENCODING);
  f = make_rgb_frame(NAN);
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_NON_FINITE);
  f = make_rgb_frame(0.0);
  f.fx = NAN;
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_NON_FINITE);
  f.fx = -100.0;
  f.fy = 100.0;
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_INVALID_ARGUMENT);
  f = make_rgb_frame(0.0);
  f.width = 0;
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_SIZE_MISMATCH);
  f.width = 20000;
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_SIZE_MISMATCH);
  f = make_rgb_frame(0.0);
  f.stride_bytes = IMG_W * 3 - 1;
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_SIZE_MISMATCH);
  f = make_rgb_frame(0.0);
  f.panorama = 1; /* 640 x 480 is not 2:1 */
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_SIZE_MISMATCH);
  f = make_rgb_frame(0.0);
  f.encoding = INTENTNAV_PIXEL_BGR8;
  f.fx = g_fx;
  f.fy = g_fx;
  f.cx = IMG_CX;
  f.cy = IMG_CY;
  CHECK_OK(nav, intentnav_navigator_push_rgb(nav, &f));
  f = make_rgb_frame(0.5);
  f.width = 320;
  f.height = 160;
  f.panorama = 1;
  CHECK_OK(nav, intentnav_navigator_push_rgb(nav, &f));
  f = make_rgb_frame(0.25);
  EXPECT_ERROR(nav, intentnav_navigator_push_rgb(nav, &f), INTENTNAV_ERROR_TIME_BACKWARDS);

  /* push_detections before a pose: the goal is set, the pose is not. */
  CHECK_OK(nav, intentnav_navigator_reset(nav));
  dets[0] = make_detection("tv", 0.9);
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 1),
               INTENTNAV_ERROR_NOT_READY); /* reset cleared the goal */

  /* The scene at t = 0, then the goal. */
  observe(nav, 0.0, 0.0);
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, "chair"));
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, NULL, 1),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2000),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, NAN, dets, 1),
               INTENTNAV_ERROR_NON_FINITE);
  dets[0].struct_size = 8;
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 1),
               INTENTNAV_ERROR_STRUCT_SIZE);
  dets[0] = make_detection("tv", 0.9);
  dets[1] = make_detection("tv", 0.9);
  dets[1].struct_size = (uint32_t)(sizeof dets[1] + 8);
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2),
               INTENTNAV_ERROR_STRUCT_SIZE);
  dets[1] = make_detection(NULL, 0.9);
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  dets[1] = make_detection("tv", NAN);
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2),
               INTENTNAV_ERROR_NON_FINITE);
  dets[1] = make_detection("tv", 1.5);
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  dets[1] = make_detection("tv", 0.9);
  dets[1].x1 = dets[1].x0;
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  dets[1] = make_detection("tv", 0.9);
  dets[1].y1 = dets[1].y0 - 5;
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  dets[1] = make_detection("tv", 0.9);
  dets[1].x0 = 0;
  dets[1].y0 = 0;
  dets[1].x1 = 10000;
  dets[1].y1 = 10000; /* 10^8 pixels */
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  /* The widest box: its area overflows int64 unless each span is checked first (fuzzing). */
  dets[1] = make_detection("tv", 0.9);
  dets[1].x0 = INT32_MIN;
  dets[1].y0 = INT32_MIN;
  dets[1].x1 = INT32_MAX;
  dets[1].y1 = INT32_MAX;
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  dets[1] = make_detection("tv", 0.9);
  dets[1].x1 = IMG_W + 10; /* beyond the depth image */
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 2),
               INTENTNAV_ERROR_SIZE_MISMATCH);
  /* Valid: with and without a mask, an empty frame; labels other than the goal's. */
  for (i = 0; i < sizeof mask; ++i) mask[i] = (uint8_t)(i % 3 == 0);
  dets[1] = make_detection("sofa", 0.2);
  dets[1].mask = mask;
  dets[2] = make_detection("tv", 0.95);
  CHECK_OK(nav, intentnav_navigator_push_detections(nav, 0.0, dets, 3));
  CHECK_OK(nav, intentnav_navigator_push_detections(nav, 0.0, NULL, 0));
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, -1.0, NULL, 0),
               INTENTNAV_ERROR_TIME_BACKWARDS);
  /* Beyond the pose history, and 5 s from the depth frame: availability is checked first,
     so this is NOT_READY (no depth in sync, no LiDAR map), as the header documents. */
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 5.0, NULL, 0),
               INTENTNAV_ERROR_NOT_READY);
  {
    intentnav_pose p = make_pose_yaw(0.5, 0.0, 0.0, 0.0);
    CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p));
  }
  EXPECT_ERROR(nav, intentnav_navigator_push_detections(nav, 0.5, NULL, 0),
               INTENTNAV_ERROR_NOT_READY); /* no depth frame within 0.1 s */

  /* The decision getters before the first decision. */
  c = blank_candidate();
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate_count(nav, &count),
               INTENTNAV_ERROR_NOT_READY);
  CHECK(count == 777);
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate(nav, 0, &c), INTENTNAV_ERROR_NOT_READY);
  CHECK(c.id == 0x5a5a5a5a);
  EXPECT_ERROR(nav, intentnav_navigator_get_decision(nav, &info), INTENTNAV_ERROR_NOT_READY);
  CHECK(info.id == UINT64_C(0x5a5a5a5a5a5a5a5a));
  EXPECT_ERROR(nav, intentnav_navigator_get_prompt(nav, text, sizeof text, &count),
               INTENTNAV_ERROR_NOT_READY);
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate_image(nav, 0, NULL, 0, &w, &h),
               INTENTNAV_ERROR_NOT_READY);
  CHECK(w == 7 && h == 7);
  /* Argument checks come first. */
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate_count(nav, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate(nav, 0, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  c.struct_size = 4;
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate(nav, 0, &c), INTENTNAV_ERROR_STRUCT_SIZE);
  EXPECT_ERROR(nav, intentnav_navigator_get_decision(nav, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  info.struct_size = 4;
  EXPECT_ERROR(nav, intentnav_navigator_get_decision(nav, &info), INTENTNAV_ERROR_STRUCT_SIZE);
  EXPECT_ERROR(nav, intentnav_navigator_get_prompt(nav, NULL, 0, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_prompt(nav, NULL, 5, &count),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate_image(nav, 0, big, 10, NULL, &h),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate_image(nav, 0, NULL, 10, &w, &h),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_render_bev(nav, 0, NULL, 10, &w, &h),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_render_bev(nav, 0, big, 10, &w, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_save_bev_png(nav, 0, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_plan_path(nav, 1.0, 0.0, xy, 4, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_plan_path(nav, 1.0, 0.0, NULL, 4, &count),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_plan_path(nav, NAN, 0.0, xy, 4, &count),
               INTENTNAV_ERROR_NON_FINITE);
  EXPECT_ERROR(nav, intentnav_navigator_plan_path(nav, 0.0, INFINITY, xy, 4, &count),
               INTENTNAV_ERROR_NON_FINITE);
  CHECK(count == 777);
  /* The BEV needs only a pose: the map with no candidates yet. */
  CHECK_OK(nav, intentnav_navigator_render_bev(nav, 0, NULL, 0, &w, &h));
  CHECK(w == 448 && h == 448);

  free(big);
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static size_t find_waypoint(const intentnav_navigator* nav, size_t count, double x, double y) {
  size_t i;
  for (i = 0; i < count; ++i) {
    intentnav_candidate c = blank_candidate();
    if (intentnav_navigator_get_candidate(nav, i, &c) == INTENTNAV_OK && c.x == x && c.y == y)
      return i;
  }
  return (size_t)-1;
}

/* The whole loop: sweep, first decision, decision products, plug-ins, events, follower. */
static void test_loop(void) {
  intentnav_navigator* nav = create_default();
  intentnav_update_result r, before, first;
  intentnav_candidate c, cands[32];
  intentnav_decision_info info;
  intentnav_selector_stats sel_before, sel_after;
  intentnav_window_info local;
  intentnav_latency lat;
  intentnav_selector_plugin plugin;
  plugin_state st;
  event_log events;
  uint8_t *bev, *bev_ids, *image;
  char* prompt;
  char small_text[8];
  size_t count = 0, n, i, length = 0, chosen = 0, nearest = 0, points = 0, last;
  int32_t w = 0, h = 0, chosen_count = 0;
  double sum = 0.0, xy[2 * 4096];
  intentnav_status s;
  FILE* png;
  printf("decision loop: sweep, decide, navigate\n");
  if (nav == NULL) return;
  g_nav = nav;
  memset(&events, 0, sizeof events);
  memset(&st, 0, sizeof st);
  bev = (uint8_t*)malloc(448 * 448 * 3);
  bev_ids = (uint8_t*)malloc(448 * 448 * 3);
  image = (uint8_t*)malloc(1024 * 1024 * 3);
  prompt = (char*)malloc(65536);
  if (bev == NULL || bev_ids == NULL || image == NULL || prompt == NULL) return;
  CHECK_OK(nav, intentnav_navigator_set_waypoint_callback(nav, on_waypoint, &events));

  /* Sweep: SWEEPING while turning in place, then DECIDING with the first decision queued. */
  run_sweep(nav);
  CHECK(events.count == 0);
  CHECK_OK(nav, intentnav_navigator_wait_for_decision(nav, 30.0));
  first = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, SWEEP_STEPS + 0.5, &first));
  CHECK(first.state == INTENTNAV_STATE_NAVIGATING);
  CHECK(first.has_waypoint == 1 && first.is_target == 0);
  CHECK(first.new_decision == 1 && first.decision >= 1);
  CHECK(first.trigger == INTENTNAV_TRIGGER_NONE);
  CHECK(first.candidate_count >= 2);
  CHECK(inside_scene(first.waypoint_x, first.waypoint_y));
  CHECK(sq(first.waypoint_x) + sq(first.waypoint_y) > sq(0.7));
  /* The waypoint event: on this thread, before update returned, with the same waypoint. */
  CHECK(events.count == 1);
  CHECK(events.last.struct_size == sizeof events.last);
  CHECK(events.last.kind == INTENTNAV_EVENT_NEW_WAYPOINT);
  CHECK(events.last.x == first.waypoint_x && events.last.y == first.waypoint_y);
  CHECK(events.last.decision == first.decision && events.last.is_target == 0);
  CHECK(events.last.stamp == SWEEP_STEPS + 0.5);

  /* The decision and its candidates. */
  memset(&info, 0, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  CHECK_OK(nav, intentnav_navigator_get_decision(nav, &info));
  CHECK(info.id == first.decision && info.trigger == INTENTNAV_TRIGGER_FIRST);
  CHECK(info.stamp == (double)SWEEP_STEPS);
  CHECK(info.candidate_count == (uint32_t)first.candidate_count);
  CHECK_OK(nav, intentnav_navigator_get_candidate_count(nav, &count));
  CHECK(count == (size_t)first.candidate_count && count >= 2 && count <= 32);
  n = count < 32 ? count : 32;
  local.struct_size = (uint32_t)sizeof local;
  CHECK_OK(nav, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &local));
  for (i = 0; i < n; ++i) {
    cands[i] = blank_candidate();
    CHECK_OK(nav, intentnav_navigator_get_candidate(nav, i, &cands[i]));
    c = cands[i];
    CHECK(c.struct_size == sizeof c && c.id == (int32_t)i);
    CHECK(c.type == INTENTNAV_CANDIDATE_FRONTIER);
    CHECK(inside_scene(c.x, c.y));
    /* Frontiers lie beyond the doorways, outside the room proper. */
    CHECK(c.x < ROOM_X0 || c.x > ROOM_X1 || c.y < ROOM_Y0 || c.y > ROOM_Y1);
    CHECK(isfinite(c.geodesic) && c.geodesic > 0.7);
    CHECK(c.frontier_size >= 8);
    CHECK(c.inside_crop == 1);
    CHECK(c.pixel_row >= 0.0 && c.pixel_row < 448.0 && c.pixel_col >= 0.0 && c.pixel_col < 448.0);
    CHECK(c.row - local.row0 == (int32_t)c.pixel_row && c.col - local.col0 == (int32_t)c.pixel_col);
    CHECK(c.feature[0] > 0.0 && c.feature[0] < 1.0);
    CHECK(sq(c.feature[1]) + sq(c.feature[2]) > 0.999 &&
          sq(c.feature[1]) + sq(c.feature[2]) < 1.001);
    CHECK(c.probability >= 0.0 && c.probability <= 1.0);
    sum += c.probability;
    chosen_count += c.chosen;
    if (c.chosen) chosen = i;
    if (c.geodesic < cands[nearest].geodesic) nearest = i;
  }
  CHECK(sum > 1.0 - 1e-9 && sum < 1.0 + 1e-9);
  CHECK(chosen_count == 1);
  CHECK((int32_t)chosen == info.chosen);
  CHECK(cands[chosen].x == first.waypoint_x && cands[chosen].y == first.waypoint_y);
  CHECK(find_waypoint(nav, n, first.waypoint_x, first.waypoint_y) == chosen);
  CHECK(chosen == nearest); /* the default baseline is "nearest" (geodesic) */
  c = blank_candidate();
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate(nav, count, &c),
               INTENTNAV_ERROR_INDEX_OUT_OF_RANGE);
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate(nav, (size_t)-1, &c),
               INTENTNAV_ERROR_INDEX_OUT_OF_RANGE);
  CHECK(c.id == 0x5a5a5a5a);
  /* An older, smaller caller struct gets only the fields it knows. */
  {
    struct {
      intentnav_candidate c;
      unsigned char future[16];
    } bigger;
    memset(&bigger, 0x77, sizeof bigger);
    bigger.c.struct_size = (uint32_t)sizeof bigger;
    CHECK_OK(nav, intentnav_navigator_get_candidate(nav, 0, &bigger.c));
    CHECK(bigger.c.struct_size == sizeof bigger && bigger.c.id == 0 && bigger.future[15] == 0x77);
  }

  /* The prompt: size query, too small, then the text. */
  CHECK_OK(nav, intentnav_navigator_get_prompt(nav, NULL, 0, &length));
  CHECK(length > 100 && length < 65536);
  EXPECT_ERROR(nav, intentnav_navigator_get_prompt(nav, small_text, sizeof small_text, &length),
               INTENTNAV_ERROR_BUFFER_TOO_SMALL);
  EXPECT_ERROR(nav, intentnav_navigator_get_prompt(nav, prompt, length, &length),
               INTENTNAV_ERROR_BUFFER_TOO_SMALL); /* no room for the NUL */
  memset(prompt, 0x5a, 65536);
  CHECK_OK(nav, intentnav_navigator_get_prompt(nav, prompt, 65536, &length));
  CHECK(strlen(prompt) == length);
  CHECK(strstr(prompt, "<id_0>") != NULL);
  CHECK(strstr(prompt, "<id_1>") != NULL);
  CHECK(strstr(prompt, "chair") != NULL);

  /* The BEV: 448 x 448 RGB, the agent a red arrow at the window's agent cell. */
  w = h = 0;
  CHECK_OK(nav, intentnav_navigator_render_bev(nav, 0, NULL, 0, &w, &h));
  CHECK(w == 448 && h == 448);
  w = h = 0;
  EXPECT_ERROR(nav, intentnav_navigator_render_bev(nav, 0, bev, 448 * 448 * 3 - 1, &w, &h),
               INTENTNAV_ERROR_BUFFER_TOO_SMALL);
  CHECK(w == 448 && h == 448);
  CHECK_OK(nav, intentnav_navigator_render_bev(nav, 0, bev, 448 * 448 * 3, &w, &h));
  CHECK_OK(nav, intentnav_navigator_render_bev(nav, 1, bev_ids, 448 * 448 * 3, &w, &h));
  {
    const uint8_t* p = bev + ((size_t)local.agent_row * 448 + (size_t)local.agent_col) * 3;
    size_t white = 0, black = 0, gray = 0, green = 0;
    /* The robot is the only red thing: an arrow on the agent cell (the render puts the
     * agent at the cell centre, so the arrow's tail covers one of the 3 x 3 cells around
     * it), none beyond the arrow's length. */
    int dr, dc, near_agent = 0;
    size_t red_near = 0, red_far = 0;
    for (i = 0; i < 448 * 448; ++i) {
      const uint8_t* q = bev + 3 * i;
      const long row = (long)(i / 448) - local.agent_row, col = (long)(i % 448) - local.agent_col;
      if (!(q[0] > 180 && q[1] < 80 && q[2] < 80)) continue;
      if (row >= -14 && row <= 14 && col >= -14 && col <= 14) {
        ++red_near;
      } else {
        ++red_far;
      }
    }
    for (dr = -1; dr <= 1; ++dr) {
      for (dc = -1; dc <= 1; ++dc) {
        const uint8_t* q = p + ((long)dr * 448 + dc) * 3;
        if (q[0] > 180 && q[1] < 80 && q[2] < 80) ++near_agent;
      }
    }
    CHECK(near_agent >= 3);
    CHECK(red_near >= 12 && red_far == 0);
    for (i = 0; i < 448 * 448; ++i) {
      const uint8_t* q = bev + 3 * i;
      if (q[0] == 255 && q[1] == 255 && q[2] == 255) ++white;
      if (q[0] == 0 && q[1] == 0 && q[2] == 0) ++black;
      if (q[0] == 128 && q[1] == 128 && q[2] == 128) ++gray;
      if (q[0] < 60 && q[1] > 150 && q[2] < 60) ++green;
    }
    CHECK(white > 1000);  /* the room floor */
    CHECK(black > 100);   /* its walls */
    CHECK(gray > 100000); /* everything beyond */
    CHECK(green > 10);    /* frontier dots */
  }
  CHECK(memcmp(bev, bev_ids, 448 * 448 * 3) != 0); /* the ids are drawn */
  CHECK_OK(nav, intentnav_navigator_save_bev_png(nav, 1, "capi_loop_bev.png"));
  png = fopen("capi_loop_bev.png", "rb");
  CHECK(png != NULL);
  if (png) {
    unsigned char sig[8] = {0};
    CHECK(fread(sig, 1, 8, png) == 8 && sig[1] == 'P' && sig[2] == 'N' && sig[3] == 'G');
    fclose(png);
    remove("capi_loop_bev.png");
  }
  EXPECT_ERROR(nav, intentnav_navigator_save_bev_png(nav, 0, "/nonexistent/dir/bev.png"),
               INTENTNAV_ERROR_IO);

  /* Memory images: the RGB frame (RGB8 200, 100, 50) in which each frontier was first seen. */
  w = h = 0;
  CHECK_OK(nav, intentnav_navigator_get_candidate_image(nav, 0, NULL, 0, &w, &h));
  CHECK(w == 224 && h == 168); /* stored_width 224, aspect kept */
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate_image(nav, 0, image, 100, &w, &h),
               INTENTNAV_ERROR_BUFFER_TOO_SMALL);
  CHECK(w == 224 && h == 168);
  CHECK_OK(nav,
           intentnav_navigator_get_candidate_image(nav, n - 1, image, 1024 * 1024 * 3, &w, &h));
  {
    const uint8_t* p = image + ((size_t)(h / 2) * (size_t)w + (size_t)(w / 2)) * 3;
    CHECK(p[0] > RGB_R - 12 && p[0] < RGB_R + 12 && p[1] > RGB_G - 12 && p[1] < RGB_G + 12 &&
          p[2] > RGB_B - 12 && p[2] < RGB_B + 12);
  }
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate_image(nav, count, NULL, 0, &w, &h),
               INTENTNAV_ERROR_INDEX_OUT_OF_RANGE);
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate_image(nav, (size_t)-1, NULL, 0, &w, &h),
               INTENTNAV_ERROR_INDEX_OUT_OF_RANGE);

  /* Path to the waypoint: size query, too small, then the points (agent first, 8-connected). */
  CHECK_OK(nav, intentnav_navigator_plan_path(nav, first.waypoint_x, first.waypoint_y, NULL, 0,
                                              &points));
  CHECK(points >= 10 && points <= 4096);
  EXPECT_ERROR(
      nav, intentnav_navigator_plan_path(nav, first.waypoint_x, first.waypoint_y, xy, 1, &points),
      INTENTNAV_ERROR_BUFFER_TOO_SMALL);
  CHECK_OK(nav, intentnav_navigator_plan_path(nav, first.waypoint_x, first.waypoint_y, xy, 4096,
                                              &points));
  CHECK(xy[0] == 0.0 && xy[1] == 0.0);
  for (i = 1; i < points && i < 4096; ++i) {
    CHECK(sq(xy[2 * i] - xy[2 * i - 2]) + sq(xy[2 * i + 1] - xy[2 * i - 1]) < sq(0.1));
  }
  CHECK(sq(xy[2 * points - 2] - first.waypoint_x) + sq(xy[2 * points - 1] - first.waypoint_y) <
        sq(0.6));
  EXPECT_ERROR(nav, intentnav_navigator_plan_path(nav, 20.0, 20.0, xy, 4096, &count),
               INTENTNAV_ERROR_NOT_READY); /* unexplored: not traversable */

  /* Errors leave the loop state alone: the next update still follows the same waypoint. */
  EXPECT_ERROR(nav, intentnav_navigator_set_goal(nav, "unicorn"), INTENTNAV_ERROR_UNKNOWN_CATEGORY);
  before = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, SWEEP_STEPS + 0.75, &before));
  CHECK(before.state == INTENTNAV_STATE_NAVIGATING && before.new_decision == 0);
  CHECK(before.decision == first.decision && before.waypoint_x == first.waypoint_x &&
        before.waypoint_y == first.waypoint_y);

  /* A plug-in that picks the LAST frontier is honoured. */
  st.mode = PICK_LAST;
  plugin = make_plugin("last_frontier", &st);
  plugin.struct_size = 0;
  EXPECT_ERROR(nav, intentnav_navigator_set_selector(nav, &plugin), INTENTNAV_ERROR_STRUCT_SIZE);
  plugin.struct_size = (uint32_t)offsetof(intentnav_selector_plugin, wants_images);
  EXPECT_ERROR(nav, intentnav_navigator_set_selector(nav, &plugin), INTENTNAV_ERROR_STRUCT_SIZE);
  plugin = make_plugin("last_frontier", &st);
  plugin.select = NULL;
  EXPECT_ERROR(nav, intentnav_navigator_set_selector(nav, &plugin), INTENTNAV_ERROR_NULL_ARGUMENT);
  plugin = make_plugin("last_frontier", &st);
  CHECK_OK(nav, intentnav_navigator_set_selector(nav, &plugin));
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
  s = decide(nav, 13.0, &r);
  CHECK_OK(nav, s);
  CHECK(st.calls == 1);
  CHECK(st.ids_ok && st.prompt_ok && st.bev_ok && st.goal_ok && st.agent_ok && st.images_ok);
  CHECK(r.state == INTENTNAV_STATE_NAVIGATING && r.new_decision == 1);
  CHECK(r.decision > first.decision);
  CHECK_OK(nav, intentnav_navigator_get_candidate_count(nav, &count));
  CHECK(st.candidate_count == count && count >= 2);
  last = count - 1;
  c = blank_candidate();
  CHECK_OK(nav, intentnav_navigator_get_candidate(nav, last, &c));
  CHECK(c.chosen == 1 && c.probability == 1.0);
  CHECK(r.waypoint_x == c.x && r.waypoint_y == c.y);
  CHECK(st.last_candidate.x == c.x && st.last_candidate.y == c.y &&
        st.last_candidate.row == c.row && st.last_candidate.col == c.col &&
        st.last_candidate.pixel_row == c.pixel_row &&
        st.last_candidate.frontier_size == c.frontier_size);
  CHECK(st.last_candidate.chosen == 0 && st.last_candidate.probability == 0.0);
  CHECK(inside_scene(r.waypoint_x, r.waypoint_y));
  CHECK(last != nearest); /* the plug-in, not the baseline, chose */
  CHECK(events.count == 2 && events.last.kind == INTENTNAV_EVENT_NEW_WAYPOINT);
  CHECK(events.last.x == r.waypoint_x && events.last.y == r.waypoint_y &&
        events.last.decision == r.decision);
  memset(&info, 0, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  CHECK_OK(nav, intentnav_navigator_get_decision(nav, &info));
  CHECK(info.trigger == INTENTNAV_TRIGGER_REQUESTED && info.chosen == (int32_t)last);
  before = r;

  /* Garbage from a plug-in fails the decision: SELECTOR_FAILED, no new waypoint, no event.
     The selector health counters see four failed selections and nothing applied: the error
     status is counted in `errors`, the three garbage answers (NaN, negative, not summing to
     1) in `invalid`, as the header documents. */
  memset(&sel_before, 0, sizeof sel_before);
  sel_before.struct_size = (uint32_t)sizeof sel_before;
  CHECK_OK(nav, intentnav_navigator_get_selector_stats(nav, &sel_before));
  CHECK(sel_before.requests >= 2 && sel_before.answered == sel_before.requests);
  CHECK(sel_before.errors == 0 && sel_before.invalid == 0 && sel_before.timeouts == 0);
  {
    static const struct {
      plugin_mode mode;
      const char* name;
      const char* needle;
    } bad[] = {{RETURN_NAN, "nan_plugin", "not finite"},
               {RETURN_ERROR, "error_plugin", "INVALID_ARGUMENT"},
               {RETURN_NEGATIVE, "negative_plugin", "negative"},
               {RETURN_HALF, "half_plugin", "sum to 1"}};
    size_t b;
    for (b = 0; b < sizeof bad / sizeof bad[0]; ++b) {
      const double t = 14.0 + (double)b;
      char message[1024];
      st.mode = bad[b].mode;
      st.calls = 0;
      plugin = make_plugin(bad[b].name, &st);
      CHECK_OK(nav, intentnav_navigator_set_selector(nav, &plugin));
      CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
      s = decide(nav, t, &r);
      CHECK_STATUS(nav, s, INTENTNAV_ERROR_SELECTOR_FAILED);
      copy_text(message, sizeof message, intentnav_last_error(nav));
      CHECK(strstr(message, bad[b].name) != NULL);
      CHECK(strstr(message, bad[b].needle) != NULL);
      if (g_verbose) printf("    %s -> \"%s\"\n", bad[b].name, message);
      CHECK(st.calls == 1);
      /* The result is still filled: the previous waypoint, no new decision. */
      CHECK(r.state == INTENTNAV_STATE_NAVIGATING && r.new_decision == 0);
      CHECK(r.decision == before.decision && r.waypoint_x == before.waypoint_x &&
            r.waypoint_y == before.waypoint_y);
      CHECK(events.count == 2);
      /* The failed decision is the latest one: unresolved, nothing chosen. */
      CHECK_OK(nav, intentnav_navigator_get_decision(nav, &info));
      CHECK(info.chosen == -1 && info.id > before.decision);
      c = blank_candidate();
      CHECK_OK(nav, intentnav_navigator_get_candidate(nav, 0, &c));
      CHECK(c.chosen == 0 && c.probability == 0.0);
      /* Nothing is pending afterwards: the next update is quiet. */
      r = blank_result();
      CHECK_OK(nav, intentnav_navigator_update(nav, t + 0.5, &r));
      CHECK(r.new_decision == 0 && r.trigger == INTENTNAV_TRIGGER_NONE &&
            r.decision == before.decision);
    }
  }

  sel_after = sel_before;
  CHECK_OK(nav, intentnav_navigator_get_selector_stats(nav, &sel_after));
  CHECK(sel_after.requests == sel_before.requests + 4);
  CHECK(sel_after.errors == 1 && sel_after.invalid == 3);
  CHECK(sel_after.answered == sel_before.answered && sel_after.timeouts == 0);
  CHECK(sel_after.struct_size == sizeof sel_after);
  EXPECT_ERROR(nav, intentnav_navigator_get_selector_stats(nav, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  sel_after.struct_size = 8; /* older than the first version of the struct */
  EXPECT_ERROR(nav, intentnav_navigator_get_selector_stats(nav, &sel_after),
               INTENTNAV_ERROR_STRUCT_SIZE);

  /* A slow plug-in: a zero-timeout wait times out, a long one succeeds. */
  st.mode = SLOW_LAST;
  st.calls = 0;
  plugin = make_plugin("slow_plugin", &st);
  CHECK_OK(nav, intentnav_navigator_set_selector(nav, &plugin));
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
  r = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, 19.0, &r));
  CHECK(r.trigger == INTENTNAV_TRIGGER_REQUESTED);
  EXPECT_ERROR(nav, intentnav_navigator_wait_for_decision(nav, 0.0), INTENTNAV_ERROR_TIMEOUT);
  CHECK_OK(nav, intentnav_navigator_wait_for_decision(nav, 30.0));
  r = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, 19.5, &r));
  CHECK(r.new_decision == 1 && st.calls == 1);
  CHECK(events.count == 3);

  /* A plug-in asking for memory images gets one per candidate. */
  {
    plugin_state ist;
    memset(&ist, 0, sizeof ist);
    plugin = make_plugin(NULL, &ist);
    plugin.select = image_plugin_select;
    plugin.wants_images = 1;
    CHECK_OK(nav, intentnav_navigator_set_selector(nav, &plugin));
    CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
    s = decide(nav, 20.0, &r);
    CHECK_OK(nav, s);
    CHECK(ist.calls == 1 && ist.images_ok);
    CHECK(r.new_decision == 1);
    c = blank_candidate();
    CHECK_OK(nav, intentnav_navigator_get_candidate(nav, 0, &c));
    CHECK(c.chosen == 1 && r.waypoint_x == c.x && r.waypoint_y == c.y);
  }

  /* NULL restores the baseline ("nearest"). */
  CHECK_OK(nav, intentnav_navigator_set_selector(nav, NULL));
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
  st.calls = 0;
  s = decide(nav, 21.0, &r);
  CHECK_OK(nav, s);
  CHECK(st.calls == 0 && r.new_decision == 1);
  CHECK(r.waypoint_x == first.waypoint_x && r.waypoint_y == first.waypoint_y);

  /* The callback can be removed. */
  CHECK_OK(nav, intentnav_navigator_set_waypoint_callback(nav, NULL, NULL));
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 1));
  s = decide(nav, 22.0, &r);
  CHECK_OK(nav, s);
  CHECK(events.count == 5);
  /* blacklist_current dropped the followed frontier: a different one is chosen now. */
  CHECK(r.new_decision == 1);
  CHECK(r.waypoint_x != first.waypoint_x || r.waypoint_y != first.waypoint_y);

  /* Latency of every module. */
  memset(&lat, 0, sizeof lat);
  lat.struct_size = (uint32_t)sizeof lat;
  CHECK_OK(nav, intentnav_navigator_get_latency(nav, INTENTNAV_LATENCY_MAP_UPDATE, &lat));
  CHECK(lat.struct_size == sizeof lat && lat.count == SWEEP_STEPS + 1);
  CHECK(lat.mean_ms > 0.0 && lat.max_ms >= lat.median_ms && lat.max_ms >= lat.mean_ms &&
        lat.std_ms >= 0.0);
  CHECK_OK(nav, intentnav_navigator_get_latency(nav, INTENTNAV_LATENCY_SELECTION, &lat));
  CHECK(lat.count >= 10);
  CHECK(lat.max_ms >= 250.0); /* the slow plug-in */
  CHECK_OK(nav, intentnav_navigator_get_latency(nav, INTENTNAV_LATENCY_CYCLE, &lat));
  CHECK(lat.count >= 10);
  CHECK_OK(nav, intentnav_navigator_get_latency(nav, INTENTNAV_LATENCY_RENDER, &lat));
  CHECK(lat.count >= 10);
  CHECK_OK(nav, intentnav_navigator_get_latency(nav, INTENTNAV_LATENCY_FRONTIERS, &lat));
  CHECK(lat.count >= 1);
  EXPECT_ERROR(nav, intentnav_navigator_get_latency(nav, 5, &lat),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_latency(nav, -1, &lat),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_latency(nav, 0, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  lat.struct_size = 8;
  EXPECT_ERROR(nav, intentnav_navigator_get_latency(nav, 0, &lat), INTENTNAV_ERROR_STRUCT_SIZE);
  CHECK(lat.count >= 1); /* unchanged */
  CHECK_OK(nav, intentnav_navigator_reset_latency(nav));
  lat.struct_size = (uint32_t)sizeof lat;
  CHECK_OK(nav, intentnav_navigator_get_latency(nav, INTENTNAV_LATENCY_MAP_UPDATE, &lat));
  CHECK(lat.count == 0);

  /* Reset: a new episode in a new place. */
  CHECK_OK(nav, intentnav_navigator_update_frontiers(nav, &count));
  CHECK(count >= 2);
  CHECK_OK(nav, intentnav_navigator_reset(nav));
  r = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, 30.0, &r));
  CHECK(r.state == INTENTNAV_STATE_IDLE && r.has_waypoint == 0 && r.decision == 0);
  EXPECT_ERROR(nav, intentnav_navigator_get_candidate_count(nav, &count),
               INTENTNAV_ERROR_NOT_READY);
  CHECK_OK(nav, intentnav_navigator_get_frontiers(nav, NULL, 0, &count));
  CHECK(count == 0);
  local.struct_size = (uint32_t)sizeof local;
  EXPECT_ERROR(nav, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &local),
               INTENTNAV_ERROR_NOT_READY);

  free(bev);
  free(bev_ids);
  free(image);
  free(prompt);
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

/* A waypoint callback that calls back into the navigator (it runs unlocked). */
typedef struct reentrant_state {
  intentnav_navigator* nav;
  int calls;
  size_t count;
  intentnav_status status;
} reentrant_state;

static void reentrant_callback(const intentnav_waypoint_event* e, void* user_data) {
  reentrant_state* rs = (reentrant_state*)user_data;
  (void)e;
  ++rs->calls;
  rs->status = intentnav_navigator_get_candidate_count(rs->nav, &rs->count);
}

/* A plug-in that reads the navigator from the worker thread. */
static intentnav_status reentrant_select(const intentnav_selector_request* request,
                                         double* probabilities, void* user_data) {
  reentrant_state* rs = (reentrant_state*)user_data;
  int32_t w = 0, h = 0;
  ++rs->calls;
  rs->status = intentnav_navigator_render_bev(rs->nav, 0, NULL, 0, &w, &h);
  probabilities[request->candidate_count - 1] = 1.0;
  return w == 448 ? INTENTNAV_OK : INTENTNAV_ERROR_INTERNAL;
}

static void test_reentrant_callbacks(void) {
  intentnav_navigator* nav = create_default();
  reentrant_state cb, sel;
  intentnav_selector_plugin plugin;
  intentnav_update_result r;
  printf("callbacks calling back into the navigator\n");
  if (nav == NULL) return;
  g_nav = nav;
  memset(&cb, 0, sizeof cb);
  memset(&sel, 0, sizeof sel);
  cb.nav = sel.nav = nav;
  cb.status = sel.status = INTENTNAV_ERROR_INTERNAL;
  memset(&plugin, 0, sizeof plugin);
  plugin.struct_size = (uint32_t)sizeof plugin;
  plugin.select = reentrant_select;
  plugin.user_data = &sel;
  CHECK_OK(nav, intentnav_navigator_set_waypoint_callback(nav, reentrant_callback, &cb));
  CHECK_OK(nav, intentnav_navigator_set_selector(nav, &plugin));
  run_sweep(nav);
  CHECK_OK(nav, intentnav_navigator_wait_for_decision(nav, 30.0));
  r = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, SWEEP_STEPS + 0.5, &r));
  CHECK(r.new_decision == 1);
  CHECK(sel.calls == 1 && sel.status == INTENTNAV_OK);
  CHECK(cb.calls == 1 && cb.status == INTENTNAV_OK && cb.count == (size_t)r.candidate_count);
  /* Destroying with a plug-in installed (and nothing in flight) is clean. */
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

static void test_destroy_in_flight(void) {
  intentnav_navigator* nav = create_default();
  plugin_state st;
  intentnav_selector_plugin plugin;
  printf("destroy with a selection in flight\n");
  if (nav == NULL) return;
  g_nav = nav;
  memset(&st, 0, sizeof st);
  st.mode = SLOW_LAST;
  plugin = make_plugin("slow", &st);
  CHECK_OK(nav, intentnav_navigator_set_selector(nav, &plugin));
  run_sweep(nav);                   /* queues the first decision on the slow plug-in */
  intentnav_navigator_destroy(nav); /* joins the worker */
  CHECK(st.calls <= 1);
  g_nav = NULL;
}

static void test_follower(void) {
  intentnav_navigator* nav = create_default();
  intentnav_follower* follower = NULL;
  intentnav_follower_options opts;
  intentnav_follower_info info;
  intentnav_update_result r, bad;
  int32_t action = -1, outcome = -1;
  double vx = 7.0, vy = 7.0, wz = 7.0;
  printf("waypoint follower\n");
  if (nav == NULL) return;
  g_nav = nav;

  memset(&opts, 0, sizeof opts);
  opts.struct_size = 4;
  EXPECT_THREAD_ERROR(intentnav_follower_options_default(&opts), INTENTNAV_ERROR_STRUCT_SIZE);
  opts.struct_size = (uint32_t)sizeof opts;
  CHECK_OK(NULL, intentnav_follower_options_default(&opts));
  CHECK(opts.lookahead == 0.5 && opts.goal_tolerance == 0.25 && opts.stuck_steps == 8 &&
        opts.replan_period == 8 && opts.max_failed_plans == 3 && opts.sweep_turn_rate == 0.8);
  CHECK(opts.turn_angle > 0.5235 && opts.turn_angle < 0.5236);

  /* Creation: errors go to the navigator's last error. */
  EXPECT_ERROR(nav, intentnav_follower_create(nav, NULL, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  follower = (intentnav_follower*)(void*)&opts;
  opts.lookahead = -1.0;
  EXPECT_ERROR_MSG(nav, intentnav_follower_create(nav, &opts, &follower),
                   INTENTNAV_ERROR_INVALID_ARGUMENT, "lookahead");
  CHECK(follower == NULL);
  CHECK_OK(NULL, intentnav_follower_options_default(&opts));
  opts.max_speed = NAN;
  EXPECT_ERROR(nav, intentnav_follower_create(nav, &opts, &follower), INTENTNAV_ERROR_NON_FINITE);
  CHECK_OK(NULL, intentnav_follower_options_default(&opts));
  opts.turn_angle = 4.0;
  EXPECT_ERROR(nav, intentnav_follower_create(nav, &opts, &follower),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK_OK(NULL, intentnav_follower_options_default(&opts));
  opts.replan_period = 0;
  EXPECT_ERROR(nav, intentnav_follower_create(nav, &opts, &follower),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK_OK(NULL, intentnav_follower_options_default(&opts));
  opts.struct_size = 8;
  EXPECT_ERROR(nav, intentnav_follower_create(nav, &opts, &follower), INTENTNAV_ERROR_STRUCT_SIZE);
  opts.struct_size = (uint32_t)sizeof opts;
  CHECK_OK(NULL, intentnav_follower_options_default(&opts));
  CHECK_OK(nav, intentnav_follower_create(nav, &opts, &follower));
  CHECK(follower != NULL);
  if (follower == NULL) return;

  /* IDLE: stop. */
  r = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, 0.0, &r));
  CHECK_OK(nav, intentnav_follower_next_action(follower, &r, 0.0, 0.0, 0.0, &action, &outcome));
  CHECK(action == INTENTNAV_ACTION_STOP && outcome == INTENTNAV_FOLLOW_STOPPED);

  /* Sweeping: turn left in place. */
  observe(nav, 0.0, 0.0);
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, "chair"));
  r = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, 0.0, &r));
  CHECK(r.state == INTENTNAV_STATE_SWEEPING);
  CHECK_OK(nav, intentnav_follower_next_action(follower, &r, 0.0, 0.0, 0.0, &action, &outcome));
  CHECK(action == INTENTNAV_ACTION_TURN_LEFT && outcome == INTENTNAV_FOLLOW_TURNING);
  CHECK_OK(nav, intentnav_follower_next_velocity(follower, &r, 0.0, 0.0, 0.0, &vx, &vy, &wz, NULL));
  CHECK(vx == 0.0 && vy == 0.0 && wz == 0.8);
  CHECK_OK(nav, intentnav_navigator_reset(nav));

  /* Navigating after the sweep: a path is planned and followed. */
  run_sweep(nav);
  CHECK_OK(nav, intentnav_navigator_wait_for_decision(nav, 30.0));
  r = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, SWEEP_STEPS + 0.5, &r));
  CHECK(r.state == INTENTNAV_STATE_NAVIGATING && r.has_waypoint == 1);
  action = outcome = -1;
  CHECK_OK(nav, intentnav_follower_next_action(follower, &r, 0.0, 0.0, 0.0, &action, &outcome));
  CHECK(outcome == INTENTNAV_FOLLOW_MOVING);
  CHECK(action == INTENTNAV_ACTION_MOVE_FORWARD || action == INTENTNAV_ACTION_TURN_LEFT ||
        action == INTENTNAV_ACTION_TURN_RIGHT);
  CHECK_OK(nav,
           intentnav_follower_next_velocity(follower, &r, 0.0, 0.0, 0.0, &vx, &vy, &wz, &outcome));
  CHECK(outcome == INTENTNAV_FOLLOW_MOVING);
  CHECK(isfinite(vx) && isfinite(vy) && isfinite(wz));
  CHECK(vx >= 0.0 && vx <= 0.5 + 1e-9 && wz >= -1.0 - 1e-9 && wz <= 1.0 + 1e-9);
  memset(&info, 0, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  CHECK_OK(nav, intentnav_follower_get_info(follower, &info));
  CHECK(info.replans >= 1 && info.path_points >= 2 && info.wants_new_decision == 0);

  /* Bad inputs: recorded on the navigator, outputs untouched. */
  action = outcome = 77;
  EXPECT_ERROR(nav, intentnav_follower_next_action(follower, NULL, 0.0, 0.0, 0.0, &action, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_follower_next_action(follower, &r, 0.0, 0.0, 0.0, NULL, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_follower_next_action(follower, &r, NAN, 0.0, 0.0, &action, &outcome),
               INTENTNAV_ERROR_NON_FINITE);
  EXPECT_ERROR(nav,
               intentnav_follower_next_action(follower, &r, 0.0, 0.0, INFINITY, &action, &outcome),
               INTENTNAV_ERROR_NON_FINITE);
  bad = r;
  bad.struct_size = 4;
  EXPECT_ERROR(nav, intentnav_follower_next_action(follower, &bad, 0.0, 0.0, 0.0, &action, NULL),
               INTENTNAV_ERROR_STRUCT_SIZE);
  bad = r;
  bad.state = 6;
  EXPECT_ERROR(nav, intentnav_follower_next_action(follower, &bad, 0.0, 0.0, 0.0, &action, NULL),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  bad.state = -1;
  EXPECT_ERROR(nav,
               intentnav_follower_next_velocity(follower, &bad, 0.0, 0.0, 0.0, &vx, &vy, &wz, NULL),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  bad = r;
  bad.trigger = 42;
  EXPECT_ERROR(nav, intentnav_follower_next_action(follower, &bad, 0.0, 0.0, 0.0, &action, NULL),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  bad = r;
  bad.waypoint_x = NAN;
  EXPECT_ERROR(nav, intentnav_follower_next_action(follower, &bad, 0.0, 0.0, 0.0, &action, NULL),
               INTENTNAV_ERROR_NON_FINITE);
  CHECK(action == 77 && outcome == 77);
  vx = 7.0;
  EXPECT_ERROR(nav,
               intentnav_follower_next_velocity(follower, &r, 0.0, 0.0, 0.0, NULL, &vy, &wz, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav,
               intentnav_follower_next_velocity(follower, &r, 0.0, NAN, 0.0, &vx, &vy, &wz, NULL),
               INTENTNAV_ERROR_NON_FINITE);
  CHECK(vx == 7.0);
  EXPECT_ERROR(nav, intentnav_follower_get_info(follower, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  info.struct_size = 4;
  EXPECT_ERROR(nav, intentnav_follower_get_info(follower, &info), INTENTNAV_ERROR_STRUCT_SIZE);
  /* State unchanged by the errors: the same plan is still followed. */
  info.struct_size = (uint32_t)sizeof info;
  CHECK_OK(nav, intentnav_follower_get_info(follower, &info));
  CHECK(info.replans >= 1 && info.path_points >= 2);

  CHECK_OK(nav, intentnav_follower_reset(follower));
  CHECK_OK(nav, intentnav_follower_get_info(follower, &info));
  CHECK(info.replans == 0 && info.path_points == 0 && info.stuck_events == 0);

  intentnav_follower_destroy(follower);
  intentnav_navigator_destroy(nav);
  g_nav = NULL;
}

int main(void) {
  const char* verbose = getenv("CAPI_TEST_VERBOSE");
  g_verbose = verbose != NULL && verbose[0] != '\0' && verbose[0] != '0';
  g_fx = 320.0 / tan_degrees(39.5);
  build_rgb();
  /* Errors are logged at DEBUG; keep the default (stderr, WARN and up) quiet. */
  intentnav_set_log_callback(NULL, NULL, INTENTNAV_LOG_WARN);

  test_version_and_status();
  test_null_navigator();
  test_before_decision();
  test_loop();
  test_reentrant_callbacks();
  test_destroy_in_flight();
  test_follower();

  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
