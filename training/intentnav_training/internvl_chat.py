"""The chat export of `intentnav-sim label --chat` rewritten for InternVL's
fine-tuning scripts, with the prompt exactly as the SDK's VLM selector sends it
(modules/vlm, docs/vlm.md):

* `<image_bev>` and each candidate block's `<image_ego>` that has a memory frame
  become `<image>` (so the `<image>` count equals the image list's length); a
  candidate without one gets the words `(no image)`, as in the request;
* with --labels letter, the `<id_k>` tokens become A..Z, a..f, the output
  instruction is restated, and the answer is the letter (the selector's
  label_style: letter, for a checkpoint without the reserved ID tokens).

    PYTHONPATH=training python3 -m intentnav_training.internvl_chat \\
        --corpus corpus --out corpus/internvl.jsonl [--labels letter]

Which candidates have a frame comes from samples.jsonl, written line for line
with chat.jsonl. Standard library only."""
from __future__ import annotations

import argparse
import json
import os
import re
from typing import List, Optional

ID_INSTRUCTION = "Choose one candidate token. Output only one token in the form <id_k>."


def letter(k: int) -> str:
    return chr(ord("A") + k) if k < 26 else chr(ord("a") + k - 26)


def rewrite_prompt(prompt: str, has_image: List[bool], labels: str = "id_token") -> str:
    """The SDK's request text (vllm dialect) for one exported prompt."""
    open_at = prompt.find("<candidates>")
    bev_at = prompt.find("<image_bev>")
    if bev_at < 0 or open_at < bev_at:
        raise ValueError("not an appendix G prompt (no <image_bev> before <candidates>)")
    head = prompt[:open_at].replace("<image_bev>", "<image>", 1)
    parts = prompt[open_at:].split("<image_ego>")
    if len(parts) != len(has_image) + 1:
        raise ValueError(f"{len(parts) - 1} candidate image slots for {len(has_image)} candidates")
    tail = parts[0]
    for k, has in enumerate(has_image):
        tail += ("<image>" if has else "(no image)") + parts[k + 1]
    text = head + tail
    if labels == "letter":
        n = len(has_image)
        for k in range(n):
            text = text.replace(f"id_token=<id_{k}> ", f"id_token={letter(k)} ", 1)
        names = ", ".join(letter(k) for k in range(n))
        text = text.replace(ID_INSTRUCTION,
                            f"Choose one candidate. Output only its id_token, one of: {names}.")
    return text


def rewrite_answer(answer: str, labels: str) -> str:
    m = re.fullmatch(r"<id_(\d+)>", answer)
    if labels == "letter" and m:
        return letter(int(m.group(1)))
    return answer


def convert(corpus: str, out: str, labels: str = "id_token") -> int:
    """Writes `out`; returns the number of conversations."""
    n = 0
    with open(os.path.join(corpus, "chat.jsonl"), encoding="utf-8") as chat, \
            open(os.path.join(corpus, "samples.jsonl"), encoding="utf-8") as samples, \
            open(out, "w", encoding="utf-8") as dst:
        for c_line, s_line in zip(chat, samples):
            c, s = json.loads(c_line), json.loads(s_line)
            if c["id"] != f"{s['episode_id']}/{s['step']}":
                raise ValueError(f"chat.jsonl and samples.jsonl disagree at line {n + 1}")
            has = [cand.get("image_file") is not None for cand in s["candidates"]]
            human, gpt = c["conversations"]
            prompt = rewrite_prompt(human["value"], has, labels)
            if prompt.count("<image>") != len(c["image"]):
                raise ValueError(f"line {n + 1}: {prompt.count('<image>')} <image> for "
                                 f"{len(c['image'])} images")
            c["conversations"] = [dict(human, value=prompt),
                                  dict(gpt, value=rewrite_answer(gpt["value"], labels))]
            dst.write(json.dumps(c) + "\n")
            n += 1
    return n


def main(argv: Optional[list] = None) -> None:
    ap = argparse.ArgumentParser(prog="python3 -m intentnav_training.internvl_chat",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--corpus", required=True, help="folder with chat.jsonl and samples.jsonl")
    ap.add_argument("--out", required=True)
    ap.add_argument("--labels", choices=["id_token", "letter"], default="id_token")
    a = ap.parse_args(argv)
    print(f"{convert(a.corpus, a.out, a.labels)} conversations -> {a.out}")


if __name__ == "__main__":
    main()
