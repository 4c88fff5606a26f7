/* The Unitree firmware loop (unitree_loop.h). Every CONTROL_PERIOD of sim time:
 *   pose in       the robot's pose as its SLAM stack would give it (here the simulator's)
 *   sensors in    the simulator's camera -> depth, RGB, detections into the navigator
 *   decide        intentnav_navigator_update
 *   velocity out  the SDK's follower (intentnav_follower_next_velocity) -> the Unitree
 *                 motion streamer (intentnav_unitree_set_velocity / tick: Go2 Move, G1
 *                 SetVelocity over DDS, with its watchdog)
 *   robot moves   the simulated Unitree robot (intentnav_sim_dds, its own participant on
 *                 loopback) executes the requests and moves the episode's agent. */
#define _POSIX_C_SOURCE 200809L
#include "unitree_loop.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

#include "intentnav/intentnav.h"
#include "intentnav/intentnav_dds.h"
#include "intentnav/intentnav_sim.h"
#include "intentnav/intentnav_sim_dds.h"

/* s of sim time per cycle, one step of the episode: a multiple of the simulator's 20 ms
 * integration step (it rounds a duration to whole steps). */
#define CONTROL_PERIOD 0.2
#define DELIVERY_TIMEOUT 2.0
#define DISCOVERY_TIMEOUT 10.0

typedef struct unitree_host {
  const unitree_robot_spec* spec;
  intentnav_navigator* nav;
  intentnav_follower* follower;
  intentnav_unitree* client;
  double clock; /* s; the streamer's clock never goes back across episodes */
} unitree_host;

static intentnav_unitree_status client_status(const unitree_host* h) {
  intentnav_unitree_status s;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  (void)intentnav_unitree_get_status(h->client, &s);
  return s;
}

/* Velocity out: the target to the streamer, which sends what is due. Simulation only: the
 * robot takes what was sent before it moves. */
static intentnav_status command(unitree_host* h, intentnav_sim_unitree_robot* robot, double vx,
                                double vy, double wz, double now) {
  intentnav_unitree_status s;
  intentnav_status st = intentnav_unitree_set_velocity(h->client, vx, vy, wz, now);
  if (st != INTENTNAV_OK) return st;
  if ((st = intentnav_unitree_tick(h->client, now)) != INTENTNAV_OK) return st;
  s = client_status(h);
  return intentnav_sim_unitree_robot_wait_for_requests(robot, s.velocity_sent + s.stops_sent,
                                                       DELIVERY_TIMEOUT);
}

static void print_counters(const unitree_host* h, intentnav_sim_unitree_robot* robot,
                           const intentnav_unitree_status* c0) {
  intentnav_unitree_status c = client_status(h);
  intentnav_sim_unitree_robot_status r;
  memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  (void)intentnav_sim_unitree_robot_get_status(robot, &r);
  printf(
      "     DDS: %llu velocity + %llu stop requests sent (%llu send errors, %llu watchdog stops); "
      "robot took %llu (%llu moves, %llu stops, %llu malformed, %llu unknown api)\n",
      (unsigned long long)(c.velocity_sent - c0->velocity_sent),
      (unsigned long long)(c.stops_sent - c0->stops_sent),
      (unsigned long long)(c.send_errors - c0->send_errors),
      (unsigned long long)(c.watchdog_trips - c0->watchdog_trips), (unsigned long long)r.requests,
      (unsigned long long)r.move_requests, (unsigned long long)r.stop_requests,
      (unsigned long long)r.malformed_requests, (unsigned long long)r.unknown_api_requests);
}

/* One cycle's decision: the follower's twist for the update (zero at STOP / EXHAUSTED). */
static intentnav_status follow(unitree_host* h, intentnav_sim_episode* e,
                               const intentnav_update_result* u, double* vx, double* vy,
                               double* wz) {
  intentnav_sim_state s;
  intentnav_follower_info fi;
  intentnav_status st;
  memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  if ((st = intentnav_sim_episode_get_state(e, &s)) != INTENTNAV_OK) return st;
  st = intentnav_follower_next_velocity(h->follower, u, s.x, s.y, s.yaw, vx, vy, wz, NULL);
  if (st != INTENTNAV_OK) return st;
  memset(&fi, 0, sizeof fi);
  fi.struct_size = sizeof fi;
  if ((st = intentnav_follower_get_info(h->follower, &fi)) != INTENTNAV_OK) return st;
  if (fi.wants_new_decision) return intentnav_navigator_request_decision(h->nav, 1);
  return INTENTNAV_OK;
}

/* One episode; 1 success, 0 failure, -1 error. */
static int run_episode(unitree_host* h, const sample_args* a, uint32_t index) {
  const char* name = h->spec->name;
  intentnav_sim_episode* e = NULL;
  intentnav_sim_episode_info info;
  intentnav_sim_unitree_robot_config rc;
  intentnav_sim_unitree_robot* robot = NULL;
  intentnav_unitree_status c0;
  intentnav_update_result u;
  intentnav_status st;
  double t0, t, next_progress, vx = 0.0, vy = 0.0, wz = 0.0;
  int result = -1;

  t = h->clock;

  if ((st = sample_open_episode(a, index, h->spec->motion_profile, &e, &info)) != INTENTNAV_OK) {
    sample_fail(name, "episode", st, intentnav_sim_last_error());
    goto done;
  }
  intentnav_sim_unitree_robot_config_init(&rc);
  sample_loopback_domain(a, &rc.domain);
  rc.robot = h->spec->robot;
  if ((st = intentnav_sim_unitree_robot_create(&rc, e, INTENTNAV_API_VERSION, &robot)) !=
      INTENTNAV_OK) {
    sample_fail(name, "simulated robot", st, intentnav_sim_dds_last_error());
    goto done;
  }
  if ((st = intentnav_unitree_wait_for_robot(h->client, DISCOVERY_TIMEOUT)) != INTENTNAV_OK) {
    sample_fail(name, "DDS discovery of the robot", st, intentnav_unitree_last_error(h->client));
    goto done;
  }
  printf("%s: %s, find a %s %.2f m away (geodesic)\n", name, info.episode_id, info.goal,
         info.geodesic_distance);
  if ((st = intentnav_navigator_reset(h->nav)) != INTENTNAV_OK ||
      (st = intentnav_navigator_set_goal(h->nav, info.goal)) != INTENTNAV_OK ||
      (st = intentnav_follower_reset(h->follower)) != INTENTNAV_OK) {
    sample_fail(name, "navigator goal", st, intentnav_last_error(h->nav));
    goto done;
  }
  c0 = client_status(h);
  t0 = t = h->clock + 1.0;
  next_progress = t0 + 10.0;
  if ((st = intentnav_sim_unitree_robot_tick(robot, t)) != INTENTNAV_OK) {
    sample_fail(name, "robot tick", st, intentnav_sim_dds_last_error());
    goto done;
  }
  for (;;) {
    if ((st = sample_push_sim_pose(h->nav, e, t)) != INTENTNAV_OK ||      /* pose in */
        (st = sample_push_camera(h->nav, e, &info, t)) != INTENTNAV_OK || /* sensors in */
        (st = sample_update(h->nav, t, &u)) != INTENTNAV_OK ||            /* decide */
        (st = follow(h, e, &u, &vx, &vy, &wz)) != INTENTNAV_OK) {
      sample_fail(name, "navigator", st, intentnav_last_error(h->nav));
      goto done;
    }
    if (u.state == INTENTNAV_STATE_STOP || u.state == INTENTNAV_STATE_EXHAUSTED) vx = vy = wz = 0.0;
    if ((st = command(h, robot, vx, vy, wz, t)) != INTENTNAV_OK) { /* velocity out */
      sample_fail(name, "Unitree streamer", st, intentnav_unitree_last_error(h->client));
      goto done;
    }
    if (t >= next_progress) {
      printf("  [%5.1f s] %-10s waypoint (%.2f, %.2f)%s  twist vx %.2f vy %.2f wz %.2f\n", t - t0,
             sample_state_name(u.state), u.waypoint_x, u.waypoint_y, u.is_target ? " target" : "",
             vx, vy, wz);
      next_progress += 10.0;
    }
    if (u.state == INTENTNAV_STATE_STOP || u.state == INTENTNAV_STATE_EXHAUSTED ||
        t - t0 >= a->max_seconds)
      break;
    t += CONTROL_PERIOD; /* the robot moves */
    st = intentnav_sim_unitree_robot_tick(robot, t);
    if (st == INTENTNAV_ERROR_NOT_READY) break; /* the simulator ended the episode (its 125 s) */
    if (st != INTENTNAV_OK) {
      sample_fail(name, "robot tick", st, intentnav_sim_dds_last_error());
      goto done;
    }
  }
  (void)intentnav_unitree_set_velocity(h->client, 0.0, 0.0, 0.0, t);
  (void)intentnav_unitree_tick(h->client, t);
  if (u.state == INTENTNAV_STATE_STOP) (void)intentnav_sim_episode_step(e, INTENTNAV_ACTION_STOP);
  printf("     final state %s\n", sample_state_name(u.state));
  result = sample_report_episode(name, a, index, h->nav, e, &info, t - t0);
  print_counters(h, robot, &c0);
done:
  h->clock = t > h->clock ? t : h->clock + 1.0;
  intentnav_sim_unitree_robot_destroy(robot);
  intentnav_sim_episode_destroy(e);
  return result;
}

static double wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Bring-up on the robot's network: stream (vx, wz) for --duration s at 50 Hz of wall time
 * (zero by default: the robot holds still), then stop. */
static int bring_up(unitree_host* h, const sample_args* a) {
  const char* name = h->spec->name;
  const double start = wall_seconds();
  intentnav_unitree_status s;
  intentnav_status st = intentnav_unitree_wait_for_robot(h->client, DISCOVERY_TIMEOUT);
  if (st != INTENTNAV_OK)
    return sample_fail(name, "robot discovery", st, intentnav_unitree_last_error(h->client));
  printf("%s: robot found on %s; streaming vx %.2f wz %.2f for %.1f s\n", name,
         a->network_interface, a->vx, a->wz, a->duration);
  while (wall_seconds() - start < a->duration) {
    const double now = wall_seconds() - start;
    if ((st = intentnav_unitree_set_velocity(h->client, a->vx, 0.0, a->wz, now)) != INTENTNAV_OK ||
        (st = intentnav_unitree_tick(h->client, now)) != INTENTNAV_OK)
      return sample_fail(name, "streamer", st, intentnav_unitree_last_error(h->client));
    sample_sleep_us(20000);
  }
  (void)intentnav_unitree_set_velocity(h->client, 0.0, 0.0, 0.0, wall_seconds() - start);
  (void)intentnav_unitree_tick(h->client, wall_seconds() - start);
  s = client_status(h);
  printf("%s: %llu velocity and %llu stop requests sent, %llu send errors, state %d\n", name,
         (unsigned long long)s.velocity_sent, (unsigned long long)s.stops_sent,
         (unsigned long long)s.send_errors, (int)s.state);
  return s.send_errors == 0 ? 0 : 2;
}

int unitree_sample_run(const unitree_robot_spec* spec, const sample_args* a) {
  unitree_host h;
  intentnav_unitree_config uc;
  intentnav_follower_options fo;
  intentnav_status st;
  uint32_t i, successes = 0, ran = 0;
  int rc = 1, r;
  memset(&h, 0, sizeof h);
  h.spec = spec;
  /* The adapter first (it creates the DDS domain), the simulated robot per episode. */
  intentnav_unitree_config_init(&uc);
  uc.robot = spec->robot;
  uc.max_vx = spec->max_vx;
  uc.max_vy = spec->max_vy;
  uc.max_wz = spec->max_wz;
  uc.domain.domain_id = a->domain_id;
  if (a->network_interface != NULL)
    uc.domain.network_interface = a->network_interface;
  else
    sample_loopback_domain(a, &uc.domain);
  if ((st = intentnav_unitree_create(&uc, INTENTNAV_API_VERSION, &h.client)) != INTENTNAV_OK) {
    sample_fail(spec->name, "Unitree client", st, intentnav_unitree_last_error(NULL));
    goto done;
  }
  if (a->network_interface != NULL) {
    rc = bring_up(&h, a);
    goto done;
  }
  if ((st = sample_open_navigator(a, &h.nav)) != INTENTNAV_OK) {
    sample_fail(spec->name, "navigator", st, intentnav_last_error(h.nav));
    goto done;
  }
  memset(&fo, 0, sizeof fo);
  fo.struct_size = sizeof fo;
  (void)intentnav_follower_options_default(&fo);
  fo.max_speed = spec->follow_speed;
  fo.max_turn_rate = spec->follow_turn;
  if ((st = intentnav_follower_create(h.nav, &fo, &h.follower)) != INTENTNAV_OK) {
    sample_fail(spec->name, "follower", st, intentnav_last_error(h.nav));
    goto done;
  }
  printf("%s: config %s, selector %s, %s house %u; robot over DDS on loopback\n", spec->name,
         a->config, a->selector, a->split, (unsigned)a->house);
  for (i = 0; i < a->episodes; ++i) {
    r = run_episode(&h, a, a->episode + i);
    if (r < 0) goto done;
    ++ran;
    successes += (uint32_t)r;
  }
  printf("%s: %u of %u episodes succeeded\n", spec->name, (unsigned)successes, (unsigned)ran);
  rc = successes == ran ? 0 : 2;
done:
  intentnav_follower_destroy(h.follower);
  intentnav_navigator_destroy(h.nav);
  intentnav_unitree_destroy(h.client);
  return rc;
}
