/*
 * footprint_probe: the smallest firmware-like client of the *installed* SDK. It creates a
 * navigator from a configuration file, pushes one pose and one 640x480 depth frame (a flat
 * floor), and destroys it. measure_footprint.py times whole runs of it (process start,
 * dynamic loading and all) and reads its peak resident set; it also runs it under valgrind.
 * Usage: footprint_probe CONFIG.yaml      Exit status 0 on success.
 */
#include <intentnav/intentnav.h>
#include <stdio.h>
#include <string.h>

static float depth[480][640];

int main(int argc, char** argv) {
  intentnav_navigator* nav = NULL;
  intentnav_pose pose;
  intentnav_depth_frame f;
  const double fx = 320.0 / 0.8243, cy = 239.5;
  int u, v;
  if (argc != 2) {
    fprintf(stderr, "usage: footprint_probe CONFIG.yaml\n");
    return 2;
  }
  if (intentnav_navigator_create_from_file(argv[1], INTENTNAV_API_VERSION, &nav) != INTENTNAV_OK) {
    fprintf(stderr, "create: %s\n", intentnav_last_error(NULL));
    return 1;
  }
  /* Camera 0.88 m above a flat floor, looking along +x. */
  for (v = 0; v < 480; ++v)
    for (u = 0; u < 640; ++u) depth[v][u] = v > cy + 1 ? (float)(0.88 * fx / (v - cy)) : 0.f;
  memset(&pose, 0, sizeof pose);
  pose.struct_size = sizeof pose;
  pose.orientation[0] = 1.0;
  memset(&f, 0, sizeof f);
  f.struct_size = sizeof f;
  f.data = depth;
  f.width = 640;
  f.height = 480;
  f.encoding = INTENTNAV_DEPTH_FLOAT32_M;
  f.fx = f.fy = fx;
  f.cx = 319.5;
  f.cy = cy;
  if (intentnav_navigator_push_pose(nav, &pose) != INTENTNAV_OK ||
      intentnav_navigator_push_depth(nav, &f) != INTENTNAV_OK) {
    fprintf(stderr, "ingest: %s\n", intentnav_last_error(nav));
    intentnav_navigator_destroy(nav);
    return 1;
  }
  intentnav_navigator_destroy(nav);
  return 0;
}
