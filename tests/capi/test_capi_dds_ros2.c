/*
 * The ROS 2 adapters' C API (libintentnav-dds), in C99 against the shared libraries only,
 * with independent peers in their own processes over the loopback interface:
 *  - the waypoint publisher: what a raw DDS reader of rt/way_point and rt/vlm_target_reached
 *    takes is compared byte for byte with XCDR1 built by hand (PointStamped, frame "map");
 *    navigator update results become one waypoint per change and one target reached;
 *  - the odometry subscriber: nav_msgs/Odometry from a peer compiled by idlc from
 *    rosidl-style IDL (tests/platform_adapters/dds/rosidl_peer) arrives as a sample and a
 *    pose, and is pushed into a navigator once per new stamp;
 *  - configuration (struct, YAML text and file) and bad input give specific statuses whose
 *    messages name the key or field, and nothing aborts.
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

#include "capi_check.h"
#include "dds/capi_dds_util.h"

enum { kWaypointDomain = 181, kOdometryDomain = 182 };

/* The thread's last DDS error holds `needle`. */
static void expect_create_error(const char* needle) {
  const char* e = intentnav_ros2_waypoints_last_error(NULL);
  if (strstr(e, needle) == NULL) fprintf(stderr, "    '%s' not in '%s'\n", needle, e);
  CHECK(strstr(e, needle) != NULL);
}

static void test_waypoints_config_errors(void) {
  intentnav_ros2_waypoints_config c;
  intentnav_ros2_waypoints* w = NULL;
  intentnav_ros2_waypoints_config_init(&c);
  CHECK(c.struct_size == sizeof c);
  CHECK(strcmp(c.waypoint_topic, "/way_point") == 0);
  CHECK(strcmp(c.target_reached_topic, "/vlm_target_reached") == 0);
  CHECK(strcmp(c.frame_id, "map") == 0);
  CHECK(c.depth == 10 && c.domain.domain_id == 0 && c.domain.allow_multicast == 1);
  intentnav_ros2_waypoints_config_init(NULL); /* ignored */

  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(NULL, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  expect_create_error("NULL");
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION + 10000, &w),
               INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION + 100, &w),
               INTENTNAV_ERROR_VERSION_MISMATCH);
  c.struct_size = 8;
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_STRUCT_SIZE);
  expect_create_error("struct_size");

  intentnav_ros2_waypoints_config_init(&c);
  loopback(&c.domain, kWaypointDomain);
  c.waypoint_topic = "way_point";
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_create_error("ros2_waypoints.waypoint_topic");
  c.waypoint_topic = NULL;
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  expect_create_error("waypoint_topic");
  c.waypoint_topic = "/way_point";
  c.frame_id = "";
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_create_error("ros2_waypoints.frame_id");
  c.frame_id = "map";
  c.depth = 0;
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_create_error("ros2_waypoints.depth");
  c.depth = 10;
  c.target_reached_type = 7;
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_create_error("target_reached_type");
  c.target_reached_type = INTENTNAV_TARGET_REACHED_POINT_STAMPED;
  c.domain.domain_id = 233;
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_create_error("domain_id");
  c.domain.domain_id = kWaypointDomain;
  c.domain.network_interface = "nosuchnic0";
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_create_error("network_interface");
  c.domain.network_interface = "lo";
  c.domain.peers = "127.0.0.1,<x>";
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  expect_create_error("peer");
  CHECK(w == NULL);

  /* YAML: strict keys and values, the whole document checked. */
  CHECK_STATUS(NULL,
               intentnav_ros2_waypoints_create_from_yaml("ros2_waypoints: {frame: map}\n",
                                                         INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY);
  expect_create_error("'ros2_waypoints.frame'");
  CHECK_STATUS(
      NULL,
      intentnav_ros2_waypoints_create_from_yaml("ros2_waypoint: {}\n", INTENTNAV_API_VERSION, &w),
      INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY);
  expect_create_error("'ros2_waypoint'");
  CHECK_STATUS(NULL,
               intentnav_ros2_waypoints_create_from_yaml("ros2_waypoints: {depth: -1}\n",
                                                         INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_CONFIG_INVALID_VALUE);
  expect_create_error("'ros2_waypoints.depth'");
  CHECK_STATUS(NULL,
               intentnav_ros2_waypoints_create_from_yaml(
                   "ros2_waypoints: {target_reached_type: string}\n", INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_CONFIG_INVALID_VALUE);
  expect_create_error("ros2_waypoints.target_reached_type");
  CHECK_STATUS(NULL,
               intentnav_ros2_waypoints_create_from_yaml("unitree: {rate_hz: 0}\n",
                                                         INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_CONFIG_INVALID_VALUE);
  expect_create_error("unitree.rate_hz");
  CHECK_STATUS(NULL,
               intentnav_ros2_waypoints_create_from_yaml("dds: {domain_id: 300}\n",
                                                         INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_CONFIG_INVALID_VALUE);
  expect_create_error("domain_id");
  CHECK_STATUS(NULL,
               intentnav_ros2_waypoints_create_from_yaml("dds: {allow_multicast: yes}\n",
                                                         INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_CONFIG_INVALID_VALUE);
  expect_create_error("'dds.allow_multicast'");
  CHECK_STATUS(NULL,
               intentnav_ros2_waypoints_create_from_yaml("dds: [1, 2\n", INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_CONFIG_PARSE);
  CHECK_STATUS(NULL,
               intentnav_ros2_waypoints_create_from_file("/dev/zero", INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_CONFIG_FILE_REJECTED);
  CHECK_STATUS(
      NULL,
      intentnav_ros2_waypoints_create_from_file("/nonexistent/dds.yaml", INTENTNAV_API_VERSION, &w),
      INTENTNAV_ERROR_IO);
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_create_from_file(NULL, INTENTNAV_API_VERSION, &w),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(w == NULL);

  /* NULL handles. */
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_publish(NULL, 0, 0, 0, 0),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_get_status(NULL, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK_STATUS(NULL, intentnav_dds_set_log_callback(NULL, NULL, 9),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  intentnav_ros2_waypoints_destroy(NULL);
}

static intentnav_ros2_waypoints_status waypoints_status(intentnav_ros2_waypoints* w) {
  intentnav_ros2_waypoints_status s;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  CHECK_DDS(intentnav_ros2_waypoints_get_status(w, &s), INTENTNAV_OK,
            intentnav_ros2_waypoints_last_error, w);
  return s;
}

static void test_waypoints_on_the_wire(void) {
  /* Hand-built XCDR1 of PointStamped (sec, nanosec, frame_id, x, y, z). */
  static const char* const kExpected[3] = {
      "rt/way_point 000100000c0000000065cd1d040000006d617000000000000000f83f"
      "00000000000002c00000000000000000",
      "rt/way_point 000100000d00000000000000040000006d61700000000000000000400000"
      "00000000f0bf0000000000000000",
      "rt/vlm_target_reached 000100000e00000080b2e60e040000006d6170000000000000000840"
      "00000000000010400000000000000000"};
  char args[256], line[512];
  intentnav_ros2_waypoints_config c;
  intentnav_ros2_waypoints* w = NULL;
  intentnav_ros2_waypoints_status st;
  intentnav_update_result u;
  int32_t published = -1;
  double deadline;
  FILE* peer;
  int i;

  snprintf(args, sizeof args, "listen %d %s 20 3", kWaypointDomain, g_tag);
  peer = start_peer(INTENTNAV_CAPI_DDS_PEER, args, 1);
  if (peer == NULL) return;
  intentnav_ros2_waypoints_config_init(&c);
  loopback(&c.domain, kWaypointDomain);
  CHECK_DDS(intentnav_ros2_waypoints_create(&c, INTENTNAV_API_VERSION, &w), INTENTNAV_OK,
            intentnav_ros2_waypoints_last_error, NULL);
  if (w == NULL) {
    pclose(peer);
    return;
  }
  st = waypoints_status(w);
  CHECK(st.waypoints_published == 0 && st.last_stamp == -1.0);
  deadline = monotonic() + 10.0;
  while (monotonic() < deadline) {
    st = waypoints_status(w);
    if (st.waypoint_subscribers > 0 && st.target_reached_subscribers > 0) break;
    sleep_s(0.01);
  }
  CHECK(st.waypoint_subscribers == 1 && st.target_reached_subscribers == 1);

  CHECK_DDS(intentnav_ros2_waypoints_publish(w, 1.5, -2.25, 0.0, 12.5), INTENTNAV_OK,
            intentnav_ros2_waypoints_last_error, w);
  /* Refused input publishes nothing (the peer counts exactly three samples). */
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_publish(w, 1.0, 1.0, 0.0, 12.0),
               INTENTNAV_ERROR_TIME_BACKWARDS);
  CHECK(strstr(intentnav_ros2_waypoints_last_error(w), "TIME_BACKWARDS") != NULL);
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_publish(w, NAN, 1.0, 0.0, 13.0),
               INTENTNAV_ERROR_NON_FINITE);
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_publish(w, 1.0, 1.0, 0.0, INFINITY),
               INTENTNAV_ERROR_NON_FINITE);
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_publish(w, 1.0, 1.0, 0.0, 3e9),
               INTENTNAV_ERROR_INVALID_ARGUMENT);

  /* The navigator's updates: one waypoint per change, one target reached on STOP. */
  memset(&u, 0, sizeof u);
  u.struct_size = sizeof u;
  u.state = INTENTNAV_STATE_NAVIGATING;
  u.has_waypoint = 1;
  u.waypoint_x = 2.0;
  u.waypoint_y = -1.0;
  u.decision = 3;
  CHECK_DDS(intentnav_ros2_waypoints_publish_update(w, &u, 13.0, &published), INTENTNAV_OK,
            intentnav_ros2_waypoints_last_error, w);
  CHECK(published == 1);
  CHECK_OK(NULL, intentnav_ros2_waypoints_publish_update(w, &u, 13.5, &published));
  CHECK(published == 0);
  u.state = INTENTNAV_STATE_STOP;
  u.is_target = 1;
  u.waypoint_x = 3.0;
  u.waypoint_y = 4.0;
  CHECK_DDS(intentnav_ros2_waypoints_publish_update(w, &u, 14.25, &published), INTENTNAV_OK,
            intentnav_ros2_waypoints_last_error, w);
  CHECK(published == 2);
  CHECK_OK(NULL, intentnav_ros2_waypoints_publish_update(w, &u, 14.5, &published));
  CHECK(published == 0);
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_publish_update(w, NULL, 15.0, &published),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  u.struct_size = 8;
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_publish_update(w, &u, 15.0, &published),
               INTENTNAV_ERROR_STRUCT_SIZE);
  st = waypoints_status(w);
  CHECK(st.waypoints_published == 2 && st.target_reached_published == 1);
  CHECK(st.last_x == 2.0 && st.last_y == -1.0 && st.last_stamp == 13.0);
  st.struct_size = 4;
  CHECK_STATUS(NULL, intentnav_ros2_waypoints_get_status(w, &st), INTENTNAV_ERROR_STRUCT_SIZE);

  for (i = 0; i < 3; ++i) {
    const int got = fgets(line, sizeof line, peer) != NULL;
    CHECK(got);
    if (!got) break;
    line[strcspn(line, "\n")] = '\0';
    if (strcmp(line, kExpected[i]) != 0) {
      fprintf(stderr, "    sample %d on the wire:\n    %s\n    expected:\n    %s\n", i, line,
              kExpected[i]);
    }
    CHECK(strcmp(line, kExpected[i]) == 0);
  }
  CHECK(pclose(peer) == 0);
  intentnav_ros2_waypoints_destroy(w);
}

static void test_odometry_config_errors(void) {
  intentnav_ros2_odometry_config c;
  intentnav_ros2_odometry* o = NULL;
  intentnav_ros2_odometry_config_init(&c);
  CHECK(c.struct_size == sizeof c && strcmp(c.topic, "/state_estimation") == 0);
  CHECK(c.reliable == 0 && c.depth == 10 && c.quaternion_norm_tolerance == 1e-3);
  loopback(&c.domain, kOdometryDomain);
  c.quaternion_norm_tolerance = NAN;
  CHECK_STATUS(NULL, intentnav_ros2_odometry_create(&c, INTENTNAV_API_VERSION, &o),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_ros2_odometry_last_error(NULL), "quaternion_norm_tolerance") != NULL);
  c.quaternion_norm_tolerance = 1e-3;
  c.topic = NULL;
  CHECK_STATUS(NULL, intentnav_ros2_odometry_create(&c, INTENTNAV_API_VERSION, &o),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  c.topic = "/state estimation";
  CHECK_STATUS(NULL, intentnav_ros2_odometry_create(&c, INTENTNAV_API_VERSION, &o),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_ros2_odometry_last_error(NULL), "ros2_odometry.topic") != NULL);
  CHECK_STATUS(NULL,
               intentnav_ros2_odometry_create_from_yaml("ros2_odometry: {reliable: 1}\n",
                                                        INTENTNAV_API_VERSION, &o),
               INTENTNAV_ERROR_CONFIG_INVALID_VALUE);
  CHECK(strstr(intentnav_ros2_odometry_last_error(NULL), "'ros2_odometry.reliable'") != NULL);
  CHECK(o == NULL);
  CHECK_STATUS(NULL, intentnav_ros2_odometry_poll(NULL, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK_STATUS(NULL, intentnav_ros2_odometry_push_pose(NULL, NULL, NULL),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  intentnav_ros2_odometry_destroy(NULL);
}

static void test_odometry_from_a_rosidl_peer(void) {
  char args[256], yaml[512];
  intentnav_ros2_odometry_config c;
  intentnav_ros2_odometry *o = NULL, *quiet = NULL, *clash = NULL;
  intentnav_ros2_odometry_status st;
  intentnav_ros2_odometry_sample sample;
  intentnav_pose pose;
  intentnav_navigator* nav = NULL;
  intentnav_window_info info;
  int32_t pushed = -1;
  double deadline;
  size_t accepted = 0;
  FILE* peer;

  intentnav_ros2_odometry_config_init(&c);
  loopback(&c.domain, kOdometryDomain);
  CHECK_DDS(intentnav_ros2_odometry_create(&c, INTENTNAV_API_VERSION, &o), INTENTNAV_OK,
            intentnav_ros2_odometry_last_error, NULL);
  if (o == NULL) return;
  /* A second handle on the same domain (same settings, from YAML) shares it; another
   * configuration of a live domain is refused. */
  snprintf(yaml, sizeof yaml,
           "dds:\n  domain_id: %d\n  network_interface: lo\n  allow_multicast: false\n"
           "  peers: [127.0.0.1]\n  discovery_tag: %s\nros2_odometry:\n  topic: /other_odometry\n",
           kOdometryDomain, g_tag);
  CHECK_DDS(intentnav_ros2_odometry_create_from_yaml(yaml, INTENTNAV_API_VERSION, &quiet),
            INTENTNAV_OK, intentnav_ros2_odometry_last_error, NULL);
  c.domain.discovery_tag = "another-tag";
  CHECK_STATUS(NULL, intentnav_ros2_odometry_create(&c, INTENTNAV_API_VERSION, &clash),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_ros2_odometry_last_error(NULL), "different configuration") != NULL);

  memset(&sample, 0, sizeof sample);
  sample.struct_size = sizeof sample;
  CHECK_STATUS(NULL, intentnav_ros2_odometry_get_latest(o, &sample), INTENTNAV_ERROR_NOT_READY);
  CHECK_OK(NULL, intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, &nav));
  CHECK_STATUS(NULL, intentnav_ros2_odometry_push_pose(o, nav, &pushed), INTENTNAV_ERROR_NOT_READY);
  CHECK(pushed == 0);

  /* nav_msgs/Odometry x 1.5, y -2.25, yaw 0.5, stamp 7.5, twist x 0.4, best effort, 50 Hz. */
  snprintf(args, sizeof args, "publish %d %s best_effort 5", kOdometryDomain, g_tag);
  peer = start_peer(INTENTNAV_ROSIDL_PEER, args, 0);
  if (peer == NULL) return;
  deadline = monotonic() + 10.0;
  while (monotonic() < deadline) {
    CHECK_DDS(intentnav_ros2_odometry_poll(o, &accepted), INTENTNAV_OK,
              intentnav_ros2_odometry_last_error, o);
    if (accepted > 0) break;
    sleep_s(0.01);
  }
  CHECK(accepted > 0);
  CHECK_DDS(intentnav_ros2_odometry_get_latest(o, &sample), INTENTNAV_OK,
            intentnav_ros2_odometry_last_error, o);
  CHECK(sample.stamp == 7.5);
  CHECK(strcmp(sample.frame_id, "map") == 0 && strcmp(sample.child_frame_id, "sensor") == 0);
  CHECK(sample.position[0] == 1.5 && sample.position[1] == -2.25 && sample.position[2] == 0.0);
  CHECK(fabs(sample.yaw - 0.5) < 1e-12);
  CHECK(sample.orientation[0] == cos(0.25) && sample.orientation[3] == sin(0.25));
  CHECK(sample.orientation[1] == 0.0 && sample.orientation[2] == 0.0);
  CHECK(sample.linear[0] == 0.4 && sample.angular[2] == 0.0);
  memset(&pose, 0, sizeof pose);
  pose.struct_size = sizeof pose;
  CHECK_OK(NULL, intentnav_ros2_odometry_get_pose(o, &pose));
  CHECK(pose.stamp == 7.5 && pose.position[0] == 1.5 && pose.orientation[0] == cos(0.25));
  pose.struct_size = 4;
  CHECK_STATUS(NULL, intentnav_ros2_odometry_get_pose(o, &pose), INTENTNAV_ERROR_STRUCT_SIZE);

  /* The pose source of a navigator: pushed once per new stamp. */
  memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  CHECK_STATUS(NULL, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &info),
               INTENTNAV_ERROR_NOT_READY);
  CHECK_DDS(intentnav_ros2_odometry_push_pose(o, nav, &pushed), INTENTNAV_OK,
            intentnav_ros2_odometry_last_error, o);
  CHECK(pushed == 1);
  CHECK_OK(nav, intentnav_navigator_get_window(nav, INTENTNAV_WINDOW_LOCAL, &info));
  CHECK_OK(NULL, intentnav_ros2_odometry_push_pose(o, nav, &pushed));
  CHECK(pushed == 0); /* the peer repeats stamp 7.5 */
  CHECK_STATUS(NULL, intentnav_ros2_odometry_push_pose(o, NULL, &pushed),
               INTENTNAV_ERROR_NULL_ARGUMENT);

  memset(&st, 0, sizeof st);
  st.struct_size = sizeof st;
  CHECK_OK(NULL, intentnav_ros2_odometry_get_status(o, &st));
  CHECK(st.publishers == 1 && st.has_sample == 1 && st.accepted >= 1);
  CHECK(st.received == st.accepted && st.last_rejection == INTENTNAV_OK);
  CHECK(st.last_stamp == 7.5 && st.poses_pushed == 1);
  memset(&st, 0, sizeof st);
  st.struct_size = sizeof st;
  CHECK_OK(NULL, intentnav_ros2_odometry_get_status(quiet, &st));
  CHECK(st.has_sample == 0 && st.received == 0 && st.last_stamp == -1.0);

  CHECK(pclose(peer) == 0);
  intentnav_ros2_odometry_destroy(quiet);
  intentnav_ros2_odometry_destroy(o);
  intentnav_navigator_destroy(nav);
}

int main(void) {
  const char* verbose = getenv("CAPI_TEST_VERBOSE");
  g_verbose = verbose != NULL && verbose[0] != '\0' && verbose[0] != '0';
  init_tag();
  test_waypoints_config_errors();
  test_waypoints_on_the_wire();
  test_odometry_config_errors();
  test_odometry_from_a_rosidl_peer();
  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
