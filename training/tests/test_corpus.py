"""Corpus reader: round trip with synthetic shards and clear errors."""
import json
import math
import os
import shutil
import tempfile
import unittest

import numpy as np
import torch

from intentnav_training import CATEGORIES, ROOM_TYPES
from intentnav_training.corpus import (FOLLOWED_CTYPE, CandidateDataset,
                                       Corpus, collate, find_shards,
                                       followed_flags, load_corpus,
                                       path_feature, split_by_episode,
                                       strategy_labels, visit_feature)
from intentnav_training.synthetic import write_synthetic_corpus

torch.set_num_threads(1)


class CorpusTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="intentnav-corpus-")
        cls.root = os.path.join(cls.tmp, "corpus")
        cls.shards = write_synthetic_corpus(cls.root, 60, shards=3, seed=3,
                                            max_candidates=10)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def copy_shard(self):
        dst = tempfile.mkdtemp(dir=self.tmp)
        shard = os.path.join(dst, "shard-00000-of-00001")
        shutil.copytree(self.shards[0], shard)
        return dst, shard

    def test_round_trip(self):
        c = load_corpus(self.root)
        self.assertEqual(len(c), 60)
        self.assertEqual(find_shards([self.root]), self.shards)
        # Re-read shard 1 by hand and compare against the flat arrays.
        base = 20
        lines = open(os.path.join(self.shards[1], "samples.jsonl")).read()
        recs = [json.loads(x) for x in lines.splitlines()]
        raw_bev = np.fromfile(os.path.join(self.shards[1], "bev.u8"), np.uint8)
        raw_ego = np.fromfile(os.path.join(self.shards[1], "ego.u8"), np.uint8)
        ego_base = int(json.load(open(os.path.join(
            self.shards[0], "shard.json")))["images"])
        for rec in recs:
            i = base + rec["sample"]
            self.assertEqual(c.episode[i], rec["episode_id"])
            self.assertEqual(CATEGORIES[c.goal[i]], rec["goal"])
            self.assertAlmostEqual(float(c.yaw[i]), rec["yaw"], places=5)
            k = rec["bev"]
            np.testing.assert_array_equal(
                c.bev[i].reshape(-1), raw_bev[k * 12288:(k + 1) * 12288])
            self.assertEqual(c.num_candidates(i), len(rec["candidates"]))
            for s in range(3):
                self.assertEqual(int(c.labels[i, s]), rec["labels"][str(s)])
            a = int(c.offsets[i])
            for j, cand in enumerate(rec["candidates"]):
                np.testing.assert_allclose(c.feature[a + j], cand["feature"],
                                           rtol=1e-6)
                if cand["geodesic"] is None:
                    self.assertTrue(math.isnan(c.geodesic[a + j]))
                else:
                    self.assertAlmostEqual(float(c.geodesic[a + j]),
                                           cand["geodesic"], places=4)
                self.assertEqual(int(c.ctype[a + j]),
                                 int(cand["type"] == "target"))
                if cand["trajectory_distance"] is None:
                    self.assertTrue(math.isnan(c.trajectory_distance[a + j]))
                else:
                    self.assertAlmostEqual(float(c.trajectory_distance[a + j]),
                                           cand["trajectory_distance"],
                                           places=4)
                self.assertEqual(int(c.room[a + j]),
                                 -1 if cand["room"] is None else
                                 ROOM_TYPES.index(cand["room"]))
                r = cand["image"]
                if r < 0:
                    self.assertEqual(int(c.image[a + j]), -1)
                else:
                    self.assertEqual(int(c.image[a + j]), r + ego_base)
                    np.testing.assert_array_equal(
                        c.ego[r + ego_base].reshape(-1),
                        raw_ego[r * 3072:(r + 1) * 3072])

    def test_label_strategy_and_permutation(self):
        c = load_corpus(self.root)
        for strategy in (0, 2):
            plain = CandidateDataset(c, label_strategy=strategy)
            perm = CandidateDataset(c, label_strategy=strategy, permute=True,
                                    seed=5)
            moved = 0
            for k in range(len(c)):
                a, b = plain[k], perm[k]
                self.assertEqual(int(a["label"]), int(c.labels[k, strategy]))
                # The remapped label points at the same candidate.
                np.testing.assert_array_equal(a["geometry"][a["label"]],
                                              b["geometry"][b["label"]])
                np.testing.assert_array_equal(a["ego"][a["label"]],
                                              b["ego"][b["label"]])
                moved += int(int(a["label"]) != int(b["label"]))
            self.assertGreater(moved, 10)
        # A new epoch draws a new order.
        perm.set_epoch(1)
        e1 = [perm[k]["geometry"][:, 0].tolist() for k in range(10)]
        perm.set_epoch(0)
        e0 = [perm[k]["geometry"][:, 0].tolist() for k in range(10)]
        self.assertNotEqual(e0, e1)

    def test_collate_pads_with_mask(self):
        c = load_corpus(self.root)
        ds = CandidateDataset(c)
        items = [ds[k] for k in range(8)]
        b = collate(items)
        n = [len(it["ctype"]) for it in items]
        self.assertEqual(b["mask"].shape, (8, max(n)))
        self.assertEqual(b["mask"].sum(1).tolist(), n)
        self.assertEqual(b["ego"].dtype, torch.uint8)
        self.assertEqual(b["bev"].shape, (8, 64, 64, 3))
        self.assertTrue((b["has_image"][~b["mask"]] == 0).all())

    def test_no_visual_memory_hides_pixels(self):
        c = load_corpus(self.root)
        ds = CandidateDataset(c, no_visual_memory=True)
        for k in range(len(c)):
            it = ds[k]
            self.assertEqual(it["has_image"].sum(), 0)
            self.assertEqual(int(it["ego"].max(initial=0)), 0)

    def test_augmentation_is_a_symmetry_of_the_world(self):
        # Rotations and mirrors of the world keep distances, types, the label
        # and the angular soft target; they move the BEV, the yaw and (mirror)
        # the sign of the relative bearing and the ego views.
        from intentnav_training.objective import angular_soft_target
        c = load_corpus(self.root)
        plain = CandidateDataset(c)
        aug = CandidateDataset(c, augment=True, seed=3)
        changed_bev = 0
        for k in range(min(40, len(c))):
            a, b = plain[k], aug[k]
            np.testing.assert_allclose(a["geometry"][:, 0], b["geometry"][:, 0])
            np.testing.assert_allclose(np.abs(a["geometry"][:, 1]),
                                       np.abs(b["geometry"][:, 1]), atol=1e-6)
            np.testing.assert_allclose(a["geometry"][:, 2], b["geometry"][:, 2])
            self.assertEqual(int(a["label"]), int(b["label"]))
            self.assertEqual(a["ctype"].tolist(), b["ctype"].tolist())
            n = len(a["ctype"])
            mask = torch.ones(1, n, dtype=torch.bool)
            qa = angular_soft_target(torch.tensor(a["bearing"])[None],
                                     torch.tensor([int(a["label"])]), mask)
            qb = angular_soft_target(torch.tensor(b["bearing"])[None],
                                     torch.tensor([int(b["label"])]), mask)
            torch.testing.assert_close(qa, qb, atol=1e-5, rtol=1e-5)
            # The BEV is the same picture, moved: same pixel multiset.
            self.assertEqual(sorted(a["bev"].reshape(-1).tolist()),
                             sorted(b["bev"].reshape(-1).tolist()))
            changed_bev += int(not np.array_equal(a["bev"], b["bev"]))
            # yaw -> yaw + k pi/2, or (mirror) pi - yaw + k pi/2.
            ya = math.atan2(float(a["state"][0]), float(a["state"][1]))
            yb = math.atan2(float(b["state"][0]), float(b["state"][1]))
            mirrored = bool((b["geometry"][:, 1] * a["geometry"][:, 1]
                             < -1e-9).any())
            base = math.pi - ya if mirrored else ya
            off = [abs(math.remainder(yb - base - q * math.pi / 2, 2 * math.pi))
                   for q in range(4)]
            self.assertLess(min(off), 1e-4)
        self.assertGreater(changed_bev, 0)

    def test_split_by_episode(self):
        c = load_corpus(self.root)
        tr, va = split_by_episode(c, 0.34, seed=1)
        self.assertEqual(len(tr) + len(va), len(c))
        self.assertGreater(len(va), 0)
        self.assertFalse({c.episode[i] for i in tr} &
                         {c.episode[i] for i in va})
        tr2, va2 = split_by_episode(c, 0.34, seed=1)
        np.testing.assert_array_equal(va, va2)

    def test_missing_file(self):
        dst, shard = self.copy_shard()
        os.remove(os.path.join(shard, "ego.u8"))
        with self.assertRaisesRegex(ValueError, "ego.u8"):
            load_corpus(dst)

    def test_wrong_byte_size(self):
        dst, shard = self.copy_shard()
        p = os.path.join(shard, "bev.u8")
        with open(p, "r+b") as fh:
            fh.truncate(os.path.getsize(p) - 5)
        with self.assertRaisesRegex(ValueError, r"bev\.u8.*size"):
            load_corpus(dst)

    def _edit_first_sample(self, fn):
        dst, shard = self.copy_shard()
        p = os.path.join(shard, "samples.jsonl")
        lines = open(p).read().splitlines()
        rec = json.loads(lines[0])
        fn(rec)
        lines[0] = json.dumps(rec)
        open(p, "w").write("\n".join(lines) + "\n")
        return dst

    def test_bad_label_index(self):
        dst = self._edit_first_sample(
            lambda r: r["labels"].__setitem__("1", len(r["candidates"])))
        with self.assertRaisesRegex(ValueError,
                                    r"samples\.jsonl:1.*labels\.1"):
            load_corpus(dst)

    def test_bad_goal_and_image(self):
        dst = self._edit_first_sample(lambda r: r.__setitem__("goal", "lamp"))
        with self.assertRaisesRegex(ValueError, "goal.*lamp"):
            load_corpus(dst)
        dst = self._edit_first_sample(
            lambda r: r["candidates"][0].__setitem__("image", 10 ** 6))
        with self.assertRaisesRegex(ValueError, "candidate 0.*image"):
            load_corpus(dst)

    def test_bad_geodesic_and_agent(self):
        for bad in (-1.0, "far", [2.0]):
            dst = self._edit_first_sample(
                lambda r: r["candidates"][0].__setitem__("geodesic", bad))
            with self.assertRaisesRegex(ValueError, "candidate 0.*geodesic"):
                load_corpus(dst)
        dst = self._edit_first_sample(lambda r: r.__setitem__("agent", [1.0]))
        with self.assertRaisesRegex(ValueError, "samples\\.jsonl:1.*agent"):
            load_corpus(dst)

    def test_bad_trajectory_distance_and_room(self):
        for bad in (-0.5, "near", [1.0], float("inf")):
            dst = self._edit_first_sample(
                lambda r: r["candidates"][0].__setitem__("trajectory_distance",
                                                         bad))
            with self.assertRaisesRegex(ValueError,
                                        "candidate 0.*trajectory_distance"):
                load_corpus(dst)
        for bad in ("garage", 3, ""):
            dst = self._edit_first_sample(
                lambda r: r["candidates"][0].__setitem__("room", bad))
            with self.assertRaisesRegex(ValueError, "candidate 0.*room"):
                load_corpus(dst)

    def test_corpora_without_trajectory_or_room_still_load(self):
        def drop(r):
            for cand in r["candidates"]:
                del cand["trajectory_distance"], cand["room"]
        c = load_corpus(self._edit_first_sample(drop))
        n = c.num_candidates(0)
        self.assertTrue(np.isnan(c.trajectory_distance[:n]).all())
        self.assertTrue((c.room[:n] == -1).all())
        np.testing.assert_array_equal(visit_feature(c)[:n], np.ones(n))

    def test_intent_labels(self):
        # The recorded intent is label strategy 3 where present, else 2.
        def mark(r):
            r["intent_label"] = 0 if r["candidates"][0]["type"] == "frontier" \
                else None
        c = load_corpus(self._edit_first_sample(mark))
        first = 0 if c.ctype[c.offsets[0]] == 0 else -1
        self.assertEqual(int(c.intent_label[0]), first)
        self.assertTrue((c.intent_label[1:] == -1).all())
        s3 = strategy_labels(c, 3)
        self.assertEqual(int(s3[0]), 0 if first == 0 else int(c.labels[0, 2]))
        np.testing.assert_array_equal(s3[1:], c.labels[1:, 2])
        with self.assertRaisesRegex(ValueError, "label_strategy"):
            strategy_labels(c, 4)
        for bad in (-1, 99, "0", True):
            dst = self._edit_first_sample(
                lambda r: r.__setitem__("intent_label", bad))
            with self.assertRaisesRegex(ValueError, "intent_label"):
                load_corpus(dst)

    def test_corpora_without_path_lengths_still_load(self):
        def drop(r):
            for cand in r["candidates"]:
                del cand["geodesic"]
        c = load_corpus(self._edit_first_sample(drop))
        n = c.num_candidates(0)
        self.assertTrue(np.isnan(c.geodesic[:n]).all())
        # Unknown path length: the feature falls back to d_norm.
        np.testing.assert_array_equal(path_feature(c)[:n], c.feature[:n, 0])

    def test_bad_format_and_missing_shard(self):
        dst, shard = self.copy_shard()
        meta = json.load(open(os.path.join(shard, "shard.json")))
        meta["format"] = "other/9"
        json.dump(meta, open(os.path.join(shard, "shard.json"), "w"))
        with self.assertRaisesRegex(ValueError, "shard.json.*format"):
            load_corpus(dst)
        with self.assertRaisesRegex(ValueError, "no shard"):
            load_corpus(tempfile.mkdtemp(dir=self.tmp))


class FollowedFlagsTest(unittest.TestCase):
    """The frontier continuing the previous sample's labelled intent."""

    def corpus(self, worlds, ctypes, labels, episodes, steps):
        offsets = np.cumsum([0] + [len(w) for w in worlds])
        S, T = len(worlds), int(offsets[-1])
        return Corpus(
            bev=np.zeros((S, 64, 64, 3), np.uint8),
            ego=np.zeros((0, 32, 32, 3), np.uint8),
            goal=np.zeros(S, np.int64), yaw=np.zeros(S, np.float32),
            labels=np.array([[l, l, l] for l in labels], np.int64),
            target_step=np.zeros(S, bool), fallback=np.zeros(S, bool),
            offsets=offsets.astype(np.int64),
            feature=np.tile(np.array([0.1, 0.0, 1.0], np.float32), (T, 1)),
            bearing=np.zeros(T, np.float32), image=np.full(T, -1, np.int64),
            ctype=np.array([t for ts in ctypes for t in ts], np.int64),
            world=np.array([w for ws in worlds for w in ws], np.float32),
            step=np.array(steps, np.int64), episode=list(episodes))

    def test_marks_the_frontier_nearest_the_previous_label(self):
        c = self.corpus(
            worlds=[[(0, 0), (5, 0)],            # label 1: heading for (5, 0)
                    [(0.5, 0), (5.8, 0.5), (4.0, 0.2)],  # (5.8, 0.5) is 0.94 m away
                    [(9, 9), (0, 3)],            # nothing within 1.5 m of (5.8, 0.5)
                    [(9, 9.5), (1, 1)],          # new episode: no previous intent
                    [(9, 9.2), (2, 2), (9, 9.4)]],  # previous label is the target
            ctypes=[[0, 0], [0, 0, 0], [0, 0], [0, 1], [0, 0, 1]],
            labels=[1, 1, 0, 1, 0], episodes=["a", "a", "a", "b", "b"],
            steps=[12, 14, 16, 12, 14])
        f = followed_flags(c, 2)
        self.assertEqual(f.tolist(), [False, False,
                                      False, True, False,
                                      False, False,
                                      False, False,
                                      False, False, False])
        # The radius is the SDK's: 1.5 m; a tighter one drops the 0.94 m match.
        self.assertFalse(followed_flags(c, 2, radius=0.9).any())

    def test_dataset_turns_followed_frontiers_into_type_two(self):
        c = self.corpus(worlds=[[(0, 0), (5, 0)], [(5.2, 0), (0, 1)]],
                        ctypes=[[0, 0], [0, 0]], labels=[1, 0],
                        episodes=["a", "a"], steps=[12, 14])
        on = CandidateDataset(c, followed=True)[1]["ctype"].tolist()
        off = CandidateDataset(c, followed=False)[1]["ctype"].tolist()
        self.assertEqual(on, [FOLLOWED_CTYPE, 0])
        self.assertEqual(off, [0, 0])

    def test_decisions_are_frontier_labels_off_the_followed_frontier(self):
        # Sample 1 keeps going (its label, candidate 0, is the followed
        # frontier); sample 2 changes its mind (label 1, not the followed
        # candidate 0); sample 0 has nothing to follow; sample 3 is a target
        # step, never a decision.
        c = self.corpus(worlds=[[(0, 0), (5, 0)], [(5.2, 0), (0, 1)],
                                [(5.3, 0), (0, 2)], [(5.3, 0), (0, 2)]],
                        ctypes=[[0, 0], [0, 0], [0, 0], [0, 1]],
                        labels=[1, 0, 1, 1], episodes=["a"] * 4,
                        steps=[12, 14, 16, 18])
        c.target_step[3] = True
        ds = CandidateDataset(c, followed=True)
        self.assertEqual([bool(ds[i]["decision"]) for i in range(4)],
                         [True, False, True, False])
        # Without followed marks every frontier-label step is a decision.
        ds = CandidateDataset(c, followed=False)
        self.assertEqual([bool(ds[i]["decision"]) for i in range(4)],
                         [True, True, True, False])
        self.assertEqual(collate([ds[i] for i in range(4)])["decision"].tolist(),
                         [True, True, True, False])


class VisitFeatureTest(unittest.TestCase):
    """The fifth geometry column: distance from the trajectory over 5 m."""

    def corpus(self):
        return Corpus(
            bev=np.zeros((1, 64, 64, 3), np.uint8),
            ego=np.zeros((0, 32, 32, 3), np.uint8),
            goal=np.zeros(1, np.int64), yaw=np.zeros(1, np.float32),
            labels=np.array([[1, 1, 1]], np.int64),
            target_step=np.zeros(1, bool),
            fallback=np.zeros(1, bool), offsets=np.array([0, 4], np.int64),
            feature=np.array([[0.15, 0, 1], [0.2, 1, 0], [0.05, 0, -1],
                              [0.1, -1, 0]], np.float32),
            bearing=np.zeros(4, np.float32), image=np.full(4, -1, np.int64),
            ctype=np.zeros(4, np.int64),
            world=np.array([[4, 1], [1, 5], [1, 2], [1, 1]], np.float32),
            geodesic=np.array([6.0, np.nan, 50.0, 0.4], np.float32),
            agent=np.array([[1, 1]], np.float32),
            trajectory_distance=np.array([0.0, 2.5, 12.0, np.nan],
                                         np.float32),
            room=np.array([0, 6, -1, 2], np.int64),
            step=np.zeros(1, np.int64), episode=["a"])

    def test_clipped_ratio_and_unknown_is_far(self):
        c = self.corpus()
        np.testing.assert_allclose(visit_feature(c), [0.0, 0.5, 1.0, 1.0])
        g = CandidateDataset(c, path=True, visit=True)[0]["geometry"]
        self.assertEqual(g.shape, (4, 5))
        np.testing.assert_allclose(g[:, 3], path_feature(c), rtol=1e-6)
        np.testing.assert_allclose(g[:, 4], [0.0, 0.5, 1.0, 1.0])
        with self.assertRaisesRegex(ValueError, "path"):
            CandidateDataset(c, visit=True)
        # Augmentation leaves it alone; a permutation moves it, and the room
        # types, with their candidates.
        for seed in range(8):
            it = CandidateDataset(c, path=True, visit=True, augment=True,
                                  permute=True, seed=seed)[0]
            rows = [int(np.nonzero(np.isclose(g[:, 0], x))[0][0])
                    for x in it["geometry"][:, 0]]
            np.testing.assert_array_equal(it["geometry"][:, 4], g[rows, 4])
            np.testing.assert_array_equal(it["room"], c.room[rows])
            self.assertEqual(rows[int(it["label"])], 1)
        b = collate([CandidateDataset(c)[0],
                     CandidateDataset(c, indices=[0])[0]])
        np.testing.assert_array_equal(b["room"][0].numpy(), c.room)


class PathFeatureTest(unittest.TestCase):
    """The fourth geometry column: path length in d_norm units."""

    def test_scales_d_norm_by_the_detour(self):
        # Agent at (1, 1). Candidate 0: 3 m away in a straight line, 6 m by
        # path (d_norm 0.15 -> 0.30). Candidate 1: path unknown (d_norm kept).
        # Candidate 2: a 50x detour is clipped to 10x. Candidate 3: on the
        # agent (ratio undefined, d_norm kept).
        c = Corpus(
            bev=np.zeros((1, 64, 64, 3), np.uint8),
            ego=np.zeros((0, 32, 32, 3), np.uint8),
            goal=np.zeros(1, np.int64), yaw=np.zeros(1, np.float32),
            labels=np.zeros((1, 3), np.int64), target_step=np.zeros(1, bool),
            fallback=np.zeros(1, bool), offsets=np.array([0, 4], np.int64),
            feature=np.array([[0.15, 0, 1], [0.2, 0, 1], [0.05, 0, 1],
                              [0.0, 0, 1]], np.float32),
            bearing=np.zeros(4, np.float32), image=np.full(4, -1, np.int64),
            ctype=np.zeros(4, np.int64),
            world=np.array([[4, 1], [1, 5], [1, 2], [1, 1]], np.float32),
            geodesic=np.array([6.0, np.nan, 50.0, 0.4], np.float32),
            agent=np.array([[1, 1]], np.float32),
            step=np.zeros(1, np.int64), episode=["a"])
        np.testing.assert_allclose(path_feature(c), [0.30, 0.2, 0.5, 0.0],
                                   rtol=1e-6)
        g = CandidateDataset(c, path=True)[0]["geometry"]
        self.assertEqual(g.shape, (4, 4))
        np.testing.assert_allclose(g[:, 3], [0.30, 0.2, 0.5, 0.0], rtol=1e-6)
        self.assertEqual(CandidateDataset(c)[0]["geometry"].shape, (4, 3))
        # Mirror / rotation augmentation leaves the distances alone.
        for seed in range(8):
            ga = CandidateDataset(c, path=True, augment=True,
                                  seed=seed)[0]["geometry"]
            np.testing.assert_array_equal(ga[:, [0, 2, 3]], g[:, [0, 2, 3]])
            np.testing.assert_array_equal(np.abs(ga[:, 1]), np.abs(g[:, 1]))


if __name__ == "__main__":
    unittest.main()
