/*
 * The scene and helpers shared by the C99 decision-loop tests (test_capi_loop.c,
 * test_capi_decision.c, test_capi_selector.c, test_capi_follower.c): a box room with three
 * doorways seen by an analytic depth camera while the robot turns in place, frame and
 * struct builders, the episode start (sweep and first decision), and C selector plug-ins.
 * Each test is its own executable, so the statics below exist once per test; not every
 * test uses every helper (hence -Wno-unused-function for these tests).
 * Include after intentnav.h, the C standard headers, capi_check.h and capi_inputs.h.
 */
#ifndef INTENTNAV_TESTS_CAPI_LOOP_SCENE_H_
#define INTENTNAV_TESTS_CAPI_LOOP_SCENE_H_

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
  return make_float_depth(stamp, g_depth, IMG_W, IMG_H, g_fx, IMG_CX, IMG_CY);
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

static size_t find_waypoint(const intentnav_navigator* nav, size_t count, double x, double y) {
  size_t i;
  for (i = 0; i < count; ++i) {
    intentnav_candidate c = blank_candidate();
    if (intentnav_navigator_get_candidate(nav, i, &c) == INTENTNAV_OK && c.x == x && c.y == y)
      return i;
  }
  return (size_t)-1;
}

/* ------------------------------------------------------------------ setup ------------- */

/* Once per test executable, before any test: the camera's focal length and the RGB frame. */
static void scene_init(void) {
  const char* verbose = getenv("CAPI_TEST_VERBOSE");
  g_verbose = verbose != NULL && verbose[0] != '\0' && verbose[0] != '0';
  g_fx = 320.0 / tan_degrees(39.5);
  build_rgb();
  /* Errors are logged at DEBUG; keep the default (stderr, WARN and up) quiet. */
  intentnav_set_log_callback(NULL, NULL, INTENTNAV_LOG_WARN);
}

/* A navigator after the episode start and its first decision (the default "nearest"
 * baseline), with every waypoint event logged: the common start of the tests of a decision. */
typedef struct first_decision {
  intentnav_navigator* nav;
  event_log events;
  intentnav_update_result first; /* the update that applied the first decision */
} first_decision;

/* Prints the test's heading and fills `fx`; returns its navigator, NULL when it could not be
 * created (already reported). */
static intentnav_navigator* start_first_decision(first_decision* fx, const char* heading) {
  printf("%s\n", heading);
  memset(fx, 0, sizeof *fx);
  fx->nav = create_default();
  if (fx->nav == NULL) return NULL;
  g_nav = fx->nav;
  CHECK_OK(fx->nav, intentnav_navigator_set_waypoint_callback(fx->nav, on_waypoint, &fx->events));
  /* Sweep: SWEEPING while turning in place, then DECIDING with the first decision queued. */
  run_sweep(fx->nav);
  CHECK(fx->events.count == 0);
  CHECK_OK(fx->nav, intentnav_navigator_wait_for_decision(fx->nav, 30.0));
  fx->first = blank_result();
  CHECK_OK(fx->nav, intentnav_navigator_update(fx->nav, SWEEP_STEPS + 0.5, &fx->first));
  return fx->nav;
}

static void finish_first_decision(first_decision* fx) {
  intentnav_navigator_destroy(fx->nav);
  fx->nav = NULL;
  g_nav = NULL;
}

#endif /* INTENTNAV_TESTS_CAPI_LOOP_SCENE_H_ */
