/*
 * libintentnav-sim-dds through its C API alone (C99): the simulated ROS 2 and Unitree robots
 * against libintentnav-dds's objects over loopback DDS, on an episode of libintentnav-sim.
 * Ground truth: the simulator's own pose (intentnav_sim_episode_get_state) and the analytic
 * motion of a pure rotation (yaw advances by wz * duration exactly, the position not at all);
 * bad input: specific statuses, state unchanged.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "intentnav/intentnav_dds.h"
#include "intentnav/intentnav_sim.h"
#include "intentnav/intentnav_sim_dds.h"

#include "capi_check.h"
#include "dds/capi_dds_util.h"

enum { kRos2Domain = 195, kUnitreeDomain = 196 };

static intentnav_sim_episode* make_episode(int32_t profile) {
  intentnav_sim_episode_config c;
  intentnav_sim_episode* e = NULL;
  intentnav_sim_episode_config_init(&c);
  c.house_index = 0;
  c.episode_index = 1;
  c.width = 64;
  c.height = 48;
  c.motion_profile = profile;
  CHECK(intentnav_sim_episode_create(&c, INTENTNAV_API_VERSION, &e) == INTENTNAV_OK);
  return e;
}

static intentnav_sim_state state_of(const intentnav_sim_episode* e) {
  intentnav_sim_state s;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  CHECK(intentnav_sim_episode_get_state(e, &s) == INTENTNAV_OK);
  return s;
}

static double angle_diff(double a, double b) { return remainder(a - b, 6.283185307179586); }

static void expect_error(const char* needle) {
  const char* e = intentnav_sim_dds_last_error();
  if (strstr(e, needle) == NULL) fprintf(stderr, "    '%s' not in '%s'\n", needle, e);
  CHECK(strstr(e, needle) != NULL);
}

static void test_config_errors(void) {
  intentnav_sim_episode* e = make_episode(INTENTNAV_SIM_WHEELED);
  intentnav_sim_ros2_robot_config rc;
  intentnav_sim_unitree_robot_config uc;
  intentnav_sim_ros2_robot* r = NULL;
  intentnav_sim_unitree_robot* u = NULL;
  if (e == NULL) return;
  CHECK(intentnav_sim_dds_version() == INTENTNAV_VERSION_NUMBER);
  intentnav_sim_ros2_robot_config_init(&rc);
  CHECK(rc.struct_size == sizeof rc && strcmp(rc.waypoint_topic, "/way_point") == 0);
  CHECK(strcmp(rc.odometry_topic, "/state_estimation") == 0 && rc.spin_without_waypoint == 1);
  intentnav_sim_ros2_robot_config_init(NULL); /* ignored */
  loopback(&rc.domain, kRos2Domain);
  CHECK(intentnav_sim_ros2_robot_create(NULL, e, INTENTNAV_API_VERSION, &r) ==
        INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(intentnav_sim_ros2_robot_create(&rc, NULL, INTENTNAV_API_VERSION, &r) ==
        INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(intentnav_sim_ros2_robot_create(&rc, e, INTENTNAV_API_VERSION + 10000, &r) ==
        INTENTNAV_ERROR_VERSION_MISMATCH);
  rc.struct_size = 8;
  CHECK(intentnav_sim_ros2_robot_create(&rc, e, INTENTNAV_API_VERSION, &r) ==
        INTENTNAV_ERROR_STRUCT_SIZE);
  rc.struct_size = sizeof rc;
  rc.waypoint_topic = "way point";
  CHECK(intentnav_sim_ros2_robot_create(&rc, e, INTENTNAV_API_VERSION, &r) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_error("waypoint_topic");
  rc.waypoint_topic = "/way_point";
  rc.max_speed = 0.0;
  CHECK(intentnav_sim_ros2_robot_create(&rc, e, INTENTNAV_API_VERSION, &r) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_error("max_speed");
  rc.max_speed = NAN;
  CHECK(intentnav_sim_ros2_robot_create(&rc, e, INTENTNAV_API_VERSION, &r) ==
        INTENTNAV_ERROR_NON_FINITE);
  rc.max_speed = 0.5;
  rc.frame_id = "";
  CHECK(intentnav_sim_ros2_robot_create(&rc, e, INTENTNAV_API_VERSION, &r) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_error("frame_id");
  CHECK(r == NULL);

  intentnav_sim_unitree_robot_config_init(&uc);
  CHECK(uc.robot == INTENTNAV_UNITREE_GO2 && strcmp(uc.service, "sport") == 0);
  loopback(&uc.domain, kUnitreeDomain);
  uc.robot = 7;
  CHECK(intentnav_sim_unitree_robot_create(&uc, e, INTENTNAV_API_VERSION, &u) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_error("robot");
  uc.robot = INTENTNAV_UNITREE_G1;
  uc.go2_move_hold = -1.0;
  CHECK(intentnav_sim_unitree_robot_create(&uc, e, INTENTNAV_API_VERSION, &u) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_error("go2_move_hold");
  uc.go2_move_hold = 0.5;
  uc.service = "bad service";
  CHECK(intentnav_sim_unitree_robot_create(&uc, e, INTENTNAV_API_VERSION, &u) ==
        INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(u == NULL);
  CHECK(intentnav_sim_ros2_robot_tick(NULL, 1.0) == INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(intentnav_sim_unitree_robot_tick(NULL, 1.0) == INTENTNAV_ERROR_NULL_ARGUMENT);
  intentnav_sim_ros2_robot_destroy(NULL);
  intentnav_sim_unitree_robot_destroy(NULL);
  intentnav_sim_episode_destroy(e);
}

/* Waits for the odometry stamped `stamp`; returns its sample. */
static intentnav_ros2_odometry_sample odometry_at(intentnav_ros2_odometry* o, double stamp) {
  intentnav_ros2_odometry_sample s;
  const double deadline = monotonic() + 5.0;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  while (monotonic() < deadline) {
    (void)intentnav_ros2_odometry_poll(o, NULL);
    if (intentnav_ros2_odometry_get_latest(o, &s) == INTENTNAV_OK && s.stamp >= stamp - 1e-9) break;
    sleep_s(0.0005);
  }
  CHECK(fabs(s.stamp - stamp) < 1e-6);
  return s;
}

static intentnav_sim_ros2_robot_status ros2_status(const intentnav_sim_ros2_robot* r) {
  intentnav_sim_ros2_robot_status s;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  CHECK(intentnav_sim_ros2_robot_get_status(r, &s) == INTENTNAV_OK);
  return s;
}

static void test_ros2_robot(void) {
  intentnav_sim_episode* e = make_episode(INTENTNAV_SIM_WHEELED);
  intentnav_ros2_waypoints_config wc;
  intentnav_ros2_odometry_config oc;
  intentnav_sim_ros2_robot_config rc;
  intentnav_ros2_waypoints* w = NULL;
  intentnav_ros2_odometry* o = NULL;
  intentnav_sim_ros2_robot* r = NULL;
  intentnav_ros2_odometry_sample os;
  intentnav_sim_state s0, s1, s;
  double t = 1.0, start_x, start_y;
  int i;
  if (e == NULL) return;
  /* A place known to be free: the start, left by two forward steps that were not blocked. */
  s0 = state_of(e);
  start_x = s0.x;
  start_y = s0.y;
  CHECK(intentnav_sim_episode_step(e, INTENTNAV_ACTION_MOVE_FORWARD) == INTENTNAV_OK);
  CHECK(!state_of(e).collided);
  CHECK(intentnav_sim_episode_step(e, INTENTNAV_ACTION_MOVE_FORWARD) == INTENTNAV_OK);
  CHECK(!state_of(e).collided);
  intentnav_ros2_waypoints_config_init(&wc);
  loopback(&wc.domain, kRos2Domain);
  intentnav_ros2_odometry_config_init(&oc);
  loopback(&oc.domain, kRos2Domain);
  CHECK(intentnav_ros2_waypoints_create(&wc, INTENTNAV_API_VERSION, &w) == INTENTNAV_OK);
  CHECK(intentnav_ros2_odometry_create(&oc, INTENTNAV_API_VERSION, &o) == INTENTNAV_OK);
  intentnav_sim_ros2_robot_config_init(&rc);
  loopback(&rc.domain, kRos2Domain); /* the same settings: it joins the adapters' domain */
  CHECK(intentnav_sim_ros2_robot_create(&rc, e, INTENTNAV_API_VERSION, &r) == INTENTNAV_OK);
  if (w == NULL || o == NULL || r == NULL) goto done;
  CHECK(intentnav_sim_ros2_robot_wait_for_peers(r, 10.0) == INTENTNAV_OK);
  CHECK(intentnav_sim_ros2_robot_wait_for_peers(r, -1.0) == INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(intentnav_sim_ros2_robot_wait_for_waypoints(r, 1, NAN) == INTENTNAV_ERROR_NON_FINITE);
  CHECK(intentnav_sim_ros2_robot_wait_for_waypoints(r, 1, 0.0) == INTENTNAV_ERROR_TIMEOUT);

  /* First tick: no motion, the odometry is the simulator's pose. */
  s0 = state_of(e);
  CHECK(intentnav_sim_ros2_robot_tick(r, t) == INTENTNAV_OK);
  os = odometry_at(o, t);
  CHECK(os.position[0] == s0.x && os.position[1] == s0.y &&
        fabs(angle_diff(os.yaw, s0.yaw)) < 1e-9);
  CHECK(strcmp(os.frame_id, "map") == 0 && strcmp(os.child_frame_id, "sensor") == 0);
  CHECK(state_of(e).actions == s0.actions);
  /* Bad clocks change nothing. */
  CHECK(intentnav_sim_ros2_robot_tick(r, NAN) == INTENTNAV_ERROR_NON_FINITE);
  CHECK(intentnav_sim_ros2_robot_tick(r, 0.5) == INTENTNAV_ERROR_TIME_BACKWARDS);
  CHECK(state_of(e).actions == s0.actions && ros2_status(r).last_tick == t);

  /* No waypoint yet: it turns in place at max_turn_rate / 2 (the navigator's sweep). */
  t += 0.2;
  CHECK(intentnav_sim_ros2_robot_tick(r, t) == INTENTNAV_OK);
  s1 = state_of(e);
  CHECK(s1.x == s0.x && s1.y == s0.y);
  CHECK(fabs(angle_diff(s1.yaw, s0.yaw) - 0.5 * rc.max_turn_rate * 0.2) < 1e-9);
  os = odometry_at(o, t);
  CHECK(fabs(angle_diff(os.yaw, s1.yaw)) < 1e-9);

  /* A waypoint at the start, 0.5 m back: the robot drives there and stops. */
  CHECK(intentnav_ros2_waypoints_publish(w, start_x, start_y, 0.0, t) == INTENTNAV_OK);
  CHECK(intentnav_sim_ros2_robot_wait_for_waypoints(r, 1, 5.0) == INTENTNAV_OK);
  for (i = 0; i < 100; ++i) {
    t += 0.2;
    CHECK(intentnav_sim_ros2_robot_tick(r, t) == INTENTNAV_OK);
  }
  s = state_of(e);
  printf("ros2 robot: %.3f m from the waypoint after 20 s\n", hypot(s.x - start_x, s.y - start_y));
  CHECK(hypot(s.x - start_x, s.y - start_y) <= rc.arrive_distance + 0.02);
  CHECK(ros2_status(r).waypoints_received == 1 && ros2_status(r).has_waypoint == 1);
  CHECK(ros2_status(r).waypoint_x == start_x && ros2_status(r).waypoint_y == start_y);

  /* Target reached ends the drive. */
  CHECK(intentnav_ros2_waypoints_publish_target_reached(w, start_x, start_y, 0.0, t) ==
        INTENTNAV_OK);
  for (i = 0; i < 5000 && ros2_status(r).target_reached_received == 0; ++i) {
    t += 0.2;
    CHECK(intentnav_sim_ros2_robot_tick(r, t) == INTENTNAV_OK);
    sleep_s(0.001);
  }
  CHECK(ros2_status(r).target_reached_received == 1 && ros2_status(r).has_waypoint == 0);
  s0 = state_of(e);
  t += 0.2;
  CHECK(intentnav_sim_ros2_robot_tick(r, t) == INTENTNAV_OK);
  s1 = state_of(e);
  CHECK(s1.x == s0.x && s1.y == s0.y && s1.yaw == s0.yaw);
  CHECK(ros2_status(r).odometry_published >= 100);
done:
  intentnav_sim_ros2_robot_destroy(r);
  intentnav_ros2_waypoints_destroy(w);
  intentnav_ros2_odometry_destroy(o);
  intentnav_sim_episode_destroy(e);
}

static uint64_t requests_sent(const intentnav_unitree* u) {
  intentnav_unitree_status s;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  CHECK(intentnav_unitree_get_status(u, &s) == INTENTNAV_OK);
  return s.velocity_sent + s.stops_sent;
}

static void test_unitree_robot(void) {
  intentnav_sim_episode* e = make_episode(INTENTNAV_SIM_QUADRUPED);
  intentnav_unitree_config cc;
  intentnav_sim_unitree_robot_config rc;
  intentnav_unitree* c = NULL;
  intentnav_sim_unitree_robot* r = NULL;
  intentnav_sim_unitree_robot_status rs;
  intentnav_sim_state s0, s1;
  double t = 1.0;
  if (e == NULL) return;
  intentnav_unitree_config_init(&cc);
  loopback(&cc.domain, kUnitreeDomain);
  CHECK(intentnav_unitree_create(&cc, INTENTNAV_API_VERSION, &c) == INTENTNAV_OK);
  intentnav_sim_unitree_robot_config_init(&rc);
  loopback(&rc.domain, kUnitreeDomain);
  CHECK(intentnav_sim_unitree_robot_create(&rc, e, INTENTNAV_API_VERSION, &r) == INTENTNAV_OK);
  if (c == NULL || r == NULL) goto done;
  CHECK(intentnav_sim_unitree_robot_wait_for_requests(r, 0, 1.0) == INTENTNAV_ERROR_NOT_READY);
  CHECK(intentnav_unitree_wait_for_robot(c, 10.0) == INTENTNAV_OK);
  s0 = state_of(e);
  CHECK(intentnav_sim_unitree_robot_tick(r, t) == INTENTNAV_OK);
  CHECK(state_of(e).actions == s0.actions); /* the first tick only starts the clock */

  /* A pure rotation for one 0.2 s tick: yaw + 0.4 * 0.2, the position unchanged. */
  CHECK(intentnav_unitree_set_velocity(c, 0.0, 0.0, 0.4, t) == INTENTNAV_OK);
  CHECK(intentnav_unitree_tick(c, t) == INTENTNAV_OK);
  CHECK(intentnav_sim_unitree_robot_wait_for_requests(r, requests_sent(c), 5.0) == INTENTNAV_OK);
  t += 0.2;
  CHECK(intentnav_sim_unitree_robot_tick(r, t) == INTENTNAV_OK);
  s1 = state_of(e);
  CHECK(s1.x == s0.x && s1.y == s0.y);
  CHECK(fabs(angle_diff(s1.yaw, s0.yaw) - 0.4 * 0.2) < 1e-9);
  CHECK(intentnav_sim_unitree_robot_tick(r, t - 0.1) == INTENTNAV_ERROR_TIME_BACKWARDS);
  CHECK(intentnav_sim_unitree_robot_tick(r, INFINITY) == INTENTNAV_ERROR_NON_FINITE);
  CHECK(state_of(e).actions == s1.actions);

  /* Without a new Move the Go2 holds the last one for go2_move_hold (0.5 s) only: 1 s later
   * the yaw advanced by 0.4 * (0.5 - 0.2 already driven)... measured from the Move's time. */
  t += 1.0;
  CHECK(intentnav_sim_unitree_robot_tick(r, t) == INTENTNAV_OK);
  s0 = state_of(e);
  CHECK(fabs(angle_diff(s0.yaw, s1.yaw) - 0.4 * (rc.go2_move_hold - 0.2)) < 1e-9);

  /* A stop: the robot stands. */
  CHECK(intentnav_unitree_set_velocity(c, 0.0, 0.0, 0.0, t) == INTENTNAV_OK);
  CHECK(intentnav_unitree_tick(c, t) == INTENTNAV_OK);
  CHECK(intentnav_sim_unitree_robot_wait_for_requests(r, requests_sent(c), 5.0) == INTENTNAV_OK);
  t += 0.2;
  CHECK(intentnav_sim_unitree_robot_tick(r, t) == INTENTNAV_OK);
  s1 = state_of(e);
  CHECK(s1.yaw == s0.yaw && s1.x == s0.x);
  memset(&rs, 0, sizeof rs);
  rs.struct_size = sizeof rs;
  CHECK(intentnav_sim_unitree_robot_get_status(r, &rs) == INTENTNAV_OK);
  CHECK(rs.move_requests >= 1 && rs.stop_requests >= 1 && rs.malformed_requests == 0);
  CHECK(rs.requests == requests_sent(c) && rs.vx == 0.0 && rs.wz == 0.0);
  rs.struct_size = 4;
  CHECK(intentnav_sim_unitree_robot_get_status(r, &rs) == INTENTNAV_ERROR_STRUCT_SIZE);
done:
  intentnav_sim_unitree_robot_destroy(r);
  intentnav_unitree_destroy(c);
  intentnav_sim_episode_destroy(e);
}

int main(void) {
  const char* verbose = getenv("CAPI_TEST_VERBOSE");
  g_verbose = verbose != NULL && verbose[0] != '\0' && verbose[0] != '0';
  init_tag();
  test_config_errors();
  test_ros2_robot();
  test_unitree_robot();
  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
