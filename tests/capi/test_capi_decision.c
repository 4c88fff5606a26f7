/*
 * C API test of a decision and its products, in C99 (sees only intentnav.h, links only
 * libintentnav.so). Each test starts a fresh navigator in the box room of
 * capi_loop_scene.h, runs the sweep and the first decision (the "nearest" baseline), then
 * checks one product: the waypoint and its event, the candidates, the prompt, the BEV,
 * the candidates' memory images, the path to the waypoint; and that errors leave the loop
 * alone and reset starts a new episode. Plug-ins are tested in test_capi_selector.c.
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
#error "test_capi_decision.c is a C99 test of the C API: compile it as C"
#endif
#if !defined(__STDC_VERSION__) || __STDC_VERSION__ < 199901L
#error "test_capi_decision.c needs C99"
#endif

#include "capi_check.h"
#include "capi_inputs.h"
#include "capi_loop_scene.h"

/* The update that applies the first decision: a waypoint to a frontier, and its event. */
static void test_first_decision_waypoint_and_event(void) {
  first_decision fx;
  intentnav_update_result first;
  if (start_first_decision(&fx, "first decision: the waypoint and its event") == NULL) return;
  first = fx.first;
  CHECK(first.state == INTENTNAV_STATE_NAVIGATING);
  CHECK(first.has_waypoint == 1 && first.is_target == 0);
  CHECK(first.new_decision == 1 && first.decision >= 1);
  CHECK(first.trigger == INTENTNAV_TRIGGER_NONE);
  CHECK(first.candidate_count >= 2);
  CHECK(inside_scene(first.waypoint_x, first.waypoint_y));
  CHECK(sq(first.waypoint_x) + sq(first.waypoint_y) > sq(0.7));
  /* The waypoint event: on this thread, before update returned, with the same waypoint. */
  CHECK(fx.events.count == 1);
  CHECK(fx.events.last.struct_size == sizeof fx.events.last);
  CHECK(fx.events.last.kind == INTENTNAV_EVENT_NEW_WAYPOINT);
  CHECK(fx.events.last.x == first.waypoint_x && fx.events.last.y == first.waypoint_y);
  CHECK(fx.events.last.decision == first.decision && fx.events.last.is_target == 0);
  CHECK(fx.events.last.stamp == SWEEP_STEPS + 0.5);
  finish_first_decision(&fx);
}

/* The first decision's record and candidates: frontiers beyond the doorways, in the crop,
 * probabilities summing to 1, the nearest chosen; out-of-range indices and older structs. */
static void test_decision_candidates(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result first;
  intentnav_candidate c, cands[32];
  intentnav_decision_info info;
  intentnav_window_info local;
  size_t count = 0, n, i, chosen = 0, nearest = 0;
  int32_t chosen_count = 0;
  double sum = 0.0;
  nav = start_first_decision(&fx, "first decision: record and candidates");
  if (nav == NULL) return;
  first = fx.first;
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
  finish_first_decision(&fx);
}

/* The prompt: size query, too small, then the text. */
static void test_prompt_size_query_and_text(void) {
  first_decision fx;
  intentnav_navigator* nav;
  char* prompt;
  char small_text[8];
  size_t length = 0;
  nav = start_first_decision(&fx, "first decision: prompt");
  if (nav == NULL) return;
  prompt = (char*)malloc(65536);
  if (prompt == NULL) return;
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
  free(prompt);
  finish_first_decision(&fx);
}

/* The BEV: 448 x 448 RGB, the agent a red arrow at the window's agent cell. */
static void test_bev_render_and_png(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_window_info local;
  uint8_t *bev, *bev_ids;
  size_t i;
  int32_t w = 0, h = 0;
  FILE* png;
  nav = start_first_decision(&fx, "first decision: BEV");
  if (nav == NULL) return;
  bev = (uint8_t*)malloc(448 * 448 * 3);
  bev_ids = (uint8_t*)malloc(448 * 448 * 3);
  if (bev == NULL || bev_ids == NULL) return;
  local.struct_size = (uint32_t)sizeof local;
  CHECK_OK(nav, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &local));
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
  free(bev);
  free(bev_ids);
  finish_first_decision(&fx);
}

/* Memory images: the RGB frame (RGB8 200, 100, 50) in which each frontier was first seen. */
static void test_candidate_memory_images(void) {
  first_decision fx;
  intentnav_navigator* nav;
  uint8_t* image;
  size_t count = 0, n;
  int32_t w = 0, h = 0;
  nav = start_first_decision(&fx, "first decision: candidate memory images");
  if (nav == NULL) return;
  image = (uint8_t*)malloc(1024 * 1024 * 3);
  if (image == NULL) return;
  CHECK_OK(nav, intentnav_navigator_get_candidate_count(nav, &count));
  n = count < 32 ? count : 32;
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
  free(image);
  finish_first_decision(&fx);
}

/* Path to the waypoint: size query, too small, then the points (agent first, 8-connected). */
static void test_path_to_waypoint(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result first;
  size_t count = 0, i, points = 0;
  double xy[2 * 4096];
  nav = start_first_decision(&fx, "first decision: path to the waypoint");
  if (nav == NULL) return;
  first = fx.first;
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
  finish_first_decision(&fx);
}

/* Errors leave the loop state alone: the next update still follows the same waypoint. */
static void test_errors_leave_loop_state(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result first, before;
  nav = start_first_decision(&fx, "first decision: errors leave the loop state alone");
  if (nav == NULL) return;
  first = fx.first;
  EXPECT_ERROR(nav, intentnav_navigator_set_goal(nav, "unicorn"), INTENTNAV_ERROR_UNKNOWN_CATEGORY);
  before = blank_result();
  CHECK_OK(nav, intentnav_navigator_update(nav, SWEEP_STEPS + 0.75, &before));
  CHECK(before.state == INTENTNAV_STATE_NAVIGATING && before.new_decision == 0);
  CHECK(before.decision == first.decision && before.waypoint_x == first.waypoint_x &&
        before.waypoint_y == first.waypoint_y);
  finish_first_decision(&fx);
}

/* Reset: a new episode in a new place. */
static void test_reset_starts_new_episode(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result r;
  intentnav_window_info local;
  size_t count = 0;
  nav = start_first_decision(&fx, "reset after a decision");
  if (nav == NULL) return;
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
  finish_first_decision(&fx);
}

int main(void) {
  scene_init();

  test_first_decision_waypoint_and_event();
  test_decision_candidates();
  test_prompt_size_query_and_text();
  test_bev_render_and_png();
  test_candidate_memory_images();
  test_path_to_waypoint();
  test_errors_leave_loop_state();
  test_reset_starts_new_episode();

  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
