"""A chat-completions server that misbehaves on purpose, for the VLM selector's
failure tests (test_vlm_servers.cpp). Standard library only.

    python3 misbehaving_server.py --mode MODE

prints "listening on http://127.0.0.1:PORT/v1" and serves until killed.
/v1/models answers 200 in every mode; POST /v1/chat/completions answers:

  ok            the first active label (from intentnav_candidates or the
                vLLM choice list), with logprobs
  slow          the same, after --delay seconds (longer than the test's timeout)
  http500       HTTP 500 with an OpenAI-style error body
  http429       HTTP 429, always
  busy_once     HTTP 503 on the first request, then as ok
  malformed     HTTP 200 with a body that is not JSON
  unknown_label HTTP 200 naming a candidate that does not exist
  empty         HTTP 200 with an empty answer
  refusal       HTTP 200 with message.refusal set
  close_mid_body  headers promising 4096 bytes, a few bytes, then the
                connection is closed
GET /stats answers {"posts": N}: how many chat requests arrived."""
import argparse
import json
import socket
import sys
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

POSTS = 0
LOCK = threading.Lock()


def labels_of(body):
    cands = body.get("intentnav_candidates")
    if isinstance(cands, list) and cands:
        return [c.get("label") for c in cands]
    return list(body.get("structured_outputs", {}).get("choice", []))


def completion(content, refusal=None):
    msg = {"role": "assistant", "content": content}
    if refusal is not None:
        msg["refusal"] = refusal
    return {"id": "x", "object": "chat.completion", "created": 0, "model": "m",
            "choices": [{"index": 0, "message": msg, "finish_reason": "stop"}]}


class Handler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"

    def log_message(self, fmt, *args):
        pass

    def send(self, status, payload, content_type="application/json"):
        data = payload if isinstance(payload, bytes) else json.dumps(payload).encode()
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def do_GET(self):
        if self.path == "/stats":
            with LOCK:
                self.send(200, {"posts": POSTS})
        else:
            self.send(200, {"object": "list", "data": [{"id": "m", "object": "model"}]})

    def do_POST(self):
        global POSTS
        body = json.loads(self.rfile.read(int(self.headers.get("Content-Length", "0"))))
        with LOCK:
            POSTS += 1
            first = POSTS == 1
        mode = self.server.mode
        labels = labels_of(body)
        if mode == "slow":
            time.sleep(self.server.delay)
        if mode == "http500":
            self.send(500, {"error": {"message": "internal error", "type": "server_error"}})
        elif mode == "http429":
            self.send(429, {"error": {"message": "rate limited", "type": "rate_limit"}})
        elif mode == "busy_once" and first:
            self.send(503, {"error": {"message": "loading", "type": "unavailable"}})
        elif mode == "malformed":
            self.send(200, b'{"choices": [ {"message": ', "application/json")
        elif mode == "unknown_label":
            self.send(200, completion("<id_99>"))
        elif mode == "empty":
            self.send(200, completion("  "))
        elif mode == "refusal":
            self.send(200, completion(None, refusal="I cannot help with that."))
        elif mode == "close_mid_body":
            self.send_response(200)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", "4096")
            self.end_headers()
            self.wfile.write(b'{"choices": [')
            self.wfile.flush()
            self.connection.shutdown(socket.SHUT_RDWR)
            self.close_connection = True
        else:
            self.send(200, completion(labels[0] if labels else ""))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mode", default="ok")
    ap.add_argument("--delay", type=float, default=30.0)
    a = ap.parse_args()
    server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    server.daemon_threads = True
    server.mode, server.delay = a.mode, a.delay
    print(f"listening on http://127.0.0.1:{server.server_address[1]}/v1", flush=True)
    server.serve_forever()


if __name__ == "__main__":
    sys.exit(main())
