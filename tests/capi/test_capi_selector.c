/*
 * C API test of selector plug-ins and the decision loop's diagnostics, in C99 (sees only
 * intentnav.h, links only libintentnav.so). Each test starts a fresh navigator in the box
 * room of capi_loop_scene.h and runs the first decision (the "nearest" baseline), then
 * installs C plug-ins: refused ones, one whose choice is honoured, ones answering garbage
 * (SELECTOR_FAILED and the selector health counters), a slow one (wait timeouts), one that
 * asks for memory images; NULL restoring the baseline, the waypoint callback removed with
 * the current frontier blacklisted, the latency statistics of every module, and selectors
 * loaded by name (intentnav_navigator_load_selector): the C99 test modules reached through
 * INTENTNAV_MODULE_PATH, which ctest sets.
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
#error "test_capi_selector.c is a C99 test of the C API: compile it as C"
#endif
#if !defined(__STDC_VERSION__) || __STDC_VERSION__ < 199901L
#error "test_capi_selector.c needs C99"
#endif

#include "capi_check.h"
#include "capi_inputs.h"
#include "capi_loop_scene.h"

/* Installs `plugin` and runs one requested decision to completion at time `t`. */
static intentnav_status decide_with(intentnav_navigator* nav,
                                    const intentnav_selector_plugin* plugin, double t,
                                    intentnav_update_result* r) {
  CHECK_OK(nav, intentnav_navigator_set_selector(nav, plugin));
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
  return decide(nav, t, r);
}

/* A plug-in without a valid struct_size or a select function is refused. */
static void test_set_selector_refuses_bad_plugins(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_selector_plugin plugin;
  plugin_state st;
  nav = start_first_decision(&fx, "plug-ins: refused plug-ins");
  if (nav == NULL) return;
  memset(&st, 0, sizeof st);
  st.mode = PICK_LAST;
  plugin = make_plugin("last_frontier", &st);
  plugin.struct_size = 0;
  EXPECT_ERROR(nav, intentnav_navigator_set_selector(nav, &plugin), INTENTNAV_ERROR_STRUCT_SIZE);
  plugin.struct_size = (uint32_t)offsetof(intentnav_selector_plugin, wants_images);
  EXPECT_ERROR(nav, intentnav_navigator_set_selector(nav, &plugin), INTENTNAV_ERROR_STRUCT_SIZE);
  plugin = make_plugin("last_frontier", &st);
  plugin.select = NULL;
  EXPECT_ERROR(nav, intentnav_navigator_set_selector(nav, &plugin), INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(st.calls == 0);
  finish_first_decision(&fx);
}

/* A plug-in that picks the LAST frontier is honoured. */
static void test_plugin_choice_honoured(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result r, first;
  intentnav_candidate c;
  intentnav_decision_info info;
  intentnav_selector_plugin plugin;
  plugin_state st;
  size_t count = 0, nearest, last;
  intentnav_status s;
  nav = start_first_decision(&fx, "plug-ins: a plug-in's choice is honoured");
  if (nav == NULL) return;
  first = fx.first;
  memset(&st, 0, sizeof st);
  /* The baseline chose the nearest candidate (test_capi_decision.c checks it). */
  CHECK_OK(nav, intentnav_navigator_get_candidate_count(nav, &count));
  nearest = find_waypoint(nav, count, first.waypoint_x, first.waypoint_y);
  CHECK(nearest < count);
  st.mode = PICK_LAST;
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
  CHECK(fx.events.count == 2 && fx.events.last.kind == INTENTNAV_EVENT_NEW_WAYPOINT);
  CHECK(fx.events.last.x == r.waypoint_x && fx.events.last.y == r.waypoint_y &&
        fx.events.last.decision == r.decision);
  memset(&info, 0, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  CHECK_OK(nav, intentnav_navigator_get_decision(nav, &info));
  CHECK(info.trigger == INTENTNAV_TRIGGER_REQUESTED && info.chosen == (int32_t)last);
  finish_first_decision(&fx);
}

/* Garbage from a plug-in fails the decision, and the health counters say how. */
static void test_plugin_garbage_fails_decision(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result r, before;
  intentnav_candidate c;
  intentnav_decision_info info;
  intentnav_selector_stats sel_before, sel_after;
  intentnav_selector_plugin plugin;
  plugin_state st;
  intentnav_status s;
  nav = start_first_decision(&fx, "plug-ins: garbage answers");
  if (nav == NULL) return;
  memset(&st, 0, sizeof st);
  memset(&info, 0, sizeof info);
  info.struct_size = (uint32_t)sizeof info;
  /* One honoured plug-in decision first: the counters then start from two answered. */
  st.mode = PICK_LAST;
  plugin = make_plugin("last_frontier", &st);
  CHECK_OK(nav, decide_with(nav, &plugin, 13.0, &before));
  CHECK(before.new_decision == 1 && fx.events.count == 2);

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
      CHECK(fx.events.count == 2);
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
  finish_first_decision(&fx);
}

/* A slow plug-in: a zero-timeout wait times out, a long one succeeds. */
static void test_slow_plugin_wait_timeout(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result r;
  intentnav_selector_plugin plugin;
  plugin_state st;
  int events_before;
  nav = start_first_decision(&fx, "plug-ins: a slow plug-in");
  if (nav == NULL) return;
  memset(&st, 0, sizeof st);
  events_before = fx.events.count;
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
  CHECK(fx.events.count == events_before + 1);
  finish_first_decision(&fx);
}

/* A plug-in asking for memory images gets one per candidate. */
static void test_image_plugin_gets_memory_images(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result r;
  intentnav_candidate c;
  intentnav_selector_plugin plugin;
  intentnav_status s;
  nav = start_first_decision(&fx, "plug-ins: memory images for a plug-in that asks");
  if (nav == NULL) return;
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
  finish_first_decision(&fx);
}

/* NULL restores the baseline ("nearest") after a plug-in chose another frontier. */
static void test_null_selector_restores_baseline(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result r, first;
  intentnav_selector_plugin plugin;
  plugin_state st;
  intentnav_status s;
  nav = start_first_decision(&fx, "plug-ins: NULL restores the baseline");
  if (nav == NULL) return;
  first = fx.first;
  memset(&st, 0, sizeof st);
  st.mode = PICK_LAST;
  plugin = make_plugin("last_frontier", &st);
  CHECK_OK(nav, decide_with(nav, &plugin, 13.0, &r));
  CHECK(r.waypoint_x != first.waypoint_x || r.waypoint_y != first.waypoint_y);
  CHECK_OK(nav, intentnav_navigator_set_selector(nav, NULL));
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
  st.calls = 0;
  s = decide(nav, 21.0, &r);
  CHECK_OK(nav, s);
  CHECK(st.calls == 0 && r.new_decision == 1);
  CHECK(r.waypoint_x == first.waypoint_x && r.waypoint_y == first.waypoint_y);
  finish_first_decision(&fx);
}

/* The waypoint callback can be removed; blacklist_current drops the followed frontier. */
static void test_callback_removed_and_blacklist(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result r, first;
  intentnav_status s;
  int events_before;
  nav = start_first_decision(&fx, "waypoint callback removed, current frontier blacklisted");
  if (nav == NULL) return;
  first = fx.first;
  events_before = fx.events.count;
  CHECK_OK(nav, intentnav_navigator_set_waypoint_callback(nav, NULL, NULL));
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 1));
  s = decide(nav, 22.0, &r);
  CHECK_OK(nav, s);
  CHECK(fx.events.count == events_before);
  /* blacklist_current dropped the followed frontier: a different one is chosen now. */
  CHECK(r.new_decision == 1);
  CHECK(r.waypoint_x != first.waypoint_x || r.waypoint_y != first.waypoint_y);
  finish_first_decision(&fx);
}

/* Latency of every module after ten decisions, one of them on a slow plug-in. */
static void test_latency_of_every_module(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result r;
  intentnav_latency lat;
  intentnav_selector_plugin plugin;
  plugin_state st;
  int k;
  nav = start_first_decision(&fx, "latency statistics");
  if (nav == NULL) return;
  memset(&st, 0, sizeof st);
  /* The first decision, the slow one, and eight more. */
  st.mode = SLOW_LAST;
  plugin = make_plugin("slow_plugin", &st);
  CHECK_OK(nav, decide_with(nav, &plugin, 13.0, &r));
  st.mode = PICK_LAST;
  for (k = 0; k < 8; ++k) {
    CHECK_OK(nav, decide_with(nav, &plugin, 14.0 + k, &r));
    CHECK(r.new_decision == 1);
  }
  CHECK(st.calls == 9);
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
  /* A plug-in reports no stages: the selector-stage modules exist and stay empty. */
  CHECK_OK(nav, intentnav_navigator_get_latency(nav, INTENTNAV_LATENCY_SELECTOR_TRANSPORT, &lat));
  CHECK(lat.count == 0);
  EXPECT_ERROR(nav, intentnav_navigator_get_latency(nav, 8, &lat),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_latency(nav, -1, &lat),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_get_latency(nav, 0, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK_OK(nav, intentnav_navigator_get_latency(nav, INTENTNAV_LATENCY_FRONTIERS, &lat));
  lat.struct_size = 8;
  EXPECT_ERROR(nav, intentnav_navigator_get_latency(nav, 0, &lat), INTENTNAV_ERROR_STRUCT_SIZE);
  CHECK(lat.count >= 1); /* unchanged */
  CHECK_OK(nav, intentnav_navigator_reset_latency(nav));
  lat.struct_size = (uint32_t)sizeof lat;
  CHECK_OK(nav, intentnav_navigator_get_latency(nav, INTENTNAV_LATENCY_MAP_UPDATE, &lat));
  CHECK(lat.count == 0);
  finish_first_decision(&fx);
}

/* Selectors by name: baselines, a module, and every refusal leaving the selector as it was. */
static void test_load_selector_by_name(void) {
  first_decision fx;
  intentnav_navigator* nav;
  intentnav_update_result r;
  const char* msg;
  nav = start_first_decision(&fx, "plug-ins: selectors loaded by name");
  if (nav == NULL) return;
  EXPECT_ERROR(nav, intentnav_navigator_load_selector(nav, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_load_selector(nav, "../../x"),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  EXPECT_ERROR(nav, intentnav_navigator_load_selector(nav, "nosuchmodule"),
               INTENTNAV_ERROR_MODULE_NOT_FOUND);
  msg = intentnav_last_error(nav);
  CHECK(strstr(msg, "libintentnav-nosuchmodule.so.") != NULL);
  CHECK(strstr(msg, "INTENTNAV_MODULE_PATH") != NULL);
  EXPECT_ERROR(nav, intentnav_navigator_load_selector(nav, "wrongabi"),
               INTENTNAV_ERROR_MODULE_VERSION);
  /* The refusals changed nothing: the baseline still decides. */
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
  CHECK(decide(nav, 13.0, &r) == INTENTNAV_OK && r.new_decision == 1);
  /* The uniform module decides; then the baseline again, by name. */
  CHECK_OK(nav, intentnav_navigator_load_selector(nav, "uniform"));
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
  CHECK(decide(nav, 14.0, &r) == INTENTNAV_OK && r.new_decision == 1);
  CHECK_OK(nav, intentnav_navigator_load_selector(nav, "nearest"));
  CHECK_OK(nav, intentnav_navigator_request_decision(nav, 0));
  CHECK(decide(nav, 15.0, &r) == INTENTNAV_OK && r.new_decision == 1);
  finish_first_decision(&fx);
}

int main(void) {
  scene_init();

  test_set_selector_refuses_bad_plugins();
  test_plugin_choice_honoured();
  test_plugin_garbage_fails_decision();
  test_slow_plugin_wait_timeout();
  test_image_plugin_gets_memory_images();
  test_null_selector_restores_baseline();
  test_callback_removed_and_blacklist();
  test_latency_of_every_module();
  test_load_selector_by_name();

  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
