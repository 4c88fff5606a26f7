/*
 * c_consumer: the smallest vendor program against the *installed* SDK (only
 * <intentnav/intentnav.h>, linked with find_package(IntentNav) or pkg-config). It checks the
 * version handshake, maps a flat floor seen by a level depth camera, counts frontiers, and
 * drives the built-in simulated CAN base through the watchdog. Exit status 0 on success.
 */
#include <intentnav/intentnav.h>
#include <stdio.h>
#include <string.h>

static int fail(const char* what) {
  fprintf(stderr, "c_consumer: %s: %s\n", what, intentnav_last_error(NULL));
  return 1;
}

int main(void) {
  intentnav_navigator* nav = NULL;
  intentnav_base* base = NULL;
  intentnav_base_config cfg;
  intentnav_base_status st;
  static float depth[480][640];
  double now = 0.0;
  size_t frontiers = 0;
  int i, u, v;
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

  intentnav_base_config_init(&cfg); /* AgileX, transport "sim" */
  if (intentnav_base_create(&cfg, INTENTNAV_API_VERSION, &base) != INTENTNAV_OK)
    return fail("base_create");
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
  if (st.state != INTENTNAV_BASE_READY || st.stop != INTENTNAV_BASE_STOP_COMMAND_STALE)
    return fail("base did not stop on the watchdog");
  printf("ok\n");
  return 0;
}
