/* ros2_waypoints: the SDK as the waypoint source of a ROS 2 robot with its own local planner
 * (the CMU autonomy stack interface), written as a vendor's firmware loop against the
 * installed C API only.
 *
 * Every CONTROL_PERIOD of sim time:
 *   sensors in    the simulator's camera (intentnav_sim) -> push depth, RGB, detections
 *   decide        intentnav_navigator_update
 *   waypoint out  intentnav_ros2_waypoints_publish_update -> /way_point (PointStamped, map),
 *                 /vlm_target_reached once at STOP
 *   robot moves   the simulated ROS 2 robot (intentnav_sim_dds, its own DDS participant on
 *                 loopback) drives toward the newest /way_point and publishes
 *                 /state_estimation
 *   pose back     intentnav_ros2_odometry_push_pose -> the navigator
 * With --network-interface IFACE the simulator is skipped: the sample listens to a real
 * robot's /state_estimation for --duration s (bring-up). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "intentnav/intentnav.h"
#include "intentnav/intentnav_dds.h"
#include "intentnav/intentnav_sim.h"
#include "intentnav/intentnav_sim_dds.h"
#include "sample_common.h"

#ifndef INTENTNAV_CONFIG_DIR
#define INTENTNAV_CONFIG_DIR "/usr/share/intentnav/configs"
#endif

#define NAME "ros2_waypoints"
/* s of sim time per cycle, one step of the episode: a multiple of the simulator's 20 ms
 * integration step (it rounds a duration to whole steps). */
#define CONTROL_PERIOD 0.2
#define DELIVERY_TIMEOUT 2.0 /* s of wall time a sample may take across loopback */
#define DISCOVERY_TIMEOUT 10.0

typedef struct host {
  intentnav_navigator* nav;
  intentnav_ros2_waypoints* waypoints;
  intentnav_ros2_odometry* odometry;
  double clock; /* the sample's sim clock, s; stamps keep rising across episodes */
} host;

/* Simulation only: waits until the odometry the robot published at `stamp` arrived, then
 * hands it to the navigator. On a real robot push_pose simply takes the newest. */
static intentnav_status pose_back(host* h, double stamp) {
  intentnav_ros2_odometry_status s;
  int i;
  for (i = 0; i < (int)(DELIVERY_TIMEOUT * 10000); ++i) {
    memset(&s, 0, sizeof s);
    s.struct_size = sizeof s;
    (void)intentnav_ros2_odometry_poll(h->odometry, NULL);
    (void)intentnav_ros2_odometry_get_status(h->odometry, &s);
    if (s.has_sample && s.last_stamp >= stamp - 1e-9) break;
    sample_sleep_us(100);
  }
  return intentnav_ros2_odometry_push_pose(h->odometry, h->nav, NULL);
}

static intentnav_status wait_for_robot(host* h, intentnav_sim_ros2_robot* robot) {
  intentnav_ros2_waypoints_status w;
  intentnav_ros2_odometry_status o;
  int i;
  intentnav_status st = intentnav_sim_ros2_robot_wait_for_peers(robot, DISCOVERY_TIMEOUT);
  if (st != INTENTNAV_OK) return st;
  for (i = 0; i < (int)(DISCOVERY_TIMEOUT * 1000); ++i) {
    memset(&w, 0, sizeof w);
    w.struct_size = sizeof w;
    memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    (void)intentnav_ros2_waypoints_get_status(h->waypoints, &w);
    (void)intentnav_ros2_odometry_get_status(h->odometry, &o);
    if (w.waypoint_subscribers > 0 && w.target_reached_subscribers > 0 && o.publishers > 0)
      return INTENTNAV_OK;
    sample_sleep_us(1000);
  }
  return INTENTNAV_ERROR_TIMEOUT;
}

static void print_dds_counters(host* h, intentnav_sim_ros2_robot* robot,
                               const intentnav_ros2_waypoints_status* w0,
                               const intentnav_ros2_odometry_status* o0) {
  intentnav_ros2_waypoints_status w;
  intentnav_ros2_odometry_status o;
  intentnav_sim_ros2_robot_status r;
  memset(&w, 0, sizeof w);
  w.struct_size = sizeof w;
  memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  (void)intentnav_ros2_waypoints_get_status(h->waypoints, &w);
  (void)intentnav_ros2_odometry_get_status(h->odometry, &o);
  (void)intentnav_sim_ros2_robot_get_status(robot, &r);
  printf(
      "     DDS: /way_point %llu published, %llu received by the robot; /vlm_target_reached "
      "%llu published, %llu received; /state_estimation %llu published, %llu accepted "
      "(%llu rejected); unreachable waypoints %llu\n",
      (unsigned long long)(w.waypoints_published - w0->waypoints_published),
      (unsigned long long)r.waypoints_received,
      (unsigned long long)(w.target_reached_published - w0->target_reached_published),
      (unsigned long long)r.target_reached_received, (unsigned long long)r.odometry_published,
      (unsigned long long)(o.accepted - o0->accepted),
      (unsigned long long)((o.rejected_non_finite + o.rejected_quaternion +
                            o.rejected_time_backwards) -
                           (o0->rejected_non_finite + o0->rejected_quaternion +
                            o0->rejected_time_backwards)),
      (unsigned long long)r.unreachable_waypoints);
}

/* One episode; returns 1 on success, 0 on failure, -1 on an error. */
static int run_episode(host* h, const sample_args* a, uint32_t index) {
  intentnav_sim_episode* e = NULL;
  intentnav_sim_episode_info info;
  intentnav_sim_ros2_robot_config rc;
  intentnav_sim_ros2_robot* robot = NULL;
  intentnav_update_result u;
  intentnav_ros2_waypoints_status w, w0;
  intentnav_ros2_odometry_status o0;
  intentnav_status st;
  double t0, t, next_progress;
  int32_t published = 0, state = INTENTNAV_STATE_IDLE;
  int result = -1;

  t = h->clock;

  if ((st = sample_open_episode(a, index, INTENTNAV_SIM_WHEELED, &e, &info)) != INTENTNAV_OK) {
    sample_fail(NAME, "episode", st, intentnav_sim_last_error());
    goto done;
  }
  intentnav_sim_ros2_robot_config_init(&rc);
  sample_loopback_domain(a, &rc.domain);
  if ((st = intentnav_sim_ros2_robot_create(&rc, e, INTENTNAV_API_VERSION, &robot)) !=
      INTENTNAV_OK) {
    sample_fail(NAME, "simulated robot", st, intentnav_sim_dds_last_error());
    goto done;
  }
  if ((st = wait_for_robot(h, robot)) != INTENTNAV_OK) {
    sample_fail(NAME, "DDS discovery of the robot", st, intentnav_sim_dds_last_error());
    goto done;
  }
  printf("%s: %s, find a %s %.2f m away (geodesic)\n", NAME, info.episode_id, info.goal,
         info.geodesic_distance);
  if ((st = intentnav_navigator_reset(h->nav)) != INTENTNAV_OK ||
      (st = intentnav_navigator_set_goal(h->nav, info.goal)) != INTENTNAV_OK) {
    sample_fail(NAME, "navigator goal", st, intentnav_last_error(h->nav));
    goto done;
  }
  memset(&w0, 0, sizeof w0);
  w0.struct_size = sizeof w0;
  memset(&o0, 0, sizeof o0);
  o0.struct_size = sizeof o0;
  (void)intentnav_ros2_waypoints_get_status(h->waypoints, &w0);
  (void)intentnav_ros2_odometry_get_status(h->odometry, &o0);

  t0 = t = h->clock + 1.0;
  next_progress = t0 + 10.0;
  /* The robot's first odometry (its start pose), then the loop. */
  if ((st = intentnav_sim_ros2_robot_tick(robot, t)) != INTENTNAV_OK) {
    sample_fail(NAME, "robot tick", st, intentnav_sim_dds_last_error());
    goto done;
  }
  for (;;) {
    if ((st = pose_back(h, t)) != INTENTNAV_OK) { /* pose back */
      sample_fail(NAME, "odometry -> navigator", st,
                  intentnav_ros2_odometry_last_error(h->odometry));
      goto done;
    }
    if ((st = sample_push_camera(h->nav, e, &info, t)) != INTENTNAV_OK) { /* sensors in */
      sample_fail(NAME, "camera -> navigator", st, intentnav_last_error(h->nav));
      goto done;
    }
    if ((st = sample_update(h->nav, t, &u)) != INTENTNAV_OK) { /* decide */
      sample_fail(NAME, "navigator update", st, intentnav_last_error(h->nav));
      goto done;
    }
    state = u.state;
    /* waypoint out */
    if ((st = intentnav_ros2_waypoints_publish_update(h->waypoints, &u, t, &published)) !=
        INTENTNAV_OK) {
      sample_fail(NAME, "/way_point", st, intentnav_ros2_waypoints_last_error(h->waypoints));
      goto done;
    }
    if (t >= next_progress) {
      intentnav_sim_state s;
      intentnav_sim_ros2_robot_status rs;
      memset(&s, 0, sizeof s);
      s.struct_size = sizeof s;
      memset(&rs, 0, sizeof rs);
      rs.struct_size = sizeof rs;
      (void)intentnav_sim_episode_get_state(e, &s);
      (void)intentnav_sim_ros2_robot_get_status(robot, &rs);
      printf("  [%5.1f s] %-10s waypoint (%.2f, %.2f)%s  robot at (%.2f, %.2f) vx %.2f wz %.2f\n",
             t - t0, sample_state_name(state), u.waypoint_x, u.waypoint_y,
             u.is_target ? " target" : "", s.x, s.y, rs.vx, rs.wz);
      next_progress += 10.0;
    }
    if (state == INTENTNAV_STATE_STOP || state == INTENTNAV_STATE_EXHAUSTED ||
        t - t0 >= a->max_seconds)
      break;
    if (published == 1) {
      /* Simulation only: the robot sees this cycle's waypoint before it moves. */
      memset(&w, 0, sizeof w);
      w.struct_size = sizeof w;
      (void)intentnav_ros2_waypoints_get_status(h->waypoints, &w);
      (void)intentnav_sim_ros2_robot_wait_for_waypoints(
          robot, w.waypoints_published - w0.waypoints_published, DELIVERY_TIMEOUT);
    }
    t += CONTROL_PERIOD; /* the robot moves */
    st = intentnav_sim_ros2_robot_tick(robot, t);
    if (st == INTENTNAV_ERROR_NOT_READY) break; /* the simulator ended the episode (its 125 s) */
    if (st != INTENTNAV_OK) {
      sample_fail(NAME, "robot tick", st, intentnav_sim_dds_last_error());
      goto done;
    }
  }
  if (state == INTENTNAV_STATE_STOP) {
    /* The target reached message ends the robot's drive; STOP scores the episode. */
    (void)intentnav_sim_ros2_robot_tick(robot, t);
    (void)intentnav_sim_episode_step(e, INTENTNAV_ACTION_STOP);
  }
  printf("     final state %s\n", sample_state_name(state));
  result = sample_report_episode(NAME, a, index, h->nav, e, &info, t - t0);
  print_dds_counters(h, robot, &w0, &o0);
done:
  h->clock = t > h->clock ? t : h->clock + 1.0;
  intentnav_sim_ros2_robot_destroy(robot); /* before the episode it drives */
  intentnav_sim_episode_destroy(e);
  return result;
}

/* Bring-up on a real ROS 2 network: print the robot's /state_estimation once a second. */
static int bring_up_listen(host* h, const sample_args* a) {
  intentnav_ros2_odometry_sample s;
  int i;
  printf("%s: listening to /state_estimation on %s for %.0f s\n", NAME, a->network_interface,
         a->duration);
  for (i = 0; i < (int)(a->duration * 10.0); ++i) {
    (void)intentnav_ros2_odometry_poll(h->odometry, NULL);
    memset(&s, 0, sizeof s);
    s.struct_size = sizeof s;
    if (i % 10 == 0) {
      if (intentnav_ros2_odometry_get_latest(h->odometry, &s) == INTENTNAV_OK)
        printf("  pose (%.2f, %.2f) yaw %.2f rad, frame %s, stamp %.3f\n", s.position[0],
               s.position[1], s.yaw, s.frame_id, s.stamp);
      else
        printf("  no odometry yet\n");
    }
    sample_sleep_us(100000);
  }
  return 0;
}

int main(int argc, char** argv) {
  sample_args a;
  host h;
  intentnav_ros2_waypoints_config wc;
  intentnav_ros2_odometry_config oc;
  intentnav_status st;
  uint32_t i, successes = 0, ran = 0;
  int rc = 1, r;

  memset(&a, 0, sizeof a);
  a.split = "val";
  a.episodes = 1;
  a.out_dir = "out/" NAME;
  a.config = INTENTNAV_CONFIG_DIR "/habitat_sim.yaml";
  a.selector = "nearest";
  a.max_seconds = 100.0;  /* the episode's 500 steps of 0.2 s */
  a.camera_height = 0.88; /* the camera mount of habitat_sim.yaml */
  a.duration = 10.0;
  if ((r = sample_parse_args(argc, argv, NAME, &a)) != 0) return r == 1 ? 0 : 2;
  memset(&h, 0, sizeof h);

  /* The adapters first (they create the DDS domain), the simulated robot per episode. */
  intentnav_ros2_waypoints_config_init(&wc);
  intentnav_ros2_odometry_config_init(&oc);
  if (a.network_interface != NULL) {
    wc.domain.network_interface = a.network_interface;
    oc.domain.network_interface = a.network_interface;
    wc.domain.domain_id = oc.domain.domain_id = a.domain_id;
  } else {
    sample_loopback_domain(&a, &wc.domain);
    sample_loopback_domain(&a, &oc.domain);
  }
  if ((st = intentnav_ros2_odometry_create(&oc, INTENTNAV_API_VERSION, &h.odometry)) !=
      INTENTNAV_OK) {
    sample_fail(NAME, "/state_estimation subscriber", st, intentnav_ros2_odometry_last_error(NULL));
    goto done;
  }
  if (a.network_interface != NULL) {
    rc = bring_up_listen(&h, &a);
    goto done;
  }
  if ((st = intentnav_ros2_waypoints_create(&wc, INTENTNAV_API_VERSION, &h.waypoints)) !=
      INTENTNAV_OK) {
    sample_fail(NAME, "/way_point publisher", st, intentnav_ros2_waypoints_last_error(NULL));
    goto done;
  }
  if ((st = sample_open_navigator(&a, &h.nav)) != INTENTNAV_OK) {
    sample_fail(NAME, "navigator", st, intentnav_last_error(h.nav));
    goto done;
  }
  printf("%s: config %s, selector %s, %s house %u; robot over DDS on loopback\n", NAME, a.config,
         a.selector, a.split, (unsigned)a.house);
  for (i = 0; i < a.episodes; ++i) {
    r = run_episode(&h, &a, a.episode + i);
    if (r < 0) goto done;
    ++ran;
    successes += (uint32_t)r;
  }
  printf("%s: %u of %u episodes succeeded\n", NAME, (unsigned)successes, (unsigned)ran);
  rc = successes == ran ? 0 : 2;
done:
  intentnav_navigator_destroy(h.nav);
  intentnav_ros2_waypoints_destroy(h.waypoints);
  intentnav_ros2_odometry_destroy(h.odometry);
  return rc;
}
