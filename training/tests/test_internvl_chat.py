"""internvl_chat: the exported prompt rewritten exactly as the SDK's VLM selector
writes its request (the vllm golden file of modules/vlm is the reference)."""
import json
import os
import re
import tempfile
import unittest

from intentnav_training.internvl_chat import convert, rewrite_prompt

GOLDEN = os.path.join(os.path.dirname(__file__), "..", "..", "modules", "vlm", "tests",
                      "golden", "vllm_request.json")

# The navigator's prompt for the golden file's decision (policy::BuildPrompt, three
# candidates, goal chair), as `label --chat` exports it.
PROMPT = (
    "Imagine you are an autonomous robot in an indoor habitat environment.\n"
    "Inputs:\n"
    "- BEV grid map <image_bev> showing free space (white), occupied space (black), unexplored "
    "area (gray), frontier candidates (green dots), robot pose/heading (red arrow), past "
    "trajectory (blue line), and egocentric camera field of view (yellow cone). An orange dot "
    "may appear on the BEV map indicating the detected goal location.\n"
    "- Each candidate is paired with an egocentric RGB memory image <image_ego>, which provides "
    "local visual context around that candidate.\n"
    "- Goal: search for and navigate to **chair**.\n\n"
    "<state> <s> pos=(32, 32) yaw_deg=90.0 <e_s>\n\n"
    "<candidates>\n"
    "<cand> id_token=<id_0> type=frontier pos=(10, 20) Frontier view <image_ego> <e_cand>\n"
    "<cand> id_token=<id_1> type=frontier pos=(15, 23) Frontier view <image_ego> <e_cand>\n"
    "<cand> id_token=<id_2> type=target pos=(20, 26) Target view <image_ego> <e_cand>\n"
    "</candidates>\n\n"
    "Choose one candidate token. Output only one token in the form <id_k>.")


class RewritePrompt(unittest.TestCase):
    def test_matches_the_text_the_selector_sends(self):
        with open(GOLDEN, encoding="utf-8") as f:
            sent = json.load(f)["messages"][0]["content"][0]["text"]
        self.assertEqual(rewrite_prompt(PROMPT, [True, False, True]), sent)

    def test_letter_labels(self):
        text = rewrite_prompt(PROMPT, [True, True, True], "letter")
        self.assertNotIn("<id_", text)
        self.assertIn("id_token=C type=target", text)
        self.assertIn("one of: A, B, C.", text)

    def test_slot_count_must_match(self):
        with self.assertRaises(ValueError):
            rewrite_prompt(PROMPT, [True, True])


class Convert(unittest.TestCase):
    def test_a_corpus_line(self):
        with tempfile.TemporaryDirectory() as d:
            chat = {"id": "ep/3", "image": ["bev_0.png", "ego_0.jpg", "ego_1.jpg"],
                    "conversations": [{"from": "human", "value": PROMPT},
                                      {"from": "gpt", "value": "<id_2>"}]}
            sample = {"episode_id": "ep", "step": 3, "candidates": [
                {"image_file": "ego_0.jpg"}, {"image_file": None}, {"image_file": "ego_1.jpg"}]}
            with open(os.path.join(d, "chat.jsonl"), "w") as f:
                f.write(json.dumps(chat) + "\n")
            with open(os.path.join(d, "samples.jsonl"), "w") as f:
                f.write(json.dumps(sample) + "\n")
            out = os.path.join(d, "internvl.jsonl")
            self.assertEqual(convert(d, out, "letter"), 1)
            with open(out) as f:
                line = json.loads(f.readline())
            human, gpt = line["conversations"]
            self.assertEqual(len(re.findall("<image>", human["value"])), 3)
            self.assertEqual(gpt["value"], "C")
            self.assertEqual(line["image"], chat["image"])


if __name__ == "__main__":
    unittest.main()
