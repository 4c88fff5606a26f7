/*
 * c_consumer: the smallest vendor program against the *installed* SDK (only
 * <intentnav/intentnav.h> and <intentnav/intentnav_sim.h>, linked with find_package(IntentNav
 * COMPONENTS sim) or pkg-config). It checks the version handshake, maps a flat floor seen by
 * a level depth camera, counts frontiers, and, built with INTENTNAV_CONSUMER_WITH_SIM (its
 * CMakeLists does), drives the simulator's AgileX base (a transport plug-in of the base
 * controller, as a vendor's own CAN stack would be) through the watchdog. Without it, the
 * program needs only <intentnav/intentnav.h> and libintentnav (the firmware guide's example).
 * Exit status 0 on success.
 */
#include <intentnav/intentnav.h>
#ifdef INTENTNAV_CONSUMER_WITH_SIM
#include <intentnav/intentnav_sim.h>
#endif
#include <stdio.h>
#include <string.h>

static int fail(const char* what) {
  fprintf(stderr, "c_consumer: %s: %s\n", what, intentnav_last_error(NULL));
  return 1;
}

#ifdef INTENTNAV_CONSUMER_WITH_SIM
/* The base controller on the simulator's AgileX base: commands flow, then stop, and the
 * watchdog must zero the base. */
static int drive_simulated_base(void) {
  intentnav_base* base = NULL;
  intentnav_sim_can_base* sim = NULL;
  intentnav_can_transport bus;
  intentnav_base_config cfg;
  intentnav_base_status st;
  double now = 0.0;
  int i;
  intentnav_base_config_init(&cfg); /* AgileX */
  if (intentnav_sim_can_base_create(&cfg, INTENTNAV_API_VERSION, &sim) != INTENTNAV_OK ||
      intentnav_sim_can_base_transport(sim, &bus) != INTENTNAV_OK) {
    fprintf(stderr, "c_consumer: simulated base: %s\n", intentnav_sim_last_error());
    return 1;
  }
  if (intentnav_base_create_with_transport(&cfg, &bus, INTENTNAV_API_VERSION, &base) !=
      INTENTNAV_OK)
    return fail("base_create_with_transport");
  intentnav_base_enable(base, now);
  for (i = 0; i < 100; ++i) {
    now += 0.01;
    intentnav_base_set_velocity(base, 0.3, 0.0, 0.0, now);
    intentnav_base_tick(base, now);
  }
  for (i = 0; i < 50; ++i) { /* commands stop: the watchdog must zero the base */
    now += 0.01;
    intentnav_base_tick(base, now);
  }
  memset(&st, 0, sizeof st);
  st.struct_size = sizeof st;
  intentnav_base_get_status(base, &st);
  printf("base: state %d, stop %d, %llu commands, watchdog trips %llu\n", (int)st.state,
         (int)st.stop, (unsigned long long)st.commands_sent, (unsigned long long)st.watchdog_trips);
  intentnav_base_destroy(base);
  intentnav_sim_can_base_destroy(sim);
  if (st.state != INTENTNAV_BASE_READY || st.stop != INTENTNAV_BASE_STOP_COMMAND_STALE)
    return fail("base did not stop on the watchdog");
  return 0;
}
#endif

int main(void) {
  intentnav_navigator* nav = NULL;
  static float depth[480][640];
  size_t frontiers = 0;
  int u, v;
  printf("IntentNav %s (built against %d.%d.%d)\n", intentnav_version_string(),
         INTENTNAV_VERSION_MAJOR, INTENTNAV_VERSION_MINOR, INTENTNAV_VERSION_PATCH);
  if (intentnav_navigator_create(NULL, INTENTNAV_API_VERSION + 10000, &nav) !=
      INTENTNAV_ERROR_VERSION_MISMATCH)
    return fail("a mismatched major version was not refused");
  if (intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, &nav) != INTENTNAV_OK)
    return fail("navigator_create");
  {
    /* Camera 0.88 m above a flat floor, looking along +x: depth of the floor rows. */
    const double fx = 320.0 / 0.8243, cy = 239.5;
    intentnav_pose pose;
    intentnav_depth_frame f;
    for (v = 0; v < 480; ++v)
      for (u = 0; u < 640; ++u) depth[v][u] = v > cy + 1 ? (float)(0.88 * fx / (v - cy)) : 0.f;
    memset(&pose, 0, sizeof pose);
    pose.struct_size = sizeof pose;
    pose.orientation[0] = 1.0;
    if (intentnav_navigator_push_pose(nav, &pose) != INTENTNAV_OK) return fail("push_pose");
    memset(&f, 0, sizeof f);
    f.struct_size = sizeof f;
    f.data = depth;
    f.width = 640;
    f.height = 480;
    f.encoding = INTENTNAV_DEPTH_FLOAT32_M;
    f.fx = f.fy = fx;
    f.cx = 319.5;
    f.cy = cy;
    if (intentnav_navigator_push_depth(nav, &f) != INTENTNAV_OK) return fail("push_depth");
    if (intentnav_navigator_update_frontiers(nav, &frontiers) != INTENTNAV_OK)
      return fail("update_frontiers");
  }
  printf("frontiers after one frame: %zu\n", frontiers);
  intentnav_navigator_destroy(nav);
  if (frontiers == 0) return fail("no frontier in front of the camera");

#ifdef INTENTNAV_CONSUMER_WITH_SIM
  if (drive_simulated_base() != 0) return 1;
#endif
  printf("ok\n");
  return 0;
}
