/*
 * The simulator's C API with the navigator's, in C99 against the two shared libraries and
 * their installed headers only: an ObjectNav episode is created from (split, house,
 * episode), stepped with known actions whose poses must integrate exactly, rendered into
 * the caller's buffers, and run to its end with the nearest baseline, the waypoint follower
 * and the simulated detector, as a vendor's firmware loop would: sensors in, update, action
 * out, pose back. The result is checked against the simulator's ground truth.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "intentnav/intentnav.h"
#include "intentnav/intentnav_sim.h"

#include "capi_check.h"

#define PI 3.14159265358979323846 /* C99's math.h has no M_PI */
#define W 640
#define H 480
static float g_depth[W * H];
static uint8_t g_rgb[W * H * 3];
static intentnav_detection g_dets[64];

static double wrap(double a) {
  while (a > PI) a -= 2.0 * PI;
  while (a <= -PI) a += 2.0 * PI;
  return a;
}

static intentnav_sim_state state_of(const intentnav_sim_episode* e) {
  intentnav_sim_state s;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  CHECK(intentnav_sim_episode_get_state(e, &s) == INTENTNAV_OK);
  return s;
}

/* Val house 100003 (index 3), episode 1 of 2: a plant about 2 m from the start, the episode
 * the C++ closed-loop test and the wheeled_can sample solve with the nearest baseline. */
static intentnav_sim_episode* make_episode(void) {
  intentnav_sim_episode_config c;
  intentnav_sim_episode* e = NULL;
  intentnav_sim_episode_config_init(&c);
  c.house_index = 3;
  c.episode_index = 1;
  c.episodes_per_house = 2;
  if (intentnav_sim_episode_create(&c, INTENTNAV_API_VERSION, &e) != INTENTNAV_OK)
    fprintf(stderr, "episode_create: %s\n", intentnav_sim_last_error());
  CHECK(e != NULL);
  return e;
}

static void test_config_and_bad_input(void) {
  intentnav_sim_episode_config c;
  intentnav_sim_episode* e = NULL;
  intentnav_sim_frame f;
  size_t n = 0;
  CHECK(intentnav_sim_version() == INTENTNAV_VERSION_NUMBER);
  intentnav_sim_episode_config_init(&c);
  CHECK(c.struct_size == sizeof c && strcmp(c.split, "val") == 0);
  CHECK(c.width == W && c.height == H && c.episodes_per_house == 5);
  c.split = "holdout";
  CHECK(intentnav_sim_episode_create(&c, INTENTNAV_API_VERSION, &e) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_sim_last_error(), "holdout") != NULL);
  intentnav_sim_episode_config_init(&c);
  c.house_index = 100; /* val has 100 houses */
  CHECK(intentnav_sim_episode_create(&c, INTENTNAV_API_VERSION, &e) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  intentnav_sim_episode_config_init(&c);
  c.episode_index = 5;
  CHECK(intentnav_sim_episode_create(&c, INTENTNAV_API_VERSION, &e) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  intentnav_sim_episode_config_init(&c);
  c.width = 4;
  CHECK(intentnav_sim_episode_create(&c, INTENTNAV_API_VERSION, &e) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  intentnav_sim_episode_config_init(&c);
  c.struct_size = 8;
  CHECK(intentnav_sim_episode_create(&c, INTENTNAV_API_VERSION, &e) == INTENTNAV_ERROR_STRUCT_SIZE);
  intentnav_sim_episode_config_init(&c);
  CHECK(intentnav_sim_episode_create(&c, INTENTNAV_API_VERSION + 10000, &e) ==
        INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK(intentnav_sim_episode_create(NULL, INTENTNAV_API_VERSION, &e) ==
        INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(e == NULL);
  intentnav_sim_episode_destroy(NULL);

  e = make_episode();
  if (e == NULL) return;
  CHECK(intentnav_sim_episode_get_detections(e, g_dets, 64, &n) == INTENTNAV_ERROR_NOT_READY);
  memset(&f, 0, sizeof f);
  f.struct_size = sizeof f;
  f.depth = g_depth;
  f.depth_size = sizeof g_depth - 1;
  CHECK(intentnav_sim_episode_render(e, &f) == INTENTNAV_ERROR_BUFFER_TOO_SMALL);
  f.depth_size = sizeof g_depth;
  f.rgb = g_rgb;
  f.rgb_size = 100;
  CHECK(intentnav_sim_episode_render(e, &f) == INTENTNAV_ERROR_BUFFER_TOO_SMALL);
  CHECK(intentnav_sim_episode_step(e, 9) == INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(intentnav_sim_episode_step_velocity(e, 0.1, 0, 0, 0.0) == INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(intentnav_sim_episode_step_velocity(e, NAN, 0, 0, 1.0) == INTENTNAV_ERROR_NON_FINITE);
  CHECK(state_of(e).actions == 0);
  intentnav_sim_episode_destroy(e);
}

/* Known actions from the start: the pose the simulator reports is the exact integration of
 * the action space (turns of 30 degrees, 0.25 m forward moves unless blocked, a velocity
 * turn at 0.5 rad/s for 1 s), and the path length it scores is the one walked. */
static void test_pose_integration(void) {
  intentnav_sim_episode* e = make_episode();
  intentnav_sim_episode_info info;
  intentnav_sim_state s, before;
  intentnav_sim_metrics m;
  intentnav_sim_frame f;
  double x, y, yaw, walked = 0.0;
  int i;
  if (e == NULL) return;
  memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  CHECK(intentnav_sim_episode_get_info(e, &info) == INTENTNAV_OK);
  CHECK(info.house_seed == 100003 && strcmp(info.goal, "plant") == 0);
  CHECK(strstr(info.episode_id, "house_100003") != NULL);
  CHECK(info.width == W && info.height == H && info.max_actions == 500);
  CHECK(fabs(info.forward_step - 0.25) < 1e-12 && fabs(info.turn_angle - PI / 6) < 1e-12);
  CHECK(info.geodesic_distance > 1.5 && info.geodesic_distance < 6.0);
  CHECK(fabs(info.fx - 0.5 * W / tan(0.5 * 79.0 * PI / 180.0)) < 1e-9);
  s = state_of(e);
  CHECK(s.x == info.start_x && s.y == info.start_y && s.yaw == info.start_yaw);
  x = s.x;
  y = s.y;
  yaw = s.yaw;
  for (i = 0; i < 12; ++i) {
    const int32_t a = i < 3 ? INTENTNAV_ACTION_TURN_LEFT
                            : (i < 9 ? INTENTNAV_ACTION_MOVE_FORWARD : INTENTNAV_ACTION_TURN_RIGHT);
    before = state_of(e);
    CHECK(intentnav_sim_episode_step(e, a) == INTENTNAV_OK);
    s = state_of(e);
    if (a == INTENTNAV_ACTION_TURN_LEFT) yaw = wrap(yaw + PI / 6);
    if (a == INTENTNAV_ACTION_TURN_RIGHT) yaw = wrap(yaw - PI / 6);
    if (a == INTENTNAV_ACTION_MOVE_FORWARD && !s.collided) {
      x += 0.25 * cos(yaw);
      y += 0.25 * sin(yaw);
      walked += 0.25;
    }
    CHECK(fabs(s.x - x) < 1e-9 && fabs(s.y - y) < 1e-9 && fabs(wrap(s.yaw - yaw)) < 1e-9);
    CHECK(s.actions == i + 1 && !s.done);
    CHECK(fabs(s.time - (i + 1) * info.step_seconds) < 1e-9);
    if (s.collided) CHECK(s.x == before.x && s.y == before.y);
  }
  CHECK(walked > 0.0); /* the start faces some free space within three turns */
  CHECK(intentnav_sim_episode_step_velocity(e, 0.0, 0.0, 0.5, 1.0) == INTENTNAV_OK);
  s = state_of(e);
  CHECK(fabs(wrap(s.yaw - (yaw + 0.5))) < 1e-9 && fabs(s.x - x) < 1e-9 && fabs(s.y - y) < 1e-9);
  memset(&f, 0, sizeof f);
  f.struct_size = sizeof f;
  f.depth = g_depth;
  f.depth_size = sizeof g_depth;
  CHECK(intentnav_sim_episode_render(e, &f) == INTENTNAV_OK);
  CHECK(fabs(f.camera_position[0] - s.x) < 1e-9 && fabs(f.camera_position[2] - 0.88) < 1e-9);
  CHECK(g_depth[(H / 2) * W + W / 2] >= 0.5f && g_depth[(H / 2) * W + W / 2] <= 5.0f);
  CHECK(g_depth[(H - 1) * W + W / 2] < 2.0f); /* the bottom row sees the floor close by */
  memset(&m, 0, sizeof m);
  m.struct_size = sizeof m;
  CHECK(intentnav_sim_episode_get_metrics(e, &m) == INTENTNAV_OK);
  CHECK(fabs(m.path_length - walked) < 1e-9);
  CHECK(m.actions == 13 && !m.called_stop && !m.success && m.spl == 0.0);
  CHECK(fabs(m.geodesic_start - info.geodesic_distance) < 0.1);
  CHECK(intentnav_sim_episode_step(e, INTENTNAV_ACTION_STOP) == INTENTNAV_OK);
  CHECK(state_of(e).done);
  CHECK(intentnav_sim_episode_step(e, INTENTNAV_ACTION_MOVE_FORWARD) == INTENTNAV_ERROR_NOT_READY);
  CHECK(intentnav_sim_episode_get_metrics(e, &m) == INTENTNAV_OK);
  CHECK(m.called_stop && m.actions == 14);
  intentnav_sim_episode_destroy(e);
}

/* One sensor cycle: render at the true pose, push pose, depth (with the rendered camera
 * pose), RGB and the detections at the sim time. */
/* The budget is sim time: a 50 Hz velocity loop is not over after 500 ticks (10 s), but after
 * max_actions * step_seconds (125 s), as 500 discrete actions are. */
static void test_time_budget(void) {
  intentnav_sim_episode* e = make_episode();
  intentnav_sim_episode_info info;
  intentnav_sim_state s;
  int i;
  if (e == NULL) return;
  memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  CHECK(intentnav_sim_episode_get_info(e, &info) == INTENTNAV_OK);
  for (i = 0; i < 600; ++i)
    CHECK(intentnav_sim_episode_step_velocity(e, 0, 0, 0.3, 0.02) == INTENTNAV_OK);
  s = state_of(e);
  CHECK(s.actions == 600 && !s.done && fabs(s.time - 12.0) < 1e-9);
  for (i = 0; i < 11; ++i)
    CHECK(intentnav_sim_episode_step_velocity(e, 0, 0, 0.3, 10.0) == INTENTNAV_OK);
  CHECK(!state_of(e).done); /* 122 s */
  CHECK(intentnav_sim_episode_step_velocity(e, 0, 0, 0.3, 3.0) == INTENTNAV_OK);
  s = state_of(e);
  CHECK(s.done && fabs(s.time - info.max_actions * info.step_seconds) < 1e-9);
  CHECK(intentnav_sim_episode_step_velocity(e, 0, 0, 0.3, 0.02) == INTENTNAV_ERROR_NOT_READY);
  intentnav_sim_episode_destroy(e);
  /* 500 discrete actions: the same 125 s. */
  e = make_episode();
  if (e == NULL) return;
  for (i = 0; i < 499; ++i)
    CHECK(intentnav_sim_episode_step(e, INTENTNAV_ACTION_TURN_LEFT) == INTENTNAV_OK);
  CHECK(!state_of(e).done);
  CHECK(intentnav_sim_episode_step(e, INTENTNAV_ACTION_TURN_LEFT) == INTENTNAV_OK);
  CHECK(state_of(e).done && state_of(e).actions == 500);
  intentnav_sim_episode_destroy(e);
}

static void feed(intentnav_navigator* nav, intentnav_sim_episode* e, const intentnav_sim_state* s,
                 const intentnav_sim_episode_info* info) {
  intentnav_sim_frame f;
  intentnav_pose p;
  intentnav_depth_frame d;
  intentnav_rgb_frame r;
  size_t n = 0;
  memset(&f, 0, sizeof f);
  f.struct_size = sizeof f;
  f.depth = g_depth;
  f.depth_size = sizeof g_depth;
  f.rgb = g_rgb;
  f.rgb_size = sizeof g_rgb;
  CHECK(intentnav_sim_episode_render(e, &f) == INTENTNAV_OK);
  memset(&p, 0, sizeof p);
  p.struct_size = sizeof p;
  p.stamp = f.stamp;
  p.position[0] = s->x;
  p.position[1] = s->y;
  p.orientation[0] = cos(0.5 * s->yaw);
  p.orientation[3] = sin(0.5 * s->yaw);
  CHECK(intentnav_navigator_push_pose(nav, &p) == INTENTNAV_OK);
  memset(&d, 0, sizeof d);
  d.struct_size = sizeof d;
  d.stamp = f.stamp;
  d.data = g_depth;
  d.width = W;
  d.height = H;
  d.encoding = INTENTNAV_DEPTH_FLOAT32_M;
  d.fx = info->fx;
  d.fy = info->fy;
  d.cx = info->cx;
  d.cy = info->cy;
  d.has_camera_pose = 1;
  memcpy(d.camera_position, f.camera_position, sizeof d.camera_position);
  memcpy(d.camera_orientation, f.camera_orientation, sizeof d.camera_orientation);
  d.data_size = sizeof g_depth;
  CHECK(intentnav_navigator_push_depth(nav, &d) == INTENTNAV_OK);
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.stamp = f.stamp;
  r.data = g_rgb;
  r.width = W;
  r.height = H;
  r.encoding = INTENTNAV_PIXEL_RGB8;
  r.data_size = sizeof g_rgb;
  CHECK(intentnav_navigator_push_rgb(nav, &r) == INTENTNAV_OK);
  g_dets[0].struct_size = sizeof g_dets[0];
  CHECK(intentnav_sim_episode_get_detections(e, g_dets, 64, &n) == INTENTNAV_OK);
  CHECK(n == f.detection_count);
  CHECK(intentnav_navigator_push_detections(nav, f.stamp, n > 0 ? g_dets : NULL, n) ==
        INTENTNAV_OK);
}

static void test_episode_with_the_nearest_baseline(void) {
  intentnav_navigator* nav = NULL;
  intentnav_follower* follower = NULL;
  intentnav_sim_episode* e = make_episode();
  intentnav_sim_episode_info info;
  intentnav_sim_state s;
  intentnav_sim_metrics m;
  intentnav_update_result u;
  intentnav_follower_info fi;
  int32_t action = INTENTNAV_ACTION_STOP, last_state = INTENTNAV_STATE_IDLE;
  if (e == NULL) return;
  memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  CHECK(intentnav_sim_episode_get_info(e, &info) == INTENTNAV_OK);
  CHECK_OK(NULL, intentnav_navigator_create_from_file(INTENTNAV_CONFIG_DIR "/habitat_sim.yaml",
                                                      INTENTNAV_API_VERSION, &nav));
  if (nav == NULL) return;
  CHECK_OK(nav, intentnav_navigator_load_selector(nav, "nearest"));
  CHECK_OK(nav, intentnav_navigator_set_goal(nav, info.goal));
  CHECK_OK(nav, intentnav_follower_create(nav, NULL, &follower));
  for (s = state_of(e); !s.done; s = state_of(e)) {
    feed(nav, e, &s, &info);
    memset(&u, 0, sizeof u);
    u.struct_size = sizeof u;
    CHECK(intentnav_navigator_update(nav, s.time, &u) == INTENTNAV_OK);
    CHECK(intentnav_navigator_wait_for_decision(nav, 10.0) == INTENTNAV_OK);
    CHECK(intentnav_navigator_update(nav, s.time, &u) == INTENTNAV_OK);
    CHECK(intentnav_follower_next_action(follower, &u, s.x, s.y, s.yaw, &action, NULL) ==
          INTENTNAV_OK);
    memset(&fi, 0, sizeof fi);
    fi.struct_size = sizeof fi;
    CHECK(intentnav_follower_get_info(follower, &fi) == INTENTNAV_OK);
    if (fi.wants_new_decision) CHECK(intentnav_navigator_request_decision(nav, 1) == INTENTNAV_OK);
    last_state = u.state;
    if (u.state == INTENTNAV_STATE_STOP || u.state == INTENTNAV_STATE_EXHAUSTED)
      action = INTENTNAV_ACTION_STOP;
    if (intentnav_sim_episode_step(e, action) != INTENTNAV_OK) {
      CHECK(0);
      break;
    }
    if (g_failed > 0) break;
  }
  memset(&m, 0, sizeof m);
  m.struct_size = sizeof m;
  CHECK(intentnav_sim_episode_get_metrics(e, &m) == INTENTNAV_OK);
  printf("episode %s (%s): %d actions, success %d, SPL %.3f, %.2f m from a view point\n",
         info.episode_id, info.goal, (int)m.actions, (int)m.success, m.spl,
         m.final_view_point_distance);
  CHECK(last_state == INTENTNAV_STATE_STOP);
  CHECK(m.called_stop);
  /* The simulator's truth: success is STOP within 0.1 m of a goal view point. */
  CHECK(m.success == (m.final_view_point_distance <= 0.1));
  CHECK(m.success);
  CHECK(m.spl > 0.0 && m.spl <= 1.0 && m.path_length >= info.geodesic_distance - 0.3);
  CHECK(m.actions < info.max_actions);
  intentnav_follower_destroy(follower);
  intentnav_navigator_destroy(nav);
  intentnav_sim_episode_destroy(e);
}

int main(void) {
  const char* verbose = getenv("CAPI_TEST_VERBOSE");
  g_verbose = verbose != NULL && verbose[0] != '\0' && verbose[0] != '0';
  test_config_and_bad_input();
  test_pose_integration();
  test_time_budget();
  test_episode_with_the_nearest_baseline();
  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
