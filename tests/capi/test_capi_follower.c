/*
 * C API test of the waypoint follower, in C99 (sees only intentnav.h, links only
 * libintentnav.so): its options and their validation, the action and velocity it gives
 * while idle, sweeping and navigating the box room of capi_loop_scene.h, and every bad
 * input recorded on the navigator with the outputs and the follower's state unchanged.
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
#error "test_capi_follower.c is a C99 test of the C API: compile it as C"
#endif
#if !defined(__STDC_VERSION__) || __STDC_VERSION__ < 199901L
#error "test_capi_follower.c needs C99"
#endif

#include "capi_check.h"
#include "capi_inputs.h"
#include "capi_loop_scene.h"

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
  scene_init();

  test_follower();

  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
