/*
 * The base-controller C API, in C99 against the shared libraries only: a simulated AgileX base
 * (libintentnav-sim's, reached as a transport plug-in) is enabled, driven within limits,
 * stopped by the command and feedback watchdogs within their deadlines (measured on the
 * caller's clock), latched by the e-stop, faulted and cleared, power-cycled and re-enabled;
 * bad input is rejected with specific statuses and messages, state changes reach the log
 * callback, and a vendor's own transport plug-in sees every callback it is promised.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "intentnav/intentnav.h"
#include "intentnav/intentnav_sim.h"

#include "capi_check.h"

/* A per-run suffix for temporary files (C99 has no getpid). */
static int getpid_portable(void) { return (int)(time(NULL) % 100000) + (int)(clock() % 1000); }

static char g_log[8192];
static void on_log(int32_t level, const char* message, void* user) {
  (void)level;
  (void)user;
  if (strlen(g_log) + strlen(message) + 2 < sizeof g_log) {
    strcat(g_log, message);
    strcat(g_log, "\n");
  }
}

static intentnav_base_status status_of(intentnav_base* base) {
  intentnav_base_status s;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  CHECK(intentnav_base_get_status(base, &s) == INTENTNAV_OK);
  return s;
}

/* Ticks at 100 Hz from *now for `seconds`, refreshing the velocity command when vx is finite. */
static void run(intentnav_base* base, double* now, double seconds, double vx, double wz) {
  int i, n = (int)(seconds * 100.0 + 0.5);
  for (i = 0; i < n; ++i) {
    *now += 0.01;
    if (isfinite(vx)) CHECK(intentnav_base_set_velocity(base, vx, 0.0, wz, *now) == INTENTNAV_OK);
    CHECK(intentnav_base_tick(base, *now) == INTENTNAV_OK);
  }
}

/* The simulated base of the latest make_sim_base / make_sim_base_from (one at a time). */
static intentnav_sim_can_base* g_sim = NULL;

/* A base controller of `c` on the simulator's base of the same protocol. */
static intentnav_base* make_sim_base_from(const intentnav_base_config* c) {
  intentnav_base* base = NULL;
  intentnav_can_transport t;
  CHECK_OK(NULL, intentnav_sim_can_base_create(c, INTENTNAV_API_VERSION, &g_sim));
  CHECK(intentnav_sim_can_base_transport(g_sim, &t) == INTENTNAV_OK);
  CHECK_OK(NULL, intentnav_base_create_with_transport(c, &t, INTENTNAV_API_VERSION, &base));
  return base;
}

static intentnav_base* make_sim_base(void) {
  intentnav_base_config c;
  intentnav_base_config_init(&c);
  return make_sim_base_from(&c);
}

/* Destroys the base, then the simulated base whose transport it used. */
static void destroy_sim_base(intentnav_base* base) {
  intentnav_base_destroy(base);
  intentnav_sim_can_base_destroy(g_sim);
  g_sim = NULL;
}

/* A vendor's transport plug-in that counts its callbacks and answers nothing. */
typedef struct counting_bus {
  int sent, received, polled, closed, control_mode_frames;
  double last_poll;
} counting_bus;
static intentnav_status cb_send(void* user, const intentnav_can_frame* f) {
  counting_bus* b = (counting_bus*)user;
  ++b->sent;
  if (f->id == 0x421 && !f->extended && f->dlc >= 1 && f->data[0] == 1) ++b->control_mode_frames;
  return INTENTNAV_OK;
}
static intentnav_status cb_receive(void* user, intentnav_can_frame* frames, size_t capacity,
                                   size_t* count) {
  (void)frames;
  (void)capacity;
  ++((counting_bus*)user)->received;
  *count = 0;
  return INTENTNAV_OK;
}
static intentnav_status cb_poll(void* user, double now) {
  counting_bus* b = (counting_bus*)user;
  ++b->polled;
  b->last_poll = now;
  return now > 100.0 ? INTENTNAV_ERROR_IO : INTENTNAV_OK;
}
static int32_t cb_bus_state(void* user) {
  (void)user;
  return 1; /* warning */
}
static void cb_close(void* user) { ++((counting_bus*)user)->closed; }

static void test_transport_plugin(void) {
  intentnav_base_config c;
  intentnav_base* base = NULL;
  intentnav_can_transport t;
  counting_bus bus;
  double now = 0.0;
  int i;
  memset(&bus, 0, sizeof bus);
  memset(&t, 0, sizeof t);
  t.struct_size = sizeof t;
  t.user = &bus;
  t.send = cb_send;
  t.receive = cb_receive;
  intentnav_base_config_init(&c);
  c.transport = NULL; /* ignored with a plug-in */
  CHECK_STATUS(NULL, intentnav_base_create_with_transport(&c, NULL, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  t.receive = NULL;
  CHECK_STATUS(NULL, intentnav_base_create_with_transport(&c, &t, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK(strstr(intentnav_last_error(NULL), "receive") != NULL);
  t.receive = cb_receive;
  t.struct_size = 8;
  CHECK_STATUS(NULL, intentnav_base_create_with_transport(&c, &t, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_STRUCT_SIZE);
  t.struct_size = sizeof t;
  CHECK_STATUS(NULL,
               intentnav_base_create_with_transport(&c, &t, INTENTNAV_API_VERSION + 100, &base),
               INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK(base == NULL);
  /* Without the optional callbacks. */
  CHECK_OK(NULL, intentnav_base_create_with_transport(&c, &t, INTENTNAV_API_VERSION, &base));
  CHECK_OK(NULL, intentnav_base_enable(base, now));
  run(base, &now, 0.2, NAN, 0.0);
  CHECK(bus.sent > 0 && bus.received >= 20);
  CHECK(status_of(base).bus_state == 0);
  CHECK(status_of(base).bus_tx_frames == (uint64_t)bus.sent);
  intentnav_base_destroy(base);
  CHECK(bus.closed == 0);
  /* With them: poll first in every tick with its time, bus state, close once on destroy. */
  memset(&bus, 0, sizeof bus);
  t.poll = cb_poll;
  t.bus_state = cb_bus_state;
  t.close = cb_close;
  CHECK_OK(NULL, intentnav_base_create_with_transport(&c, &t, INTENTNAV_API_VERSION, &base));
  CHECK_OK(NULL, intentnav_base_enable(base, now));
  for (i = 0; i < 10; ++i) {
    now += 0.01;
    CHECK(intentnav_base_tick(base, now) == INTENTNAV_OK);
  }
  CHECK(bus.polled == 10 && bus.last_poll == now);
  CHECK(status_of(base).bus_state == 1);
  /* An enabling AgileX base asks for CAN command mode (0x421, byte 0 = 1). */
  CHECK(bus.control_mode_frames > 0);
  CHECK_STATUS(NULL, intentnav_base_tick(base, 200.0), INTENTNAV_ERROR_IO);
  CHECK(strstr(intentnav_base_last_error(base), "poll") != NULL);
  intentnav_base_destroy(base);
  CHECK(bus.closed == 1);
  /* The file form takes the plug-in too (its transport key is ignored). */
  CHECK_STATUS(NULL,
               intentnav_base_create_from_file_with_transport("/nonexistent/b.yaml", &t,
                                                              INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_IO);
}

static void test_config_and_bad_input(void) {
  intentnav_base_config c;
  intentnav_base* base = NULL;
  intentnav_base_status st;
  double vx, vy, wz;
  intentnav_base_config_init(&c);
  CHECK(c.struct_size == sizeof c);
  CHECK(c.protocol == INTENTNAV_BASE_AGILEX);
  CHECK(strcmp(c.transport, "socketcan:can0") == 0);
  CHECK(c.command_timeout == 0.3 && c.feedback_timeout == 0.3 && c.pose_timeout == 0.3);
  CHECK(c.command_rate == 50.0);

  CHECK_STATUS(NULL, intentnav_base_create(NULL, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_NULL_ARGUMENT);
  c.transport = "carrier-pigeon";
  CHECK_STATUS(NULL, intentnav_base_create(&c, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_last_error(NULL), "carrier-pigeon") != NULL);
  CHECK(base == NULL);
  c.transport = "sim"; /* removed in 1.0: the simulator's base is a transport plug-in */
  CHECK_STATUS(NULL, intentnav_base_create(&c, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  c.max_vx = -1.0;
  CHECK_STATUS(NULL, intentnav_base_create(&c, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_last_error(NULL), "max_vx") != NULL);
  intentnav_base_config_init(&c);
  c.protocol = 7;
  CHECK_STATUS(NULL, intentnav_base_create(&c, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  intentnav_base_config_init(&c);
  c.struct_size = 8;
  CHECK_STATUS(NULL, intentnav_base_create(&c, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_STRUCT_SIZE);
  intentnav_base_config_init(&c);
  CHECK_STATUS(NULL, intentnav_base_create(&c, INTENTNAV_API_VERSION + 100, &base),
               INTENTNAV_ERROR_VERSION_MISMATCH);
  CHECK(base == NULL);
  /* This kernel (and most CI machines) has no CAN: a clear failure, never an abort. */
  intentnav_base_config_init(&c);
  c.transport = "socketcan:intentnav-no-such-if";
  CHECK(intentnav_base_create(&c, INTENTNAV_API_VERSION, &base) != INTENTNAV_OK);
  CHECK(strlen(intentnav_last_error(NULL)) > 0);
  CHECK(base == NULL);

  CHECK_STATUS(NULL, intentnav_base_tick(NULL, 0.0), INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK_STATUS(NULL, intentnav_base_get_status(NULL, &st), INTENTNAV_ERROR_NULL_ARGUMENT);
  base = make_sim_base();
  CHECK_STATUS(NULL, intentnav_base_set_velocity(base, NAN, 0, 0, 0.0), INTENTNAV_ERROR_NON_FINITE);
  CHECK(strstr(intentnav_base_last_error(base), "not finite") != NULL);
  CHECK_STATUS(NULL, intentnav_base_tick(base, INFINITY), INTENTNAV_ERROR_NON_FINITE);
  CHECK_OK(NULL, intentnav_base_tick(base, 1.0));
  CHECK_STATUS(NULL, intentnav_base_tick(base, 0.5), INTENTNAV_ERROR_TIME_BACKWARDS);
  CHECK(intentnav_sim_can_base_set(g_sim, 99, 1) == INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(intentnav_sim_last_error(), "99") != NULL);
  CHECK(intentnav_sim_can_base_velocity(g_sim, &vx, NULL, &wz) == INTENTNAV_ERROR_NULL_ARGUMENT);
  {
    intentnav_sim_can_base* other = NULL;
    CHECK(intentnav_sim_can_base_create(&c, INTENTNAV_API_VERSION + 10000, &other) ==
          INTENTNAV_ERROR_VERSION_MISMATCH);
    CHECK(other == NULL);
  }
  CHECK_STATUS(NULL, intentnav_base_follow(base, NULL), INTENTNAV_ERROR_NULL_ARGUMENT);
  CHECK_STATUS(NULL, intentnav_base_set_update(base, NULL, 1.0), INTENTNAV_ERROR_NULL_ARGUMENT);
  memset(&st, 0, sizeof st);
  st.struct_size = 4;
  CHECK_STATUS(NULL, intentnav_base_get_status(base, &st), INTENTNAV_ERROR_STRUCT_SIZE);
  (void)vy;
  destroy_sim_base(base);
  intentnav_base_destroy(NULL);
  intentnav_sim_can_base_destroy(NULL);
}

static void test_create_from_file(void) {
  intentnav_base* base = NULL;
  intentnav_base_status st;
  char path[512];
  FILE* f;
  double now = 0.0;
  int i;
  snprintf(path, sizeof path, "%s/intentnav_base_test_%d.yaml", "/tmp", (int)getpid_portable());
  f = fopen(path, "w");
  CHECK(f != NULL);
  if (f == NULL) return;
  fputs(
      "base:\n  protocol: cia402\n  transport: sim\n  limits: {max_vx: 0.4, max_vy: 0.2}\n"
      "  cia402: {wheel_signs: [1, -1, 1, -1], heartbeat_period_ms: 50}\n",
      f);
  fclose(f);
  {
    intentnav_can_transport t;
    CHECK_OK(NULL, intentnav_sim_can_base_create_from_file(path, INTENTNAV_API_VERSION, &g_sim));
    CHECK(intentnav_sim_can_base_transport(g_sim, &t) == INTENTNAV_OK);
    CHECK_OK(NULL, intentnav_base_create_from_file_with_transport(path, &t, INTENTNAV_API_VERSION,
                                                                  &base));
  }
  CHECK_OK(NULL, intentnav_base_enable(base, now));
  for (i = 0; i < 100 && status_of(base).state != INTENTNAV_BASE_READY; ++i) {
    now += 0.01;
    CHECK(intentnav_base_tick(base, now) == INTENTNAV_OK);
  }
  run(base, &now, 2.0, 1.0, 0.0);
  st = status_of(base);
  CHECK(st.state == INTENTNAV_BASE_READY);
  CHECK(fabs(st.commanded_vx - 0.4) < 1e-9); /* the file's limit */
  destroy_sim_base(base);
  base = NULL;
  /* "transport: sim" without a plug-in: gone from the shipped library in 1.0. */
  CHECK_STATUS(NULL, intentnav_base_create_from_file(path, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK(base == NULL);
  f = fopen(path, "w");
  CHECK(f != NULL);
  if (f == NULL) return;
  fputs("base:\n  limits: {max_speed: 1}\n", f);
  fclose(f);
  CHECK_STATUS(NULL, intentnav_base_create_from_file(path, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_CONFIG_UNKNOWN_KEY);
  CHECK(strstr(intentnav_last_error(NULL), "base.limits.max_speed") != NULL);
  CHECK(base == NULL);
  remove(path);
  CHECK_STATUS(NULL,
               intentnav_base_create_from_file("/nonexistent/b.yaml", INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_IO);
  CHECK_STATUS(NULL, intentnav_base_create_from_file(NULL, INTENTNAV_API_VERSION, &base),
               INTENTNAV_ERROR_NULL_ARGUMENT);
}

static void test_drive_watchdogs_and_faults(void) {
  intentnav_base* base = make_sim_base();
  intentnav_base_status st;
  double now = 0.0, vx = 0, vy = 0, wz = 0, last_command;
  int i;

  CHECK_OK(NULL, intentnav_base_enable(base, now));
  run(base, &now, 0.1, NAN, 0.0);
  st = status_of(base);
  CHECK(st.state == INTENTNAV_BASE_READY);
  CHECK(st.stop == INTENTNAV_BASE_STOP_IDLE);

  /* Limits: 2 m/s and 3 rad/s requested, 0.5 and 1.0 allowed, reached after the ramps. */
  run(base, &now, 1.5, 2.0, 3.0);
  st = status_of(base);
  CHECK(st.stop == INTENTNAV_BASE_STOP_NONE);
  CHECK(fabs(st.commanded_vx - 0.5) < 1e-9);
  CHECK(fabs(st.commanded_wz - 1.0) < 1e-9);
  CHECK(intentnav_sim_can_base_velocity(g_sim, &vx, &vy, &wz) == INTENTNAV_OK);
  CHECK(fabs(vx - 0.5) < 1e-3 && fabs(wz - 1.0) < 1e-3);
  CHECK(fabs(st.measured_vx - 0.5) < 1e-2);
  CHECK(st.commands_sent >= 70 && st.commands_sent <= 80); /* 50 Hz over 1.5 s */
  CHECK(st.bus_tx_frames > 0 && st.bus_rx_frames > 0 && st.bus_state == 0);
  CHECK(st.odometry_x > 0.2);

  /* Commands cease: zero within 0.3 s + one period + one tick. */
  last_command = now;
  run(base, &now, 0.5, NAN, 0.0);
  st = status_of(base);
  CHECK(st.stop == INTENTNAV_BASE_STOP_COMMAND_STALE);
  CHECK(st.watchdog_trips == 1);
  CHECK(st.last_trip_time - last_command > 0.3 - 1e-9);
  CHECK(st.last_trip_time - last_command <= 0.3 + 0.02 + 0.01 + 1e-9);
  CHECK(st.commanded_vx == 0.0 && st.commanded_wz == 0.0);
  CHECK(strstr(g_log, "COMMAND_STALE") != NULL);

  /* E-stop latches through fresh commands until released. */
  run(base, &now, 0.3, 0.3, 0.0);
  CHECK_OK(NULL, intentnav_base_estop(base, 1, now));
  run(base, &now, 0.3, 0.3, 0.0);
  st = status_of(base);
  CHECK(st.stop == INTENTNAV_BASE_STOP_ESTOP && st.commanded_vx == 0.0);
  CHECK(intentnav_sim_can_base_velocity(g_sim, &vx, &vy, &wz) == INTENTNAV_OK);
  CHECK(vx == 0.0);
  CHECK_OK(NULL, intentnav_base_estop(base, 0, now));
  run(base, &now, 0.5, 0.3, 0.0);
  CHECK(status_of(base).stop == INTENTNAV_BASE_STOP_NONE);

  /* A motor-driver fault on the base: FAULT with the bit named, cleared on request. */
  CHECK_OK(NULL, intentnav_sim_can_base_set(g_sim, INTENTNAV_SIM_CAN_FAULT, 1));
  run(base, &now, 0.1, 0.3, 0.0);
  st = status_of(base);
  CHECK(st.state == INTENTNAV_BASE_FAULT);
  CHECK(st.stop == INTENTNAV_BASE_STOP_DRIVER_NOT_READY);
  CHECK(strstr(st.fault, "motor_driver") != NULL);
  CHECK(st.fault_code == 0x0100);
  CHECK(st.commanded_vx == 0.0);
  CHECK_OK(NULL, intentnav_base_clear_fault(base, now));
  run(base, &now, 0.2, 0.3, 0.0);
  CHECK(status_of(base).state == INTENTNAV_BASE_READY);

  /* RC override, then a power cycle: re-enabled without another enable call. */
  CHECK_OK(NULL, intentnav_sim_can_base_set(g_sim, INTENTNAV_SIM_CAN_RC_OVERRIDE, 1));
  run(base, &now, 0.1, 0.3, 0.0);
  CHECK(status_of(base).state == INTENTNAV_BASE_OVERRIDDEN);
  CHECK_OK(NULL, intentnav_sim_can_base_set(g_sim, INTENTNAV_SIM_CAN_RC_OVERRIDE, 0));
  run(base, &now, 0.1, 0.3, 0.0);
  CHECK(status_of(base).state == INTENTNAV_BASE_OVERRIDDEN); /* latched until clear_fault */
  CHECK_OK(NULL, intentnav_base_clear_fault(base, now));
  CHECK_OK(NULL, intentnav_sim_can_base_set(g_sim, INTENTNAV_SIM_CAN_POWER_CYCLE, 0));
  run(base, &now, 0.5, 0.3, 0.0);
  st = status_of(base);
  CHECK(st.state == INTENTNAV_BASE_READY);
  CHECK(st.stop == INTENTNAV_BASE_STOP_NONE);

  /* The base goes silent: feedback watchdog. */
  CHECK_OK(NULL, intentnav_sim_can_base_set(g_sim, INTENTNAV_SIM_CAN_SILENT, 1));
  for (i = 0; i < 40; ++i) {
    now += 0.01;
    CHECK(intentnav_base_set_velocity(base, 0.3, 0.0, 0.0, now) == INTENTNAV_OK);
    (void)intentnav_base_tick(base, now);
  }
  st = status_of(base);
  CHECK(st.stop == INTENTNAV_BASE_STOP_FEEDBACK_STALE);
  CHECK(st.last_trip_time - st.last_feedback <= 0.3 + 0.01 + 1e-9);
  CHECK(st.commanded_vx == 0.0);
  destroy_sim_base(base);
}

static void test_waypoint_mode(void) {
  intentnav_navigator* nav = NULL;
  intentnav_base* base = make_sim_base();
  intentnav_update_result u;
  double now = 0.0;
  int i;
  CHECK_OK(NULL, intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, &nav));
  CHECK_OK(NULL, intentnav_base_follow(base, nav));
  CHECK_STATUS(NULL, intentnav_base_set_velocity(base, 0.1, 0, 0, now), INTENTNAV_ERROR_NOT_READY);
  CHECK_OK(NULL, intentnav_base_enable(base, now));
  memset(&u, 0, sizeof u);
  u.struct_size = sizeof u;
  u.state = INTENTNAV_STATE_IDLE;
  for (i = 0; i < 30; ++i) {
    now += 0.01;
    CHECK(intentnav_base_set_update(base, &u, now) == INTENTNAV_OK);
    CHECK(intentnav_base_set_pose(base, 1.0, 2.0, 0.0, now) == INTENTNAV_OK);
    CHECK(intentnav_base_tick(base, now) == INTENTNAV_OK);
  }
  CHECK(status_of(base).stop == INTENTNAV_BASE_STOP_NONE);
  CHECK(status_of(base).commanded_vx == 0.0); /* idle navigator: stand still */
  u.state = 42;
  CHECK_STATUS(NULL, intentnav_base_set_update(base, &u, now), INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK_STATUS(NULL, intentnav_base_set_pose(base, NAN, 0, 0, now), INTENTNAV_ERROR_NON_FINITE);
  destroy_sim_base(base);
  intentnav_navigator_destroy(nav);
}

/* The mecanum base on two simulated CiA 402 drives: enable chain, lateral motion, a drive
 * fault with its CiA 402 code, fault reset and re-enable. */
static void test_cia402_mecanum(void) {
  intentnav_base_config c;
  intentnav_base* base = NULL;
  intentnav_base_status st;
  double now = 0.0, vx = 0, vy = 0, wz = 0;
  int i;
  intentnav_base_config_init(&c);
  c.protocol = INTENTNAV_BASE_CIA402_MECANUM;
  c.max_vy = 0.3;
  base = make_sim_base_from(&c);
  CHECK_OK(NULL, intentnav_base_enable(base, now));
  for (i = 0; i < 100 && status_of(base).state != INTENTNAV_BASE_READY; ++i) {
    now += 0.01;
    CHECK(intentnav_base_tick(base, now) == INTENTNAV_OK);
  }
  CHECK(status_of(base).state == INTENTNAV_BASE_READY);
  run(base, &now, 0.2, 0.0, 0.0);
  /* Sideways at 0.2 m/s: only a mecanum base can. */
  for (i = 0; i < 150; ++i) {
    now += 0.01;
    CHECK(intentnav_base_set_velocity(base, 0.0, 0.2, 0.0, now) == INTENTNAV_OK);
    CHECK(intentnav_base_tick(base, now) == INTENTNAV_OK);
  }
  CHECK(intentnav_sim_can_base_velocity(g_sim, &vx, &vy, &wz) == INTENTNAV_OK);
  CHECK(fabs(vy - 0.2) < 0.01 && fabs(vx) < 0.01 && fabs(wz) < 0.02);
  st = status_of(base);
  CHECK(fabs(st.measured_vy - 0.2) < 0.01);
  CHECK(st.odometry_y > 0.1);
  CHECK_STATUS(NULL, intentnav_sim_can_base_set(g_sim, INTENTNAV_SIM_CAN_RC_OVERRIDE, 1),
               INTENTNAV_ERROR_INVALID_ARGUMENT);
  CHECK_OK(NULL, intentnav_sim_can_base_set(g_sim, INTENTNAV_SIM_CAN_FAULT, 1));
  run(base, &now, 0.2, 0.1, 0.0);
  st = status_of(base);
  CHECK(st.state == INTENTNAV_BASE_FAULT);
  CHECK(st.fault_code == 0x2310);
  CHECK(st.commanded_vx == 0.0);
  CHECK_OK(NULL, intentnav_base_clear_fault(base, now));
  for (i = 0; i < 150 && status_of(base).state != INTENTNAV_BASE_READY; ++i) {
    now += 0.01;
    CHECK(intentnav_base_tick(base, now) == INTENTNAV_OK);
  }
  CHECK(status_of(base).state == INTENTNAV_BASE_READY);
  destroy_sim_base(base);
}

int main(void) {
  const char* verbose = getenv("CAPI_TEST_VERBOSE");
  g_verbose = verbose != NULL && verbose[0] != '\0' && verbose[0] != '0';
  g_log[0] = '\0';
  intentnav_set_log_callback(on_log, NULL, INTENTNAV_LOG_INFO);
  test_config_and_bad_input();
  test_drive_watchdogs_and_faults();
  test_waypoint_mode();
  test_cia402_mecanum();
  test_create_from_file();
  test_transport_plugin();
  intentnav_set_log_callback(NULL, NULL, INTENTNAV_LOG_WARN);
  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
