#!/usr/bin/env python3
"""The ROS 2 waypoint loop of samples/ros2_waypoints in Python: the SDK's navigator publishes
its waypoint on /way_point (intentnav.dds.Ros2Waypoints), a simulated ROS 2 robot with its own
local planner (intentnav.sim_dds.SimRos2Robot, its own DDS participant on loopback) drives the
episode's agent toward it and publishes /state_estimation, which comes back as the navigator's
pose (intentnav.dds.Ros2Odometry.push_pose). Sensors from the simulator's episode
(intentnav.sim.Episode). One episode; exit status 0 when it succeeds.

    PYTHONPATH=bindings/python INTENTNAV_LIBRARY=.../libintentnav.so.1 \\
    INTENTNAV_SIM_LIBRARY=.../libintentnav-sim.so.1 \\
    INTENTNAV_DDS_LIBRARY=.../libintentnav-dds.so.1 \\
    INTENTNAV_SIM_DDS_LIBRARY=.../libintentnav-sim-dds.so.1 \\
        /usr/bin/python3 samples/python/ros2_robot.py --house 0 --episode 1 \\
        --config <prefix>/share/intentnav/configs/habitat_sim.yaml
"""

from __future__ import annotations

import argparse
import sys
import time

import intentnav
import intentnav.dds as dds
import intentnav.sim as sim
import intentnav.sim_dds as sim_dds

PERIOD = 0.2  # s of sim time per cycle: one step of the episode (whole 20 ms sim steps)
DELIVERY_TIMEOUT = 2.0  # s of wall time for a sample to cross loopback


def loopback(domain_id: int) -> dds.Domain:
    """The single-host DDS settings: interface lo, multicast off, peer 127.0.0.1."""
    return dds.Domain(domain_id, "lo", False, ["127.0.0.1"])


def pose_back(odometry: dds.Ros2Odometry, navigator: intentnav.Navigator, stamp: float) -> None:
    """Simulation only: waits for the robot's odometry stamped `stamp`, then pushes it."""
    deadline = time.monotonic() + DELIVERY_TIMEOUT
    while time.monotonic() < deadline:
        odometry.poll()
        s = odometry.status()
        if s["has_sample"] and s["last_stamp"] >= stamp - 1e-9:
            break
        time.sleep(0.0002)
    odometry.push_pose(navigator)


def sensors_in(navigator: intentnav.Navigator, episode: sim.Episode, stamp: float) -> None:
    info = episode.info
    depth, rgb, cam_p, cam_q = episode.render()
    navigator.push_depth(depth, info["fx"], info["fy"], info["cx"], info["cy"], stamp,
                         camera_position=cam_p, camera_orientation=cam_q)
    navigator.push_rgb(rgb, stamp)
    navigator.push_detections(stamp, episode.detections())


def run(args: argparse.Namespace) -> int:
    waypoints = dds.Ros2Waypoints(dds.Ros2WaypointsConfig(domain=loopback(args.domain)))
    odometry = dds.Ros2Odometry(dds.Ros2OdometryConfig(domain=loopback(args.domain)))
    navigator = intentnav.Navigator.from_file(args.config)
    navigator.load_selector(args.selector)
    episode = sim.Episode(args.split, args.house, args.episode)
    robot = sim_dds.SimRos2Robot(episode, sim_dds.SimRos2RobotConfig(domain=loopback(args.domain)))
    try:
        robot.wait_for_peers(10.0)
        while not (waypoints.status()["waypoint_subscribers"] and odometry.status()["publishers"]):
            time.sleep(0.001)
        info = episode.info
        print(f"ros2_robot.py: {info['episode_id']}, find a {info['goal']} "
              f"{info['geodesic_distance']:.2f} m away")
        navigator.set_goal(info["goal"])
        t = t0 = 1.0
        robot.tick(t)
        state = intentnav.NavState.IDLE
        while True:
            pose_back(odometry, navigator, t)
            sensors_in(navigator, episode, t)
            u = navigator.update(t)
            navigator.wait_for_decision(30.0)
            u = navigator.update(t)
            state = u.state
            if waypoints.publish_update(u, t) == 1:
                robot.wait_for_waypoints(waypoints.status()["waypoints_published"],
                                         DELIVERY_TIMEOUT)
            if state in (intentnav.NavState.STOP, intentnav.NavState.EXHAUSTED) or \
                    t - t0 >= args.max_seconds or episode.state()["done"]:
                break
            t += PERIOD
            robot.tick(t)
        if state == intentnav.NavState.STOP:
            robot.tick(t)  # takes /vlm_target_reached: the robot ends its drive
            episode.step(intentnav.Action.STOP)
        m = episode.metrics()
        r = robot.status()
        print(f"  final state {state.name}: {'SUCCESS' if m['success'] else 'failure'}, "
              f"SPL {m['spl']:.3f}, {t - t0:.1f} s sim time, path {m['path_length']:.2f} m")
        print(f"  DDS: /way_point {waypoints.status()['waypoints_published']} published, "
              f"{r['waypoints_received']} received; /vlm_target_reached "
              f"{r['target_reached_received']} received; /state_estimation "
              f"{r['odometry_published']} published")
        return 0 if m["success"] else 2
    finally:
        robot.close()  # before the episode it drives and the adapters' domain
        episode.close()
        navigator.close()
        waypoints.close()
        odometry.close()


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--split", default="val")
    p.add_argument("--house", type=int, default=0)
    p.add_argument("--episode", type=int, default=1)
    p.add_argument("--config", default="/usr/share/intentnav/configs/habitat_sim.yaml")
    p.add_argument("--selector", default="nearest")
    p.add_argument("--max-seconds", type=float, default=100.0)
    p.add_argument("--domain", type=int, default=0, help="DDS domain id (0)")
    return run(p.parse_args())


if __name__ == "__main__":
    sys.exit(main())
