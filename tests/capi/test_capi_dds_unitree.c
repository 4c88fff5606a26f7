/*
 * The Unitree adapter's C API (libintentnav-dds), in C99 against the shared libraries only,
 * with the simulated robot in its own process over the loopback interface (it prints every
 * request it took, stamped with the monotonic clock that is also this test's `now`):
 *  - Go2: velocity commands are streamed as Move {"x","y","z"} at the configured rate; when
 *    they stop, the watchdog's StopMove reaches the robot within the deadline (measured on
 *    the robot's side); an e-stop stops at once and latches zero until released; one-shot
 *    calls get the robot's reply;
 *  - G1: SetVelocity {"velocity":[...],"duration":...}, stop as SetVelocity(0, 0, 0),
 *    SetFsmId; a Go2 command is refused;
 *  - no robot: the first send fails as error 3102 and latches the fault until cleared;
 *  - configuration and bad input give specific statuses naming the key or field.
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

enum { kGo2Domain = 183, kG1Domain = 184, kNoRobotDomain = 185 };

#define kMaxRequests 4096
typedef struct request {
  long api;
  double time;
  char parameter[128];
} request;
static request g_requests[kMaxRequests];
static int g_request_count = 0;

/* Reads the peer's request log to its end, then waits for it. */
static void read_requests(FILE* peer) {
  char line[512];
  g_request_count = 0;
  while (fgets(line, sizeof line, peer) != NULL) {
    request r;
    if (g_request_count < kMaxRequests &&
        sscanf(line, "request %ld %lf %127s", &r.api, &r.time, r.parameter) == 3) {
      g_requests[g_request_count++] = r;
    }
  }
  CHECK(pclose(peer) == 0);
}

/* Requests of `api` received in [t0, t1). */
static int count_between(long api, double t0, double t1) {
  int i, n = 0;
  for (i = 0; i < g_request_count; ++i) {
    if (g_requests[i].api == api && g_requests[i].time >= t0 && g_requests[i].time < t1) ++n;
  }
  return n;
}

/* The first request of `api` (with `parameter` unless NULL) received at or after t0 (NULL if
 * none). */
static const request* first_with(long api, double t0, const char* parameter) {
  int i;
  for (i = 0; i < g_request_count; ++i) {
    if (g_requests[i].api == api && g_requests[i].time >= t0 &&
        (parameter == NULL || strcmp(g_requests[i].parameter, parameter) == 0))
      return &g_requests[i];
  }
  return NULL;
}

static const request* first_after(long api, double t0) { return first_with(api, t0, NULL); }

/* Requests of `api` taken after `r` (in the robot's order) and received before t1. */
static int count_after(const request* r, long api, double t1) {
  int i, n = 0;
  for (i = (int)(r - g_requests) + 1; i < g_request_count; ++i) {
    if (g_requests[i].api == api && g_requests[i].time < t1) ++n;
  }
  return n;
}

static intentnav_unitree_status unitree_status(intentnav_unitree* u) {
  intentnav_unitree_status s;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  CHECK_DDS(intentnav_unitree_get_status(u, &s), INTENTNAV_OK, intentnav_unitree_last_error, u);
  return s;
}

/* Ticks at 100 Hz on the real clock until `until`, commanding (vx, 0, wz) when `command`. */
static double drive(intentnav_unitree* u, double until, int command, double vx, double wz) {
  double now = monotonic();
  while (now < until) {
    if (command)
      CHECK_DDS(intentnav_unitree_set_velocity(u, vx, 0.0, wz, now), INTENTNAV_OK,
                intentnav_unitree_last_error, u);
    CHECK_DDS(intentnav_unitree_tick(u, now), INTENTNAV_OK, intentnav_unitree_last_error, u);
    sleep_s(0.01);
    now = monotonic();
  }
  return now;
}

static intentnav_unitree* make_unitree(int32_t robot, uint32_t domain_id) {
  intentnav_unitree_config c;
  intentnav_unitree* u = NULL;
  intentnav_unitree_config_init(&c);
  loopback(&c.domain, domain_id);
  c.robot = robot;
  CHECK_DDS(intentnav_unitree_create(&c, INTENTNAV_API_VERSION, &u), INTENTNAV_OK,
            intentnav_unitree_last_error, NULL);
  return u;
}

static void test_config_errors(void) {
  intentnav_unitree_config c;
  intentnav_unitree* u = NULL;
  intentnav_unitree_config_init(&c);
  CHECK(c.struct_size == sizeof c && c.robot == INTENTNAV_UNITREE_GO2);
  CHECK(strcmp(c.service, "sport") == 0 && c.rate_hz == 20.0 && c.watchdog_s == 0.3);
  CHECK(c.max_vx == 1.0 && c.max_vy == 0.5 && c.max_wz == 1.5 && c.require_matched_reader == 1);
  loopback(&c.domain, kNoRobotDomain);
  c.robot = 2;
  CHECK_STATUS(NULL, intentnav_unitree_create(&c, INTENTNAV_API_VERSION, &u),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_unitree_last_error(NULL), "config.robot") != NULL);
  c.robot = INTENTNAV_UNITREE_G1;
  c.service = "rt/sport";
  CHECK_STATUS(NULL, intentnav_unitree_create(&c, INTENTNAV_API_VERSION, &u),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_unitree_last_error(NULL), "unitree.service") != NULL);
  c.service = "loco";
  c.watchdog_s = NAN;
  CHECK_STATUS(NULL, intentnav_unitree_create(&c, INTENTNAV_API_VERSION, &u),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_unitree_last_error(NULL), "unitree.watchdog_s") != NULL);
  c.watchdog_s = 0.3;
  c.max_wz = -1.0;
  CHECK_STATUS(NULL, intentnav_unitree_create(&c, INTENTNAV_API_VERSION, &u),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_unitree_last_error(NULL), "unitree.max_wz") != NULL);
  c.max_wz = 1.5;
  c.struct_size = 16;
  CHECK_STATUS(NULL, intentnav_unitree_create(&c, INTENTNAV_API_VERSION, &u),
               INTENTNAV_ERROR_STRUCT_SIZE);
  CHECK_STATUS(
      NULL,
      intentnav_unitree_create_from_yaml("unitree: {robot: go3}\n", INTENTNAV_API_VERSION, &u),
      INTENTNAV_ERROR_CONFIG_INVALID_VALUE);
  CHECK(strstr(intentnav_unitree_last_error(NULL), "unitree.robot") != NULL);
  CHECK_STATUS(
      NULL, intentnav_unitree_create_from_yaml("unitree: {rate: 20}\n", INTENTNAV_API_VERSION, &u),
      INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY);
  CHECK(strstr(intentnav_unitree_last_error(NULL), "'unitree.rate'") != NULL);
  CHECK_STATUS(
      NULL,
      intentnav_unitree_create_from_yaml("unitree: {rate_hz: '20'}\n", INTENTNAV_API_VERSION, &u),
      INTENTNAV_ERROR_CONFIG_INVALID_VALUE);
  CHECK(strstr(intentnav_unitree_last_error(NULL), "'unitree.rate_hz'") != NULL);
  CHECK(u == NULL);
  CHECK_STATUS(NULL, intentnav_unitree_tick(NULL, 0.0), INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK_STATUS(NULL, intentnav_unitree_get_status(NULL, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  intentnav_unitree_destroy(NULL);
}

static void test_go2_stream_watchdog_estop(void) {
  char args[256];
  intentnav_unitree* u;
  intentnav_unitree_status st;
  const request* r;
  double now, t_start, t_last_command, t_estop, t_release, t_resume, t_end;
  uint64_t sent_at_estop;
  FILE* peer;

  snprintf(args, sizeof args, "unitree %d %s go2 6", kGo2Domain, g_tag);
  peer = start_peer(INTENTNAV_CAPI_DDS_PEER, args, 1);
  if (peer == NULL) return;
  u = make_unitree(INTENTNAV_UNITREE_GO2, kGo2Domain);
  if (u == NULL) {
    read_requests(peer);
    return;
  }
  CHECK_DDS(intentnav_unitree_wait_for_robot(u, 10.0), INTENTNAV_OK, intentnav_unitree_last_error,
            u);
  st = unitree_status(u);
  CHECK(st.state == INTENTNAV_UNITREE_READY && st.stop == INTENTNAV_UNITREE_STOP_IDLE);
  CHECK(st.robot_readers == 1 && st.last_command_time == -1.0);
  sleep_s(0.2); /* the robot's response writer discovers this client's reader too */

  /* Bad input changes nothing. */
  now = monotonic();
  CHECK_STATUS(NULL, intentnav_unitree_set_velocity(u, NAN, 0.0, 0.0, now),
               INTENTNAV_ERROR_NON_FINITE);
  CHECK_STATUS(NULL, intentnav_unitree_tick(u, INFINITY), INTENTNAV_ERROR_NON_FINITE);
  CHECK_OK(NULL, intentnav_unitree_tick(u, now));
  CHECK_STATUS(NULL, intentnav_unitree_tick(u, now - 1.0), INTENTNAV_ERROR_TIME_BACKWARDS);
  CHECK(strstr(intentnav_unitree_last_error(u), "TIME_BACKWARDS") != NULL);
  CHECK_STATUS(NULL, intentnav_unitree_set_velocity(u, 0.1, 0.0, 0.0, now - 1.0),
               INTENTNAV_ERROR_TIME_BACKWARDS);
  CHECK_STATUS(NULL, intentnav_unitree_wait_for_robot(u, -1.0), INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(NULL, intentnav_unitree_call(u, INTENTNAV_UNITREE_CMD_SET_FSM_ID, 1),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(unitree_status(u).velocity_sent == 0);

  /* A one-shot call with the robot's reply. */
  CHECK_DDS(intentnav_unitree_call(u, INTENTNAV_UNITREE_CMD_BALANCE_STAND, 0), INTENTNAV_OK,
            intentnav_unitree_last_error, u);

  /* Stream 0.5 s, then go silent: the watchdog (0.3 s) stops the robot. */
  t_start = monotonic();
  t_last_command = drive(u, t_start + 0.5, 1, 0.4, 0.2);
  st = unitree_status(u);
  CHECK(st.stop == INTENTNAV_UNITREE_STOP_NONE && st.commanded_vx == 0.4);
  CHECK(st.velocity_sent >= 8 && st.velocity_sent <= 12); /* 20 Hz */
  t_last_command = st.last_command_time;
  now = drive(u, t_last_command + 0.6, 0, 0.0, 0.0);
  st = unitree_status(u);
  CHECK(st.watchdog_trips == 1 && st.stop == INTENTNAV_UNITREE_STOP_COMMAND_STALE);
  CHECK(st.last_trip_time - t_last_command > 0.3 && st.last_trip_time - t_last_command < 0.33);
  CHECK(st.commanded_vx == 0.0 && st.stops_sent == 1);

  /* Stream again, then the e-stop: a stop at once, nothing moves until released. */
  now = drive(u, now + 0.3, 1, 0.3, 0.0);
  t_estop = monotonic();
  sent_at_estop = unitree_status(u).velocity_sent;
  CHECK_OK(NULL, intentnav_unitree_estop(u, 1, t_estop));
  now = drive(u, t_estop + 0.4, 1, 0.3, 0.0);
  st = unitree_status(u);
  CHECK(st.state == INTENTNAV_UNITREE_ESTOP && st.stop == INTENTNAV_UNITREE_STOP_ESTOP);
  CHECK(st.velocity_sent == sent_at_estop && st.commanded_vx == 0.0);
  t_release = monotonic();
  CHECK_OK(NULL, intentnav_unitree_estop(u, 0, t_release));
  now = drive(u, t_release + 0.2, 0, 0.0, 0.0); /* released, no command: still stopped */
  CHECK(unitree_status(u).velocity_sent == sent_at_estop);
  t_resume = monotonic();
  now = drive(u, t_resume + 0.3, 1, 0.3, 0.0);
  st = unitree_status(u);
  CHECK(st.state == INTENTNAV_UNITREE_READY && st.velocity_sent > sent_at_estop);
  t_end = now;
  intentnav_unitree_destroy(u); /* stops the walking robot */

  read_requests(peer);
  /* On the wire: Move (1008) with the JSON of the target, at 20 Hz. */
  r = first_after(1008, t_start);
  CHECK(r != NULL && strcmp(r->parameter, "{\"x\":0.4,\"y\":0.0,\"z\":0.2}") == 0);
  CHECK(count_between(1002, 0.0, t_start) == 1); /* BalanceStand */
  CHECK(count_between(1008, t_start, t_last_command + 0.001) >= 8);
  /* The target is re-sent until the watchdog's StopMove (1003), which arrives within the
   * deadline plus one tick and delivery; no Move follows it until streaming resumes. */
  CHECK(count_between(1008, t_last_command + 0.05, t_last_command + 0.29) >= 4);
  r = first_after(1003, t_last_command);
  CHECK(r != NULL && r->time - t_last_command > 0.3 && r->time - t_last_command < 0.36);
  if (r != NULL) CHECK(count_after(r, 1008, t_last_command + 0.59) == 0);
  /* The e-stop's StopMove at once; no Move from then until streaming resumes. */
  r = first_after(1003, t_estop);
  CHECK(r != NULL && r->time - t_estop < 0.05);
  CHECK(count_between(1008, t_estop + 0.05, t_resume) == 0);
  CHECK(count_between(1008, t_resume, t_end + 0.1) >= 4);
  r = first_after(1008, t_resume);
  CHECK(r != NULL && strcmp(r->parameter, "{\"x\":0.3,\"y\":0.0,\"z\":0.0}") == 0);
  /* destroy's stop */
  CHECK(first_after(1003, t_end) != NULL);
}

static void test_g1(void) {
  char args[256];
  intentnav_unitree* u;
  intentnav_unitree_status st;
  const request* r;
  double t_start, t_last;
  FILE* peer;

  snprintf(args, sizeof args, "unitree %d %s g1 4", kG1Domain, g_tag);
  peer = start_peer(INTENTNAV_CAPI_DDS_PEER, args, 1);
  if (peer == NULL) return;
  u = make_unitree(INTENTNAV_UNITREE_G1, kG1Domain);
  if (u == NULL) {
    read_requests(peer);
    return;
  }
  CHECK_DDS(intentnav_unitree_wait_for_robot(u, 10.0), INTENTNAV_OK, intentnav_unitree_last_error,
            u);
  sleep_s(0.2); /* the robot's response writer discovers this client's reader too */
  CHECK_DDS(intentnav_unitree_call(u, INTENTNAV_UNITREE_CMD_SET_FSM_ID, 200), INTENTNAV_OK,
            intentnav_unitree_last_error, u);
  CHECK_STATUS(NULL, intentnav_unitree_call(u, INTENTNAV_UNITREE_CMD_DAMP, 0),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_unitree_last_error(u), "G1") != NULL);
  t_start = monotonic();
  drive(u, t_start + 0.3, 1, 2.0, 0.0); /* clamped to max_vx 1.0 */
  st = unitree_status(u);
  CHECK(st.commanded_vx == 1.0);
  t_last = st.last_command_time;
  drive(u, t_last + 0.5, 0, 0.0, 0.0);
  st = unitree_status(u);
  CHECK(st.watchdog_trips == 1 && st.stop == INTENTNAV_UNITREE_STOP_COMMAND_STALE);
  intentnav_unitree_destroy(u);

  read_requests(peer);
  r = first_after(7101, 0.0);
  CHECK(r != NULL && strcmp(r->parameter, "{\"data\":200}") == 0);
  r = first_after(7105, t_start);
  CHECK(r != NULL && strcmp(r->parameter, "{\"velocity\":[1.0,0.0,0.0],\"duration\":1.0}") == 0);
  /* Re-sent until the watchdog's stop, SetVelocity(0, 0, 0), within the deadline. */
  CHECK(count_between(7105, t_last + 0.05, t_last + 0.29) >= 4);
  r = first_with(7105, t_last, "{\"velocity\":[0.0,0.0,0.0],\"duration\":1.0}");
  CHECK(r != NULL && r->time - t_last > 0.3 && r->time - t_last < 0.36);
  if (r != NULL) CHECK(count_after(r, 7105, 1e9) == 0);
}

static char g_log[4096];
static void on_log(int32_t level, const char* message, void* user) {
  (void)user;
  if (level >= INTENTNAV_LOG_WARN && strlen(g_log) + strlen(message) + 2 < sizeof g_log) {
    strcat(g_log, message);
    strcat(g_log, "\n");
  }
}

static void test_fault_latches_without_robot(void) {
  intentnav_unitree* u = make_unitree(INTENTNAV_UNITREE_GO2, kNoRobotDomain);
  intentnav_unitree_status st;
  double now;
  int i;
  if (u == NULL) return;
  g_log[0] = '\0';
  CHECK_OK(NULL, intentnav_dds_set_log_callback(on_log, NULL, INTENTNAV_LOG_INFO));
  st = unitree_status(u);
  CHECK(st.state == INTENTNAV_UNITREE_NO_ROBOT && st.robot_readers == 0);
  CHECK_STATUS(NULL, intentnav_unitree_wait_for_robot(u, 0.05), INTENTNAV_ERROR_TIMEOUT);
  CHECK(strstr(intentnav_unitree_last_error(u), "3102") != NULL);
  now = 100.0;
  CHECK_OK(NULL, intentnav_unitree_set_velocity(u, 0.5, 0.0, 0.0, now));
  CHECK_OK(NULL, intentnav_unitree_tick(u, now)); /* the send fails: a state, not an error */
  st = unitree_status(u);
  CHECK(st.state == INTENTNAV_UNITREE_FAULT && st.stop == INTENTNAV_UNITREE_STOP_FAULT);
  CHECK(st.fault_code == 3102 && strstr(st.fault, "3102") != NULL);
  CHECK(st.commanded_vx == 0.0 && st.send_errors >= 1);
  /* Latched: commands are recorded, zero is streamed. */
  for (i = 0; i < 20; ++i) {
    now += 0.01;
    CHECK_OK(NULL, intentnav_unitree_set_velocity(u, 0.5, 0.0, 0.0, now));
    CHECK_OK(NULL, intentnav_unitree_tick(u, now));
  }
  st = unitree_status(u);
  CHECK(st.state == INTENTNAV_UNITREE_FAULT && st.commanded_vx == 0.0 && st.velocity_sent == 1);
  CHECK(st.last_command_time == now);
  /* The latch reaches the library's log callback, once. */
  CHECK(strstr(g_log, "fault latched") != NULL && strstr(g_log, "3102") != NULL);
  CHECK(strstr(strstr(g_log, "fault latched") + 1, "fault latched") == NULL);
  CHECK_OK(NULL, intentnav_dds_set_log_callback(NULL, NULL, INTENTNAV_LOG_WARN));
  CHECK_OK(NULL, intentnav_unitree_clear_fault(u, now));
  st = unitree_status(u);
  CHECK(st.state == INTENTNAV_UNITREE_NO_ROBOT && st.fault_code == 0 && st.fault[0] == '\0');
  CHECK_STATUS(NULL, intentnav_unitree_clear_fault(u, now - 1.0), INTENTNAV_ERROR_TIME_BACKWARDS);
  intentnav_unitree_destroy(u);
}

int main(void) {
  const char* verbose = getenv("CAPI_TEST_VERBOSE");
  g_verbose = verbose != NULL && verbose[0] != '\0' && verbose[0] != '0';
  init_tag();
  test_config_errors();
  test_fault_latches_without_robot();
  test_go2_stream_watchdog_estop();
  test_g1();
  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
