#!/usr/bin/env python3
"""A simulated IntentNav episode in pure Python + NumPy.

Two rooms joined by a doorway, walls ray-cast analytically into z-depth images of a level
camera 0.88 m above the floor (the SDK's default mount). The robot runs the SDK's 12-step
panoramic sweep (push pose / depth / RGB, update; then update, wait_for_decision, update for
the first decision), then follows the waypoints with the SDK's waypoint follower (discrete
actions: 0.25 m forward, 30 degree turns) for --steps steps, and writes the BEV image.

    INTENTNAV_LIBRARY=build/capi/libintentnav.so PYTHONPATH=bindings/python \\
        /usr/bin/python3 samples/python/explore_room.py --out /tmp/explore --steps 60
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from typing import List, Tuple

import numpy as np

import intentnav

# ----------------------------------------------------------------------------- the scene
# Room A: x -2.5 .. 2.5, y -2 .. 2; room B: x 2.5 .. 7.5, y -2 .. 2; a 1.0 m doorway in the
# shared wall at x = 2.5, y -0.5 .. 0.5. Walls are of unbounded height; the floor is z = 0.
WALLS = np.array([
    (-2.5, -2.0, 7.5, -2.0),   # south
    (-2.5, 2.0, 7.5, 2.0),     # north
    (-2.5, -2.0, -2.5, 2.0),   # west
    (7.5, -2.0, 7.5, 2.0),     # east
    (2.5, -2.0, 2.5, -0.5),    # shared wall, below the doorway
    (2.5, 0.5, 2.5, 2.0),      # shared wall, above the doorway
], dtype=np.float64)

WIDTH, HEIGHT = 320, 240
HFOV = math.radians(79.0)
FX = (WIDTH / 2) / math.tan(HFOV / 2)
CX, CY = (WIDTH - 1) / 2, (HEIGHT - 1) / 2
CAM_Z = 0.88
ROBOT_RADIUS = 0.18
STEP = 0.25
TURN = math.radians(30.0)

# Pixel rays in the optical frame (x right, y down, z forward = 1): z-depth = ray parameter.
_U, _V = np.meshgrid(np.arange(WIDTH, dtype=np.float64), np.arange(HEIGHT, dtype=np.float64))
_XN = (_U - CX) / FX
_YN = (_V - CY) / FX


def render_depth(x: float, y: float, yaw: float) -> np.ndarray:
    """(H, W) float32 z-depth in metres of the robot at (x, y, yaw); 0 = no return."""
    c, s = math.cos(yaw), math.sin(yaw)
    # Horizontal world direction of each pixel ray (forward component 1).
    dx = c + _XN * s
    dy = s - _XN * c
    floor = np.where(_YN > 0, CAM_Z / np.where(_YN > 0, _YN, 1.0), np.inf)
    best = floor
    for x0, y0, x1, y1 in WALLS:
        ex, ey = x1 - x0, y1 - y0
        denom = dx * ey - dy * ex
        ok = np.abs(denom) > 1e-12
        safe = np.where(ok, denom, 1.0)
        wx, wy = x0 - x, y0 - y
        t = (wx * ey - wy * ex) / safe
        u = (wx * dy - wy * dx) / safe
        hit = ok & (t > 1e-9) & (u >= 0.0) & (u <= 1.0)
        best = np.where(hit & (t < best), t, best)
    depth = np.where(np.isfinite(best), best, 0.0)
    return depth.astype(np.float32)


def render_rgb(depth: np.ndarray) -> np.ndarray:
    """A shaded (H, W, 3) uint8 image: floor below the horizon, walls by distance."""
    shade = np.clip(255.0 - 40.0 * depth, 40, 255).astype(np.uint8)
    rgb = np.empty((HEIGHT, WIDTH, 3), np.uint8)
    rgb[..., 0] = shade
    rgb[..., 1] = shade // 2
    rgb[..., 2] = 80
    return rgb


def blocked(x: float, y: float) -> bool:
    """True when a disc of ROBOT_RADIUS at (x, y) touches a wall or leaves the rooms."""
    p = np.array([x, y])
    for x0, y0, x1, y1 in WALLS:
        a, b = np.array([x0, y0]), np.array([x1, y1])
        t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
        if np.linalg.norm(p - (a + t * (b - a))) < ROBOT_RADIUS + 0.02:
            return True
    return not (-2.5 < x < 7.5 and -2.0 < y < 2.0)


# ----------------------------------------------------------------------------- the episode


class Robot:
    def __init__(self, nav: intentnav.Navigator, x: float, y: float, yaw: float) -> None:
        self.nav, self.x, self.y, self.yaw = nav, x, y, yaw
        self.t = 0.0
        self.collisions = 0

    def observe(self) -> None:
        depth = render_depth(self.x, self.y, self.yaw)
        self.nav.push_pose_yaw(self.t, self.x, self.y, self.yaw)
        self.nav.push_depth(depth, FX, FX, CX, CY, self.t)  # zero-copy: contiguous float32
        self.nav.push_rgb(render_rgb(depth), self.t, intrinsics=(FX, FX, CX, CY))

    def act(self, action: intentnav.Action) -> None:
        if action == intentnav.Action.MOVE_FORWARD:
            nx, ny = self.x + STEP * math.cos(self.yaw), self.y + STEP * math.sin(self.yaw)
            if blocked(nx, ny):
                self.collisions += 1
            else:
                self.x, self.y = nx, ny
        elif action == intentnav.Action.TURN_LEFT:
            self.yaw += TURN
        elif action == intentnav.Action.TURN_RIGHT:
            self.yaw -= TURN
        self.yaw = math.atan2(math.sin(self.yaw), math.cos(self.yaw))


def decide(nav: intentnav.Navigator, now: float, r: intentnav.UpdateResult) -> intentnav.UpdateResult:
    """Deterministic offline loop: when an update requested a decision, wait for it and
    apply it with a second update."""
    if r.trigger != intentnav.Trigger.NONE:
        nav.wait_for_decision(30.0)
        r = nav.update(now + 0.05)
    return r


def explored_area(nav: intentnav.Navigator) -> float:
    info = nav.get_window(intentnav.Window.GLOBAL)
    layer = nav.read_layer(intentnav.Window.GLOBAL, intentnav.Layer.EXPLORED)
    return float(np.count_nonzero(layer)) * info.resolution ** 2


def main(argv: List[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="explore_room_out", help="output directory")
    ap.add_argument("--steps", type=int, default=60, help="follower steps after the sweep")
    ap.add_argument("--goal", default="chair")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    started = time.monotonic()
    decisions: List[Tuple[int, str, float, float]] = []

    def log_decision(r: intentnav.UpdateResult) -> None:
        if r.new_decision and r.waypoint is not None:
            decisions.append((r.decision, r.trigger.name, r.waypoint_x, r.waypoint_y))
            print(f"  t={robot.t:6.2f}  decision {r.decision}: waypoint ({r.waypoint_x:+.2f}, "
                  f"{r.waypoint_y:+.2f}) of {r.candidate_count} candidates")

    print(f"intentnav {intentnav.library_version_string()} ({intentnav.library_path()})")
    with intentnav.Navigator() as nav, intentnav.Follower(nav) as follower:
        robot = Robot(nav, 0.0, 0.0, 0.0)
        robot.observe()
        nav.set_goal(args.goal)
        r = nav.update(robot.t)
        print(f"goal '{args.goal}': {r.state.name}; the 12-step sweep")
        for k in range(1, 13):
            robot.t = float(k)
            robot.yaw = math.atan2(math.sin(k * TURN), math.cos(k * TURN))
            robot.observe()
            r = nav.update(robot.t)
        print(f"  after the sweep: {r.state.name}, trigger {r.trigger.name}, "
              f"{r.candidate_count} candidates, explored {explored_area(nav):.1f} m^2")
        r = decide(nav, robot.t, r)
        log_decision(r)

        steps = 0
        for steps in range(1, args.steps + 1):
            if r.state in (intentnav.NavState.STOP, intentnav.NavState.EXHAUSTED):
                break
            action, outcome = follower.next_action(r, robot.x, robot.y, robot.yaw)
            robot.act(action)
            robot.t += 0.5
            robot.observe()
            r = decide(nav, robot.t, nav.update(robot.t))
            log_decision(r)

        png = os.path.join(args.out, "bev.png")
        nav.save_bev_png(png, draw_ids=True)
        area = explored_area(nav)
        frontiers = nav.update_frontiers()
        lat = nav.get_latency(intentnav.LatencyModule.MAP_UPDATE)
        print(f"after {steps} steps: state {r.state.name}, robot at ({robot.x:+.2f}, {robot.y:+.2f}), "
              f"{len(decisions)} decisions, {robot.collisions} blocked moves")
        print(f"explored {area:.1f} m^2 of the 40 m^2 rooms; {len(frontiers)} frontiers left")
        print(f"map update: {lat['count']} frames, median {lat['median_ms']:.2f} ms")
        print(f"BEV written to {png}; {time.monotonic() - started:.1f} s")
        if not decisions:
            print("error: no decision was made", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
