/* What the DDS samples share (sample_common.h). */
#define _POSIX_C_SOURCE 200809L
#include "sample_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#define CAMERA_WIDTH 640
#define CAMERA_HEIGHT 480
#define MAX_DETECTIONS 256

static float g_depth[CAMERA_WIDTH * CAMERA_HEIGHT];
static uint8_t g_rgb[CAMERA_WIDTH * CAMERA_HEIGHT * 3];
static intentnav_detection g_detections[MAX_DETECTIONS];

static int parse_u32(const char* s, uint32_t* out) {
  char* end = NULL;
  unsigned long v = strtoul(s, &end, 10);
  if (end == s || *end != '\0' || v > 1000000ul) return 0;
  *out = (uint32_t)v;
  return 1;
}

static int parse_double(const char* s, double* out) {
  char* end = NULL;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || !isfinite(v)) return 0;
  *out = v;
  return 1;
}

static void usage(const char* name) {
  printf(
      "usage: %s [--split val|train|test] [--house N] [--episode N] [--episodes N]\n"
      "          [--out DIR] [--config PATH] [--selector NAME] [--max-seconds S]\n"
      "          [--camera-height M] [--domain N]\n"
      "       %s --network-interface IFACE [--duration S] [--vx M/S] [--wz RAD/S]\n"
      "  (bring-up on a real robot network, without the simulator)\n",
      name, name);
}

int sample_parse_args(int argc, char** argv, const char* name, sample_args* a) {
  int i;
  for (i = 1; i < argc; i += 2) { /* --key value pairs */
    const char* k = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    int ok = v != NULL;
    if (strcmp(k, "--help") == 0 || strcmp(k, "-h") == 0) {
      usage(name);
      return 1;
    }
    if (strcmp(k, "--split") == 0 && ok)
      a->split = v;
    else if (strcmp(k, "--house") == 0 && ok)
      ok = parse_u32(v, &a->house);
    else if (strcmp(k, "--episode") == 0 && ok)
      ok = parse_u32(v, &a->episode);
    else if (strcmp(k, "--episodes") == 0 && ok)
      ok = parse_u32(v, &a->episodes) && a->episodes > 0;
    else if (strcmp(k, "--out") == 0 && ok)
      a->out_dir = v;
    else if (strcmp(k, "--config") == 0 && ok)
      a->config = v;
    else if (strcmp(k, "--selector") == 0 && ok)
      a->selector = v;
    else if (strcmp(k, "--max-seconds") == 0 && ok)
      ok = parse_double(v, &a->max_seconds) && a->max_seconds > 0.0;
    else if (strcmp(k, "--camera-height") == 0 && ok)
      ok = parse_double(v, &a->camera_height) && a->camera_height > 0.0;
    else if (strcmp(k, "--domain") == 0 && ok)
      ok = parse_u32(v, &a->domain_id) && a->domain_id <= 232;
    else if (strcmp(k, "--network-interface") == 0 && ok)
      a->network_interface = v;
    else if (strcmp(k, "--duration") == 0 && ok)
      ok = parse_double(v, &a->duration) && a->duration > 0.0;
    else if (strcmp(k, "--vx") == 0 && ok)
      ok = parse_double(v, &a->vx);
    else if (strcmp(k, "--wz") == 0 && ok)
      ok = parse_double(v, &a->wz);
    else
      ok = 0;
    if (!ok) {
      /* The argument itself is not echoed: it may be long or hold control characters. */
      fprintf(stderr, "%s: bad or incomplete argument %d (see --help)\n", name, i);
      return 2;
    }
  }
  return 0;
}

void sample_loopback_domain(const sample_args* a, intentnav_dds_domain* d) {
  d->domain_id = a->domain_id;
  d->network_interface = "lo";
  d->allow_multicast = 0;
  d->peers = "127.0.0.1";
  d->discovery_tag = "";
}

intentnav_status sample_open_episode(const sample_args* a, uint32_t episode, int32_t profile,
                                     intentnav_sim_episode** out,
                                     intentnav_sim_episode_info* info) {
  intentnav_sim_episode_config c;
  intentnav_status st;
  intentnav_sim_episode_config_init(&c);
  c.split = a->split;
  c.house_index = a->house;
  c.episode_index = episode;
  if ((int32_t)(episode + 1) > c.episodes_per_house) c.episodes_per_house = (int32_t)episode + 1;
  c.width = CAMERA_WIDTH;
  c.height = CAMERA_HEIGHT;
  c.camera_height = a->camera_height;
  c.motion_profile = profile;
  st = intentnav_sim_episode_create(&c, INTENTNAV_API_VERSION, out);
  if (st != INTENTNAV_OK) return st;
  memset(info, 0, sizeof *info);
  info->struct_size = sizeof *info;
  return intentnav_sim_episode_get_info(*out, info);
}

intentnav_status sample_open_navigator(const sample_args* a, intentnav_navigator** out) {
  intentnav_status st = intentnav_navigator_create_from_file(a->config, INTENTNAV_API_VERSION, out);
  if (st != INTENTNAV_OK) return st;
  return intentnav_navigator_load_selector(*out, a->selector);
}

intentnav_status sample_push_camera(intentnav_navigator* nav, intentnav_sim_episode* e,
                                    const intentnav_sim_episode_info* info, double stamp) {
  intentnav_sim_frame f;
  intentnav_depth_frame d;
  intentnav_rgb_frame r;
  size_t n = 0;
  intentnav_status st;
  memset(&f, 0, sizeof f);
  f.struct_size = sizeof f;
  f.depth = g_depth;
  f.depth_size = sizeof g_depth;
  f.rgb = g_rgb;
  f.rgb_size = sizeof g_rgb;
  if ((st = intentnav_sim_episode_render(e, &f)) != INTENTNAV_OK) return st;
  memset(&d, 0, sizeof d);
  d.struct_size = sizeof d;
  d.stamp = stamp;
  d.data = g_depth;
  d.width = info->width;
  d.height = info->height;
  d.encoding = INTENTNAV_DEPTH_FLOAT32_M;
  d.fx = info->fx;
  d.fy = info->fy;
  d.cx = info->cx;
  d.cy = info->cy;
  d.has_camera_pose = 1;
  memcpy(d.camera_position, f.camera_position, sizeof d.camera_position);
  memcpy(d.camera_orientation, f.camera_orientation, sizeof d.camera_orientation);
  d.data_size = sizeof g_depth;
  if ((st = intentnav_navigator_push_depth(nav, &d)) != INTENTNAV_OK) return st;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.stamp = stamp;
  r.data = g_rgb;
  r.width = info->width;
  r.height = info->height;
  r.encoding = INTENTNAV_PIXEL_RGB8;
  r.data_size = sizeof g_rgb;
  if ((st = intentnav_navigator_push_rgb(nav, &r)) != INTENTNAV_OK) return st;
  g_detections[0].struct_size = sizeof g_detections[0];
  st = intentnav_sim_episode_get_detections(e, g_detections, MAX_DETECTIONS, &n);
  if (st != INTENTNAV_OK) return st;
  return intentnav_navigator_push_detections(nav, stamp, n > 0 ? g_detections : NULL, n);
}

intentnav_status sample_push_sim_pose(intentnav_navigator* nav, intentnav_sim_episode* e,
                                      double stamp) {
  intentnav_sim_state s;
  intentnav_pose p;
  intentnav_status st;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  if ((st = intentnav_sim_episode_get_state(e, &s)) != INTENTNAV_OK) return st;
  memset(&p, 0, sizeof p);
  p.struct_size = sizeof p;
  p.stamp = stamp;
  p.position[0] = s.x;
  p.position[1] = s.y;
  p.orientation[0] = cos(0.5 * s.yaw);
  p.orientation[3] = sin(0.5 * s.yaw);
  return intentnav_navigator_push_pose(nav, &p);
}

intentnav_status sample_update(intentnav_navigator* nav, double now, intentnav_update_result* u) {
  intentnav_status st;
  memset(u, 0, sizeof *u);
  u->struct_size = sizeof *u;
  if ((st = intentnav_navigator_update(nav, now, u)) != INTENTNAV_OK) return st;
  if ((st = intentnav_navigator_wait_for_decision(nav, 30.0)) != INTENTNAV_OK) return st;
  return intentnav_navigator_update(nav, now, u);
}

/* mkdir -p: every folder of `dir` that does not exist yet. */
static void make_dirs(const char* dir) {
  char path[1024];
  size_t i, n = strlen(dir);
  if (n >= sizeof path) return;
  memcpy(path, dir, n + 1);
  for (i = 1; i <= n; ++i) {
    if (path[i] == '/' || path[i] == '\0') {
      const char c = path[i];
      path[i] = '\0';
      (void)mkdir(path, 0755); /* an existing folder is fine */
      path[i] = c;
    }
  }
}

int sample_report_episode(const char* name, const sample_args* a, uint32_t episode,
                          const intentnav_navigator* nav, intentnav_sim_episode* e,
                          const intentnav_sim_episode_info* info, double sim_seconds) {
  intentnav_sim_metrics m;
  char path[1024];
  memset(&m, 0, sizeof m);
  m.struct_size = sizeof m;
  if (intentnav_sim_episode_get_metrics(e, &m) != INTENTNAV_OK) {
    fprintf(stderr, "%s: metrics: %s\n", name, intentnav_sim_last_error());
    return 0;
  }
  printf(
      "  %s (%s): %s, SPL %.3f, soft SPL %.3f, %.1f s sim time, path %.2f m "
      "(geodesic %.2f m), %.2f m from a view point, %d steps, %d collisions\n",
      info->episode_id, info->goal, m.success ? "SUCCESS" : "failure", m.spl, m.soft_spl,
      sim_seconds, m.path_length, m.geodesic_start, m.final_view_point_distance, (int)m.actions,
      (int)m.collisions);
  if (a->out_dir != NULL && a->out_dir[0] != '\0') {
    make_dirs(a->out_dir);
    snprintf(path, sizeof path, "%s/%s_house%u_ep%u.png", a->out_dir, name, (unsigned)a->house,
             (unsigned)episode);
    if (intentnav_navigator_save_bev_png(nav, 0, path) == INTENTNAV_OK)
      printf("     map: %s\n", path);
    else
      fprintf(stderr, "%s: map %s not written: %s\n", name, path, intentnav_last_error(nav));
  }
  return m.success != 0;
}

void sample_sleep_us(long us) {
  struct timespec t;
  t.tv_sec = us / 1000000L;
  t.tv_nsec = (us % 1000000L) * 1000L;
  nanosleep(&t, NULL);
}

int sample_fail(const char* name, const char* what, intentnav_status status, const char* message) {
  fprintf(stderr, "%s: %s failed: %s %s\n", name, what, intentnav_status_name(status),
          message != NULL ? message : "");
  return 1;
}

const char* sample_state_name(int32_t state) {
  static const char* const names[] = {"IDLE",       "SWEEPING", "DECIDING",
                                      "NAVIGATING", "STOP",     "EXHAUSTED"};
  return state >= 0 && state <= 5 ? names[state] : "?";
}
