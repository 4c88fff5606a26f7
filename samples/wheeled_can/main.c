/* wheeled_can: ObjectNav on a CAN-bus wheeled base, written as a vendor's firmware loop
 * against the installed C API only (intentnav.h, intentnav_sim.h).
 *
 * In simulation (the default) the robot is the simulator's library: a synthetic house
 * renders depth, RGB and detections at the robot's camera, and a simulated AgileX UGV v2
 * chassis (or two CiA 402 mecanum drives) answers on an in-process CAN bus plugged into
 * intentnav_base as a transport plug-in, the way a vendor plugs in its own CAN stack.
 * The loop: sensors at 5 Hz -> intentnav_navigator_push_* -> intentnav_navigator_update ->
 * intentnav_base in waypoint mode (the SDK's planner and path follower, limits, watchdogs)
 * -> protocol frames -> the base drives the twist -> the world moves the robot.
 * With --robot it talks to a real base instead (the base file's transport: SocketCAN or
 * slcan) and runs the bring-up check: enable, hold zero or a slow test twist, status at 1 Hz.
 */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fdopen, nanosleep, clock_gettime */
#include <intentnav/intentnav.h>
#include <intentnav/intentnav_sim.h>

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef INTENTNAV_SAMPLE_CONFIG_DIR
#define INTENTNAV_SAMPLE_CONFIG_DIR "/usr/share/intentnav/configs"
#endif

#define WIDTH 640
#define HEIGHT 480
#define MAX_DETECTIONS 64
#define TICK_S 0.02  /* 50 Hz: the base's command rate */
#define FRAME_S 0.20 /* 5 Hz: camera frames and navigator updates */

static float g_depth[WIDTH * HEIGHT];
static uint8_t g_rgb[WIDTH * HEIGHT * 3];
static intentnav_detection g_detections[MAX_DETECTIONS];
static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

typedef struct options {
  char config[512];      /* navigator YAML */
  char base_config[512]; /* base YAML (configs/platform) */
  const char* selector;
  const char* split;
  const char* out_dir;
  unsigned house, first, count;
  double max_seconds;
  int robot;             /* real base: bring-up check */
  const char* transport; /* robot: replaces the base file's transport (NULL: the file's) */
  unsigned bitrate;      /* robot: slcan bit/s with --slcan-device (0: the file's) */
  double duration, test_vx, test_wz;
} options;

static int fail(const char* what, intentnav_status s, const char* detail) {
  fprintf(stderr, "wheeled_can: %s failed: %s%s%s\n", what, intentnav_status_name(s),
          detail != NULL && detail[0] != '\0' ? ": " : "", detail != NULL ? detail : "");
  return 1;
}

/* One camera frame and the pose it was taken at, into the navigator. */
static intentnav_status push_sensors(intentnav_navigator* nav, intentnav_sim_episode* e,
                                     const intentnav_sim_episode_info* info, double x, double y,
                                     double yaw) {
  intentnav_sim_frame f;
  intentnav_pose p;
  intentnav_depth_frame d;
  intentnav_rgb_frame r;
  size_t n = 0;
  intentnav_status s;
  memset(&f, 0, sizeof f);
  f.struct_size = sizeof f;
  f.depth = g_depth;
  f.depth_size = sizeof g_depth;
  f.rgb = g_rgb;
  f.rgb_size = sizeof g_rgb;
  if ((s = intentnav_sim_episode_render(e, &f)) != INTENTNAV_OK) return s;
  memset(&p, 0, sizeof p);
  p.struct_size = sizeof p;
  p.stamp = f.stamp;
  p.position[0] = x;
  p.position[1] = y;
  p.orientation[0] = cos(0.5 * yaw); /* w, x, y, z: a rotation about z */
  p.orientation[3] = sin(0.5 * yaw);
  if ((s = intentnav_navigator_push_pose(nav, &p)) != INTENTNAV_OK) return s;
  memset(&d, 0, sizeof d);
  d.struct_size = sizeof d;
  d.stamp = f.stamp;
  d.data = g_depth;
  d.data_size = sizeof g_depth;
  d.width = WIDTH;
  d.height = HEIGHT;
  d.encoding = INTENTNAV_DEPTH_FLOAT32_M;
  d.fx = info->fx;
  d.fy = info->fy;
  d.cx = info->cx;
  d.cy = info->cy;
  d.has_camera_pose = 1; /* the camera's own pose: no extrinsics to configure */
  memcpy(d.camera_position, f.camera_position, sizeof d.camera_position);
  memcpy(d.camera_orientation, f.camera_orientation, sizeof d.camera_orientation);
  if ((s = intentnav_navigator_push_depth(nav, &d)) != INTENTNAV_OK) return s;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.stamp = f.stamp;
  r.data = g_rgb;
  r.data_size = sizeof g_rgb;
  r.width = WIDTH;
  r.height = HEIGHT;
  r.encoding = INTENTNAV_PIXEL_RGB8;
  if ((s = intentnav_navigator_push_rgb(nav, &r)) != INTENTNAV_OK) return s;
  g_detections[0].struct_size = sizeof g_detections[0];
  if ((s = intentnav_sim_episode_get_detections(e, g_detections, MAX_DETECTIONS, &n)) !=
      INTENTNAV_OK)
    return s;
  return intentnav_navigator_push_detections(nav, f.stamp, n > 0 ? g_detections : NULL, n);
}

static const char* state_name(int32_t state) {
  static const char* names[] = {"IDLE", "SWEEPING", "DECIDING", "NAVIGATING", "STOP", "EXHAUSTED"};
  return state >= 0 && state < 6 ? names[state] : "?";
}

static intentnav_base_status base_status(const intentnav_base* base) {
  intentnav_base_status st;
  memset(&st, 0, sizeof st);
  st.struct_size = sizeof st;
  (void)intentnav_base_get_status(base, &st);
  return st;
}

/* One ObjectNav episode: returns 0 on success, 2 on a failed episode, 1 on an error. */
static int run_episode(const options* o, intentnav_navigator* nav, unsigned index) {
  intentnav_sim_episode_config ec;
  intentnav_sim_episode* e = NULL;
  intentnav_sim_episode_info info;
  intentnav_sim_state st;
  intentnav_sim_metrics m;
  intentnav_sim_can_base* sim_base = NULL;
  intentnav_can_transport bus;
  intentnav_base* base = NULL;
  intentnav_update_result u;
  intentnav_status s;
  double next_frame = 0.0, next_print = 0.0;
  int32_t nav_state = INTENTNAV_STATE_IDLE, rc = 1;
  char path[600];

  intentnav_sim_episode_config_init(&ec);
  ec.split = o->split;
  ec.house_index = o->house;
  ec.episode_index = index;
  ec.motion_profile = INTENTNAV_SIM_WHEELED;
  if ((s = intentnav_sim_episode_create(&ec, INTENTNAV_API_VERSION, &e)) != INTENTNAV_OK)
    return fail("episode", s, intentnav_sim_last_error());
  memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  (void)intentnav_sim_episode_get_info(e, &info);
  printf("episode %s: find a %s, %.1f m away (geodesic)\n", info.episode_id, info.goal,
         info.geodesic_distance);

  /* A powered-up base at the start and a fresh host stack for every episode. */
  if ((s = intentnav_sim_can_base_create_from_file(o->base_config, INTENTNAV_API_VERSION,
                                                   &sim_base)) != INTENTNAV_OK) {
    fail("simulated base", s, intentnav_sim_last_error());
    goto done;
  }
  memset(&bus, 0, sizeof bus);
  bus.struct_size = sizeof bus;
  (void)intentnav_sim_can_base_transport(sim_base, &bus);
  if ((s = intentnav_base_create_from_file_with_transport(
           o->base_config, &bus, INTENTNAV_API_VERSION, &base)) != INTENTNAV_OK) {
    fail("base controller", s, intentnav_last_error(NULL));
    goto done;
  }
  if ((s = intentnav_navigator_reset(nav)) != INTENTNAV_OK ||
      (s = intentnav_navigator_set_goal(nav, info.goal)) != INTENTNAV_OK ||
      (s = intentnav_base_follow(base, nav)) != INTENTNAV_OK) {
    fail("episode start", s, intentnav_last_error(nav));
    goto done;
  }
  (void)intentnav_base_enable(base, 0.0);

  for (;;) {
    memset(&st, 0, sizeof st);
    st.struct_size = sizeof st;
    (void)intentnav_sim_episode_get_state(e, &st);
    if (st.done || g_stop || st.time >= o->max_seconds) break;
    if (st.time >= next_frame - 1e-9) {
      next_frame += FRAME_S;
      /* Localisation: the simulator's true pose stands in for the robot's SLAM. */
      if ((s = push_sensors(nav, e, &info, st.x, st.y, st.yaw)) != INTENTNAV_OK) {
        fail("sensor frame", s, intentnav_last_error(nav));
        goto done;
      }
      memset(&u, 0, sizeof u);
      u.struct_size = sizeof u;
      if ((s = intentnav_navigator_update(nav, st.time, &u)) != INTENTNAV_OK) {
        fail("update", s, intentnav_last_error(nav));
        goto done;
      }
      /* Sim time runs faster than the selector's wall clock: wait for a decision in flight
       * so runs repeat exactly (a robot's loop would not wait). */
      if (intentnav_navigator_wait_for_decision(nav, 10.0) == INTENTNAV_OK)
        (void)intentnav_navigator_update(nav, st.time, &u);
      nav_state = u.state;
      (void)intentnav_base_set_update(base, &u, st.time);
      if (u.state == INTENTNAV_STATE_STOP || u.state == INTENTNAV_STATE_EXHAUSTED) break;
    }
    (void)intentnav_base_set_pose(base, st.x, st.y, st.yaw, st.time);
    if ((s = intentnav_base_tick(base, st.time)) != INTENTNAV_OK &&
        s != INTENTNAV_ERROR_NOT_READY) {
      fail("base tick", s, intentnav_base_last_error(base));
      goto done;
    }
    if (st.time >= next_print) {
      intentnav_base_status bs = base_status(base);
      next_print += 10.0;
      printf("  t=%5.1f s  navigator %-10s  base stop %d  cmd vx %.2f vy %.2f wz %.2f\n", st.time,
             state_name(nav_state), (int)bs.stop, bs.commanded_vx, bs.commanded_vy,
             bs.commanded_wz);
      fflush(stdout);
    }
    {
      double vx = 0.0, vy = 0.0, wz = 0.0;
      (void)intentnav_sim_can_base_velocity(sim_base, &vx, &vy, &wz); /* what the wheels drove */
      if ((s = intentnav_sim_episode_step_velocity(e, vx, vy, wz, TICK_S)) != INTENTNAV_OK) break;
    }
  }
  if (nav_state == INTENTNAV_STATE_STOP) (void)intentnav_sim_episode_step(e, INTENTNAV_ACTION_STOP);

  memset(&m, 0, sizeof m);
  m.struct_size = sizeof m;
  (void)intentnav_sim_episode_get_metrics(e, &m);
  {
    intentnav_base_status bs = base_status(base);
    printf("  %s  %s, SPL %.2f, %.1f s sim, path %.1f m, %.2f m from a view point\n",
           m.success ? "SUCCESS" : "FAILURE", state_name(nav_state), m.spl, st.time, m.path_length,
           m.final_view_point_distance);
    printf(
        "  base: %llu commands, bus tx %llu rx %llu errors %llu, watchdog trips %llu, "
        "collisions %d\n",
        (unsigned long long)bs.commands_sent, (unsigned long long)bs.bus_tx_frames,
        (unsigned long long)bs.bus_rx_frames, (unsigned long long)bs.bus_error_frames,
        (unsigned long long)bs.watchdog_trips, (int)m.collisions);
  }
  snprintf(path, sizeof path, "%s/wheeled_can_house%u_ep%u.png", o->out_dir, o->house, index);
  if (intentnav_navigator_save_bev_png(nav, 1, path) == INTENTNAV_OK) printf("  map: %s\n", path);
  rc = m.success ? 0 : 2;
done:
  intentnav_base_destroy(base); /* before the transport it uses */
  intentnav_sim_can_base_destroy(sim_base);
  intentnav_sim_episode_destroy(e);
  return rc;
}

static int run_simulation(const options* o) {
  intentnav_navigator* nav = NULL;
  intentnav_status s;
  unsigned i, successes = 0, ran = 0;
  char mkdir_cmd[600];
  if ((s = intentnav_navigator_create_from_file(o->config, INTENTNAV_API_VERSION, &nav)) !=
      INTENTNAV_OK)
    return fail("navigator", s, intentnav_last_error(NULL));
  if (o->selector != NULL &&
      (s = intentnav_navigator_load_selector(nav, o->selector)) != INTENTNAV_OK) {
    fail("selector", s, intentnav_last_error(nav));
    intentnav_navigator_destroy(nav);
    return 1;
  }
  snprintf(mkdir_cmd, sizeof mkdir_cmd, "mkdir -p '%s'", o->out_dir);
  if (system(mkdir_cmd) != 0) fprintf(stderr, "wheeled_can: cannot create %s\n", o->out_dir);
  for (i = o->first; i < o->first + o->count && !g_stop; ++i) {
    int rc = run_episode(o, nav, i);
    if (rc == 1) break;
    ++ran;
    successes += rc == 0;
  }
  printf("wheeled_can: %u of %u episodes succeeded\n", successes, ran);
  intentnav_navigator_destroy(nav);
  return ran == o->count && successes == ran ? 0 : 2;
}

static double wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Bring-up on a real base: enable, stream the test twist at 50 Hz through the controller's
 * limits and watchdogs, print status once a second; on Ctrl-C or after --duration latch the
 * e-stop (zero at once). */
/* The base file with its transport (and slcan bit rate) lines replaced, in a temporary
 * file: the controller reads every other option (limits, node ids, watchdogs) from it. */
static int override_transport(const options* o, char* path, size_t size) {
  char line[1024];
  FILE *in = fopen(o->base_config, "r"), *out;
  int fd;
  snprintf(path, size, "/tmp/intentnav_wheeled_can_XXXXXX");
  fd = mkstemp(path);
  if (in == NULL || fd < 0 || (out = fdopen(fd, "w")) == NULL) {
    if (in != NULL) fclose(in);
    fprintf(stderr, "wheeled_can: cannot copy %s with the new transport\n", o->base_config);
    return 1;
  }
  while (fgets(line, sizeof line, in) != NULL) {
    const char* key = line + strspn(line, " ");
    int indent = (int)(key - line);
    if (strncmp(key, "transport:", 10) == 0)
      fprintf(out, "%*stransport: %s\n", indent, "", o->transport);
    else if (o->bitrate > 0 && strncmp(key, "slcan_bitrate:", 14) == 0)
      fprintf(out, "%*sslcan_bitrate: %u\n", indent, "", o->bitrate);
    else
      fputs(line, out);
  }
  fclose(in);
  fclose(out);
  return 0;
}

static int run_robot(const options* o) {
  intentnav_base* base = NULL;
  intentnav_status s;
  double t0 = wall_seconds(), now = 0.0, next_print = 0.0;
  struct timespec tick = {0, 10 * 1000 * 1000};
  char copy[64] = "";
  const char* file = o->base_config;
  if (o->transport != NULL) {
    if (override_transport(o, copy, sizeof copy) != 0) return 1;
    file = copy;
  }
  s = intentnav_base_create_from_file(file, INTENTNAV_API_VERSION, &base);
  if (copy[0] != '\0') remove(copy);
  if (s != INTENTNAV_OK) return fail(o->base_config, s, intentnav_last_error(NULL));
  printf("base from %s: enabling; Ctrl-C stops it\n", o->base_config);
  (void)intentnav_base_enable(base, 0.0);
  while (!g_stop && now < o->duration) {
    now = wall_seconds() - t0;
    (void)intentnav_base_set_velocity(base, o->test_vx, 0.0, o->test_wz, now);
    (void)intentnav_base_tick(base, now);
    if (now >= next_print) {
      intentnav_base_status st = base_status(base);
      next_print += 1.0;
      printf("t=%5.1f  state %d stop %d  measured vx %.2f wz %.2f  odometry (%.2f, %.2f)  %s\n",
             now, (int)st.state, (int)st.stop, st.measured_vx, st.measured_wz, st.odometry_x,
             st.odometry_y, st.fault);
      fflush(stdout);
    }
    nanosleep(&tick, NULL);
  }
  (void)intentnav_base_estop(base, 1, wall_seconds() - t0);
  (void)intentnav_base_tick(base, wall_seconds() - t0);
  printf("e-stop latched\n");
  intentnav_base_destroy(base);
  return 0;
}

static void usage(void) {
  printf(
      "usage: intentnav_wheeled_can [options]\n"
      "  --config PATH       navigator YAML (default <configs>/habitat_sim.yaml)\n"
      "  --base-config PATH  base YAML (default <configs>/platform/agilex_scout.yaml)\n"
      "  --protocol NAME     agilex | cia402: picks the shipped base file\n"
      "  --selector NAME     nearest (default), learned, heading, random or a module\n"
      "  --split NAME        train | val (default) | test\n"
      "  --house N --episode N --episodes N   house index in the split, first episode, count\n"
      "  --max-seconds S     sim time per episode (default 125)\n"
      "  --out DIR           folder for the map pictures (default out/wheeled_can)\n"
      "  --robot             real base (the base file's transport): bring-up check\n"
      "  --can-interface IF | --slcan-device DEV [--bitrate N]   robot on another transport\n"
      "  --duration S --test-vx V --test-wz W   bring-up length and test twist\n");
}

int main(int argc, char** argv) {
  options o;
  char transport[300];
  int i;
  memset(&o, 0, sizeof o);
  snprintf(o.config, sizeof o.config, "%s/habitat_sim.yaml", INTENTNAV_SAMPLE_CONFIG_DIR);
  snprintf(o.base_config, sizeof o.base_config, "%s/platform/agilex_scout.yaml",
           INTENTNAV_SAMPLE_CONFIG_DIR);
  o.selector = "nearest";
  o.split = "val";
  o.out_dir = "out/wheeled_can";
  o.house = 3; /* val house 100003: episode 1 is a plant 2 m away */
  o.first = 1;
  o.count = 1;
  o.max_seconds = 125.0;
  o.duration = 10.0;
  for (i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    int takes = 1;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage();
      return 0;
    } else if (strcmp(a, "--robot") == 0) {
      o.robot = 1;
      takes = 0;
    } else if (v == NULL) {
      fprintf(stderr, "wheeled_can: %s needs a value (--help)\n", a);
      return 1;
    } else if (strcmp(a, "--config") == 0) {
      snprintf(o.config, sizeof o.config, "%s", v);
    } else if (strcmp(a, "--base-config") == 0) {
      snprintf(o.base_config, sizeof o.base_config, "%s", v);
    } else if (strcmp(a, "--protocol") == 0) {
      if (strcmp(v, "agilex") != 0 && strcmp(v, "cia402") != 0) {
        fprintf(stderr, "wheeled_can: --protocol is agilex or cia402\n");
        return 1;
      }
      snprintf(o.base_config, sizeof o.base_config, "%s/platform/%s.yaml",
               INTENTNAV_SAMPLE_CONFIG_DIR,
               strcmp(v, "cia402") == 0 ? "cia402_mecanum" : "agilex_scout");
    } else if (strcmp(a, "--selector") == 0) {
      o.selector = v;
    } else if (strcmp(a, "--split") == 0) {
      o.split = v;
    } else if (strcmp(a, "--house") == 0) {
      o.house = (unsigned)strtoul(v, NULL, 10);
    } else if (strcmp(a, "--episode") == 0) {
      o.first = (unsigned)strtoul(v, NULL, 10);
    } else if (strcmp(a, "--episodes") == 0) {
      o.count = (unsigned)strtoul(v, NULL, 10);
    } else if (strcmp(a, "--max-seconds") == 0) {
      o.max_seconds = atof(v);
    } else if (strcmp(a, "--out") == 0) {
      o.out_dir = v;
    } else if (strcmp(a, "--can-interface") == 0 || strcmp(a, "--slcan-device") == 0) {
      snprintf(transport, sizeof transport, "%s:%s",
               strcmp(a, "--can-interface") == 0 ? "socketcan" : "slcan", v);
      o.transport = transport;
      o.robot = 1;
    } else if (strcmp(a, "--bitrate") == 0) {
      o.bitrate = (unsigned)strtoul(v, NULL, 10);
    } else if (strcmp(a, "--duration") == 0) {
      o.duration = atof(v);
    } else if (strcmp(a, "--test-vx") == 0) {
      o.test_vx = atof(v);
    } else if (strcmp(a, "--test-wz") == 0) {
      o.test_wz = atof(v);
    } else {
      fprintf(stderr, "wheeled_can: unknown option %s (--help)\n", a);
      return 1;
    }
    i += takes;
  }
  if (o.count == 0 || !(o.max_seconds > 0.0)) {
    fprintf(stderr, "wheeled_can: --episodes and --max-seconds must be positive\n");
    return 1;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  return o.robot ? run_robot(&o) : run_simulation(&o);
}
