/*
 * C API test of the decision loop's contract, in C99: it sees only intentnav.h and links
 * only libintentnav.so (the map and frontier entry points are covered by test_capi.c).
 *
 * In the box room of capi_loop_scene.h: the pinned values, every entry point with a NULL
 * navigator or follower, ingest (RGB, detections), the goal and every getter before the
 * first decision, with the exact status expected for every documented bad input and the
 * outputs unchanged after each error; callbacks that call back into the navigator, and
 * destruction with a selection in flight. The first decision and its products are tested in
 * test_capi_decision.c, selector plug-ins and latency in test_capi_selector.c, the waypoint
 * follower in test_capi_follower.c.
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
#include "capi_inputs.h"
#include "capi_loop_scene.h"

/* ------------------------------------------------------------------ tests ------------- */

static void test_version_and_status(void) {
  printf("version and new status codes\n");
  /* The decision loop is part of the API since 0.2. */
  CHECK(INTENTNAV_VERSION_MAJOR == 1);
  CHECK(intentnav_version() == INTENTNAV_VERSION_NUMBER);
  CHECK(INTENTNAV_ERROR_UNKNOWN_CATEGORY == 19 && INTENTNAV_ERROR_TIMEOUT == 20 &&
        INTENTNAV_ERROR_SELECTOR_FAILED == 21);
  CHECK(strcmp(intentnav_status_name(INTENTNAV_ERROR_UNKNOWN_CATEGORY), "UNKNOWN_CATEGORY") == 0);
  CHECK(strcmp(intentnav_status_name(INTENTNAV_ERROR_TIMEOUT), "TIMEOUT") == 0);
  CHECK(strcmp(intentnav_status_name(INTENTNAV_ERROR_SELECTOR_FAILED), "SELECTOR_FAILED") == 0);
  CHECK(strcmp(intentnav_status_name((intentnav_status)26), "UNKNOWN_STATUS") == 0);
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

int main(void) {
  scene_init();

  test_version_and_status();
  test_null_navigator();
  test_before_decision();
  test_reentrant_callbacks();
  test_destroy_in_flight();

  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
