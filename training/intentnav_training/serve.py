"""intentnav-serve: the shipped compact model behind an OpenAI-compatible
chat-completions endpoint, so the SDK's VLM selector (modules/vlm) can be run
and tested end to end against a real server without a GPU or VLM weights.

    PYTHONPATH=training python3 -m intentnav_training.serve \\
        --model models/intentnav_selector --host 127.0.0.1 --port 8000

Routes: POST /v1/chat/completions (the request the SDK sends, see
chat_policy.py), GET /v1/models, GET /health. Standard library HTTP
(ThreadingHTTPServer); one model call at a time. The first line on stdout is
"intentnav-serve: listening on http://HOST:PORT/v1" (with --port 0 the port
the system chose)."""
from __future__ import annotations

import argparse
import itertools
import json
import sys
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import torch

from .chat_policy import ChatPolicy, RequestError

MAX_BODY_BYTES = 64 << 20


class _Handler(BaseHTTPRequestHandler):
    server_version = "intentnav-serve/1"
    protocol_version = "HTTP/1.1"
    policy: ChatPolicy = None
    lock = threading.Lock()
    serial = itertools.count(1)

    def log_message(self, fmt, *args):  # quiet by default: tests run many requests
        if self.server.verbose:
            sys.stderr.write("intentnav-serve: " + (fmt % args) + "\n")

    def _send(self, status: int, obj: dict) -> None:
        data = json.dumps(obj).encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def _error(self, status: int, message: str) -> None:
        self._send(status, {"error": {"message": message, "type": "invalid_request_error",
                                      "code": status}})

    def do_GET(self) -> None:  # noqa: N802 (http.server's naming)
        if self.path == "/health":
            self._send(200, {"status": "ok"})
        elif self.path == "/v1/models":
            self._send(200, {"object": "list", "data": [
                {"id": self.policy.name, "object": "model", "owned_by": "intentnav"}]})
        else:
            self._error(404, "no such route")

    def do_POST(self) -> None:  # noqa: N802
        if self.path != "/v1/chat/completions":
            self._error(404, "no such route")
            return
        try:
            length = int(self.headers.get("Content-Length", ""))
        except ValueError:
            self._error(411, "Content-Length required")
            return
        if length < 0 or length > MAX_BODY_BYTES:
            self._error(413, "request body too large")
            return
        raw = self.rfile.read(length)
        try:
            body = json.loads(raw)
            if not isinstance(body, dict):
                raise RequestError("the request body must be a JSON object")
            with self.lock:
                answer = self.policy.answer(body, next(self.serial), int(time.time()))
        except (ValueError, RequestError) as e:  # json.JSONDecodeError is a ValueError
            self._error(400, str(e)[:200])
            return
        self._send(200, answer)


def make_server(model_dir: str, host: str, port: int, verbose: bool = False
                ) -> ThreadingHTTPServer:
    handler = type("Handler", (_Handler,), {"policy": ChatPolicy(model_dir)})
    server = ThreadingHTTPServer((host, port), handler)
    server.daemon_threads = True
    server.verbose = verbose
    return server


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(prog="python3 -m intentnav_training.serve",
                                 description="Serve an exported model as an "
                                             "OpenAI-compatible chat-completions endpoint")
    ap.add_argument("--model", required=True, help="exported model directory (export.py)")
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=8000, help="0: any free port")
    ap.add_argument("--verbose", action="store_true", help="log each request to stderr")
    a = ap.parse_args(argv)
    torch.set_num_threads(1)
    server = make_server(a.model, a.host, a.port, a.verbose)
    host, port = server.server_address[:2]
    print(f"intentnav-serve: listening on http://{host}:{port}/v1", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()


if __name__ == "__main__":
    main()
