/*
 * Input builders shared by the C99 API tests: poses, a default navigator with two poses,
 * and a float depth frame over caller pixels. Include after capi_check.h.
 */
#ifndef INTENTNAV_TESTS_CAPI_INPUTS_H_
#define INTENTNAV_TESTS_CAPI_INPUTS_H_

/* Identity orientation at (x, y, z). */
static intentnav_pose make_pose(double stamp, double x, double y, double z) {
  intentnav_pose p;
  memset(&p, 0, sizeof p);
  p.struct_size = (uint32_t)sizeof p;
  p.stamp = stamp;
  p.position[0] = x;
  p.position[1] = y;
  p.position[2] = z;
  p.orientation[0] = 1.0;
  return p;
}

static intentnav_navigator* create_default(void) {
  intentnav_navigator* nav = NULL;
  const intentnav_status s = intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, &nav);
  report(s == INTENTNAV_OK && nav != NULL, NULL, __FILE__, __LINE__,
         "intentnav_navigator_create(NULL, INTENTNAV_API_VERSION, &nav)");
  return nav;
}

/* Default config, poses at the origin (identity orientation) at t = 0 and t = 1. */
static intentnav_navigator* create_with_poses(void) {
  intentnav_navigator* nav = create_default();
  intentnav_pose p0 = make_pose(0.0, 0.0, 0.0, 0.0), p1 = make_pose(1.0, 0.0, 0.0, 0.0);
  if (nav == NULL) return NULL;
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p0));
  CHECK_OK(nav, intentnav_navigator_push_pose(nav, &p1));
  return nav;
}

/* A FLOAT32_M frame of tightly packed pixels, square pixels (fy = fx), body pose * mount. */
static intentnav_depth_frame make_float_depth(double stamp, const float* data, int32_t width,
                                              int32_t height, double fx, double cx, double cy) {
  intentnav_depth_frame f;
  memset(&f, 0, sizeof f);
  f.struct_size = (uint32_t)sizeof f;
  f.stamp = stamp;
  f.data = data;
  f.width = width;
  f.height = height;
  f.encoding = INTENTNAV_DEPTH_FLOAT32_M;
  f.fx = fx;
  f.fy = fx;
  f.cx = cx;
  f.cy = cy;
  f.camera_orientation[0] = 1.0;
  return f;
}

#endif /* INTENTNAV_TESTS_CAPI_INPUTS_H_ */
