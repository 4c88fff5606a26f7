"""The decision loop in the two-room scene of samples/python/explore_room.py: sweep, first
decision, candidates, prompt, images, waypoint events, follower, requested decisions."""

import math
import os
import sys
import threading
import unittest

import numpy as np

import intentnav

SAMPLES = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                        "samples", "python"))
sys.path.insert(0, SAMPLES)
import explore_room as scene  # noqa: E402


class DecisionLoopTest(unittest.TestCase):
    def test_sweep_decide_follow(self):
        events = []
        with intentnav.Navigator() as nav:
            nav.set_waypoint_callback(events.append)
            robot = scene.Robot(nav, 0.0, 0.0, 0.0)
            robot.observe()
            self.assertEqual(nav.update(0.0).state, intentnav.NavState.IDLE)  # no goal yet
            nav.set_goal("chair")
            r = nav.update(0.0)
            self.assertEqual(r.state, intentnav.NavState.SWEEPING)
            self.assertIsNone(r.waypoint)
            for k in range(1, 13):
                robot.t, robot.yaw = float(k), math.atan2(math.sin(k * scene.TURN), math.cos(k * scene.TURN))
                robot.observe()
                r = nav.update(robot.t)
                if k < 12:
                    self.assertEqual(r.state, intentnav.NavState.SWEEPING)
            self.assertEqual(r.state, intentnav.NavState.DECIDING)
            self.assertEqual(r.trigger, intentnav.Trigger.FIRST)
            self.assertGreaterEqual(r.candidate_count, 1)
            with self.assertRaises(Exception):
                r.state = intentnav.NavState.IDLE  # frozen dataclass
            # wait_for_decision on another thread (ctypes drops the GIL during the call)
            # while this one keeps using the navigator.
            done = []
            th = threading.Thread(target=lambda: done.append(nav.wait_for_decision(30.0) is None))
            th.start()
            for _ in range(20):
                nav.get_window(intentnav.Window.LOCAL)
            th.join(30.0)
            self.assertEqual(done, [True])
            r = nav.update(12.25)
            self.assertEqual(r.state, intentnav.NavState.NAVIGATING)
            self.assertTrue(r.new_decision and r.has_waypoint)
            self.assertEqual(r.decision, 1)
            # The only way out of room A's explored part is through the doorway / room B.
            wx, wy = r.waypoint
            self.assertTrue(-2.5 < wx < 7.5 and -2.0 < wy < 2.0)
            self.assertEqual([e["kind"] for e in events], [0])
            self.assertEqual(events[0]["decision"], 1)
            self.assertAlmostEqual(events[0]["x"], wx)

            info = nav.get_decision()
            self.assertEqual((info.id, info.trigger), (1, intentnav.Trigger.FIRST))
            cands = nav.candidates()
            self.assertEqual(len(cands), info.candidate_count)
            self.assertEqual([c.id for c in cands], list(range(len(cands))))
            chosen = [c for c in cands if c.chosen]
            self.assertEqual(len(chosen), 1)
            # The robot has only turned on the spot at the origin: each candidate's distance
            # from its trajectory is its distance from the origin.
            for c in cands:
                self.assertAlmostEqual(c.trajectory_distance, math.hypot(c.x, c.y), places=9)
            self.assertAlmostEqual(chosen[0].x, wx)
            # One selection, answered by the built-in baseline; nothing went wrong.
            self.assertEqual(nav.get_selector_stats(),
                             dict(requests=1, answered=1, errors=0, invalid=0, timeouts=0,
                                  fallbacks=0, stale=0, late_answers=0, hung_workers=0))
            self.assertIn("<id_0>", nav.get_prompt())
            img = nav.candidate_image(0)
            self.assertEqual(img.ndim, 3)
            self.assertEqual(img.shape[2], 3)
            with self.assertRaises(intentnav.IndexOutOfRange):
                nav.candidate_image(99)
            self.assertEqual(nav.render_bev(draw_ids=True).shape, (448, 448, 3))

            # A requested decision (blacklisting would exhaust the single candidate here).
            nav.request_decision()
            q = nav.update(13.0)
            self.assertEqual(q.trigger, intentnav.Trigger.REQUESTED)
            nav.wait_for_decision(30.0)
            q = nav.update(13.25)
            self.assertEqual(q.decision, 2)

            # The follower drives towards the waypoint.
            with intentnav.Follower(nav) as follower:
                action, outcome = follower.next_action(q, robot.x, robot.y, robot.yaw)
                self.assertIsInstance(action, intentnav.Action)
                self.assertIn(outcome, (intentnav.FollowOutcome.MOVING, intentnav.FollowOutcome.UNREACHABLE,
                                        intentnav.FollowOutcome.TURNING))
                vx, vy, wz, _ = follower.next_velocity(q, robot.x, robot.y, robot.yaw)
                self.assertTrue(all(map(math.isfinite, (vx, vy, wz))))
                self.assertLessEqual(abs(vx), 0.5 + 1e-9)
                follower.reset()
                with self.assertRaises(TypeError):
                    intentnav.Follower(nav, no_such_option=1.0)
                with self.assertRaises(intentnav.InvalidArgument):
                    intentnav.Follower(nav, lookahead=-1.0)
            nav.set_waypoint_callback(None)

    def test_scene_depth_is_zero_copy_ready(self):
        d = scene.render_depth(0.0, 0.0, 0.0)
        self.assertEqual(d.dtype, np.float32)
        self.assertTrue(d.flags.c_contiguous)
        # Straight ahead at the horizon row +/- : the wall of room B at x = 7.5 is beyond
        # range through the doorway; the centre pixel below the horizon sees the floor.
        v = scene.HEIGHT - 1
        self.assertAlmostEqual(float(d[v, scene.WIDTH // 2]),
                               scene.CAM_Z * scene.FX / (v - scene.CY), places=4)


def sweep(nav):
    """Goal, the 12-step sweep at the origin; returns the update that requested the first
    decision."""
    robot = scene.Robot(nav, 0.0, 0.0, 0.0)
    robot.observe()
    nav.set_goal("chair")
    nav.update(0.0)
    for k in range(1, 13):
        robot.t, robot.yaw = float(k), math.atan2(math.sin(k * scene.TURN), math.cos(k * scene.TURN))
        robot.observe()
        r = nav.update(robot.t)
    return r


class SelectorTest(unittest.TestCase):
    def test_python_selector_sees_the_request(self):
        seen = []

        def select(req):
            seen.append(req)
            p = [0.0] * len(req.candidates)
            p[-1] = 1.0
            return p

        with intentnav.Navigator() as nav:
            nav.set_selector(select, name="py_last", wants_images=True)
            r = sweep(nav)
            self.assertEqual(r.state, intentnav.NavState.DECIDING)
            nav.wait_for_decision(30.0)
            r = nav.update(12.25)
            self.assertTrue(r.new_decision)
            self.assertEqual(len(seen), 1)
            req = seen[0]
            self.assertEqual(req.goal, "chair")
            self.assertEqual((req.agent_x, req.agent_y), (0.0, 0.0))
            self.assertIn("<id_0>", req.prompt)
            self.assertEqual(req.bev.shape, (448, 448, 3))
            self.assertEqual(len(req.images), len(req.candidates))
            self.assertEqual([c.id for c in req.candidates], list(range(len(req.candidates))))
            last = req.candidates[-1]
            self.assertAlmostEqual(r.waypoint_x, last.x)
            self.assertAlmostEqual(r.waypoint_y, last.y)
            nav.set_selector(None)  # back to the configured baseline

    def test_slow_selector_timeout(self):
        import time

        def slow(req):
            time.sleep(0.3)
            return [1.0] + [0.0] * (len(req.candidates) - 1)

        with intentnav.Navigator() as nav:
            nav.set_selector(slow, name="py_slow")
            sweep(nav)
            with self.assertRaises(intentnav.Timeout) as cm:
                nav.wait_for_decision(0.0)
            self.assertEqual(cm.exception.name, "TIMEOUT")
            nav.wait_for_decision(30.0)
            self.assertTrue(nav.update(12.25).new_decision)

    def test_failing_python_selector(self):
        def select(req):
            raise RuntimeError("model offline")

        with intentnav.Navigator() as nav:
            nav.set_selector(select, name="py_broken")
            sweep(nav)
            nav.wait_for_decision(30.0)
            with self.assertRaises(intentnav.SelectorFailed) as cm:
                nav.update(12.25)
            self.assertIn("py_broken", cm.exception.message)
            self.assertIsInstance(cm.exception.__cause__, RuntimeError)
            self.assertIn("model offline", str(cm.exception.__cause__))


if __name__ == "__main__":
    unittest.main()
