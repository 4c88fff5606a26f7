"""intentnav-serve (serve.py, chat_policy.py) over loopback: the routes, the
answer to the request the SDK sends (checked against the exported model run
directly on the same inputs, and against the model's permutation
equivariance), and specific 400s for requests it cannot answer."""
import base64
import io
import json
import math
import os
import threading
import unittest
import urllib.error
import urllib.request

import numpy as np
import torch
from PIL import Image

from intentnav_training.chat_policy import (Candidate, ChatPolicy, area_resize,
                                            path_feature, visit_feature)
from intentnav_training.serve import make_server

MODEL_DIR = os.path.join(os.path.dirname(__file__), "..", "..", "models",
                         "intentnav_selector")
torch.set_num_threads(1)


def data_url(rgb: np.ndarray, fmt: str) -> str:
    buf = io.BytesIO()
    Image.fromarray(rgb).save(buf, format=fmt)
    mime = "png" if fmt == "PNG" else "jpeg"
    return f"data:image/{mime};base64," + base64.b64encode(buf.getvalue()).decode()


def sdk_request(n=3, seed=0, with_images=True):
    """The shape modules/vlm sends (vllm dialect, id_token labels), images PNG
    so the pixels arrive exactly."""
    rng = np.random.default_rng(seed)
    bev = rng.integers(0, 256, (64, 64, 3), dtype=np.uint8)
    content = [{"type": "text", "text": "prompt <image> ..."},
               {"type": "image_url", "image_url": {"url": data_url(bev, "PNG")}}]
    cands = []
    for k in range(n):
        has = with_images and k != 1
        if has:
            ego = rng.integers(0, 256, (32, 32, 3), dtype=np.uint8)
            content.append({"type": "image_url",
                            "image_url": {"url": data_url(ego, "PNG")}})
        ang = rng.uniform(-math.pi, math.pi)
        cands.append({"label": f"<id_{k}>", "type": "target" if k == n - 1 else "frontier",
                      "followed": k == 0, "world": [float(k), 1.0],
                      "feature": [float(rng.uniform(0, 1)), math.sin(ang), math.cos(ang)],
                      "geodesic": 2.0 + k, "trajectory_distance": None,
                      "has_image": has})
    return {"model": "intentnav", "messages": [{"role": "user", "content": content}],
            "temperature": 0, "max_tokens": 8, "logprobs": True, "top_logprobs": 20,
            "structured_outputs": {"choice": [c["label"] for c in cands]},
            "intentnav_candidates": cands,
            "intentnav_state": {"goal": "chair", "agent": [0.0, 0.0], "yaw": 0.5}}


class AreaResizeAndFeatures(unittest.TestCase):
    def test_integer_factor_is_the_block_mean(self):
        img = np.arange(14 * 14 * 3, dtype=np.int64).reshape(14, 14, 3) % 251
        out = area_resize(img.astype(np.uint8), 2)
        want = np.rint(img.reshape(2, 7, 2, 7, 3).mean(axis=(1, 3)))
        np.testing.assert_array_equal(out, want.astype(np.uint8))

    def test_constant_image_stays_constant_at_any_factor(self):
        img = np.full((120, 160, 3), 77, np.uint8)
        self.assertTrue((area_resize(img, 32) == 77).all())

    def test_path_and_visit_features_follow_the_sdk_formulas(self):
        c = Candidate("<id_0>", False, False, (3.0, 4.0), (0.5, 0.0, 1.0), 10.0, 2.5, False)
        self.assertAlmostEqual(path_feature(c, (0.0, 0.0)), 0.5 * 10.0 / 5.0)
        self.assertAlmostEqual(visit_feature(c), 0.5)
        c.geodesic, c.trajectory_distance = 1e6, None
        self.assertAlmostEqual(path_feature(c, (0.0, 0.0)), 0.5 * 10.0)  # detour clipped
        self.assertEqual(visit_feature(c), 1.0)


class ServeOverLoopback(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = make_server(MODEL_DIR, "127.0.0.1", 0)
        cls.port = cls.server.server_address[1]
        cls.thread = threading.Thread(target=cls.server.serve_forever, daemon=True)
        cls.thread.start()
        cls.policy = ChatPolicy(MODEL_DIR)

    @classmethod
    def tearDownClass(cls):
        cls.server.shutdown()
        cls.server.server_close()

    def call(self, path, body=None):
        url = f"http://127.0.0.1:{self.port}{path}"
        data = None if body is None else (body if isinstance(body, bytes)
                                          else json.dumps(body).encode())
        req = urllib.request.Request(url, data=data,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=30) as r:
                return r.status, json.loads(r.read())
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read())

    def test_health_and_models(self):
        self.assertEqual(self.call("/health"), (200, {"status": "ok"}))
        status, models = self.call("/v1/models")
        self.assertEqual(status, 200)
        self.assertEqual(models["data"][0]["id"], "intentnav_selector")

    def test_answer_is_the_models_argmax_with_its_log_softmax(self):
        req = sdk_request()
        status, ans = self.call("/v1/chat/completions", req)
        self.assertEqual(status, 200)
        labels, logits = self.policy.logits(req)
        want = torch.log_softmax(torch.tensor(logits), 0).numpy()
        choice = ans["choices"][0]
        self.assertEqual(choice["message"]["content"], labels[int(np.argmax(logits))])
        top = {t["token"]: t["logprob"] for t in choice["logprobs"]["content"][0]["top_logprobs"]}
        self.assertEqual(set(top), set(labels))
        for k, label in enumerate(labels):
            self.assertAlmostEqual(top[label], want[k], places=5)
        self.assertAlmostEqual(sum(math.exp(v) for v in top.values()), 1.0, places=6)

    def test_reordered_candidates_get_the_same_scores(self):
        # The policy has no positional encoding over candidates: reordering the
        # candidates (and their images) must reorder the scores, label for label.
        req = sdk_request(n=4, seed=3, with_images=False)
        _, a = self.call("/v1/chat/completions", req)
        req["intentnav_candidates"].reverse()
        _, b = self.call("/v1/chat/completions", req)
        la = {t["token"]: t["logprob"] for t in a["choices"][0]["logprobs"]["content"][0]["top_logprobs"]}
        lb = {t["token"]: t["logprob"] for t in b["choices"][0]["logprobs"]["content"][0]["top_logprobs"]}
        for label in la:
            self.assertAlmostEqual(la[label], lb[label], places=4)
        self.assertEqual(a["choices"][0]["message"]["content"],
                         b["choices"][0]["message"]["content"])

    def test_requests_it_cannot_answer_are_400_with_a_reason(self):
        cases = {
            "intentnav_candidates": lambda r: r.pop("intentnav_candidates"),
            "expected 3 images": lambda r: r["messages"][0]["content"].pop(),
            "not a category": lambda r: r["intentnav_state"].update(goal="dragon"),
            "does not decode": lambda r: r["messages"][0]["content"][1]["image_url"].update(
                url="data:image/png;base64,AAAA"),
        }
        for needle, mutate in cases.items():
            req = sdk_request()
            mutate(req)
            status, ans = self.call("/v1/chat/completions", req)
            self.assertEqual(status, 400, needle)
            self.assertIn(needle, ans["error"]["message"])
        status, ans = self.call("/v1/chat/completions", b"{not json")
        self.assertEqual(status, 400)
        self.assertEqual(self.call("/v1/nothing")[0], 404)


if __name__ == "__main__":
    unittest.main()
