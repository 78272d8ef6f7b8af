"""A scripted OpenAI-compatible chat-completions server on 127.0.0.1, for the LLM planner's tests.

FakeLLM(replies) serves POST /v1/chat/completions on a random free port, in a thread. Each request takes
the next scripted reply (the last one repeats):
  "text"                      -> 200 with that assistant message
  Status(code, message)       -> that HTTP error, OpenAI error body
  Slow(seconds, "text")       -> waits, then answers (for client timeouts)
  callable(request) -> reply  -> computed from the request body (one of the above)
Every request (path, headers, JSON body) is kept in .requests.
"""

from __future__ import annotations

import json
import threading
import time
from dataclasses import dataclass
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import openai
import pytest


@dataclass
class Status:
    code: int
    message: str = "error"


@dataclass
class Slow:
    seconds: float
    text: str


@dataclass
class Trickle:
    """A reply whose body is sent one byte every `interval` seconds (each read is quick, the whole slow)."""

    interval: float
    text: str


class FakeLLM:
    def __init__(self, replies):
        self.replies = list(replies)
        self.requests: list[dict] = []
        self._lock = threading.Lock()
        self._server: ThreadingHTTPServer | None = None

    @property
    def url(self) -> str:
        assert self._server is not None
        return f"http://127.0.0.1:{self._server.server_port}/v1"

    def _next(self, request: dict):
        with self._lock:
            self.requests.append(request)
            index = min(len(self.requests) - 1, len(self.replies) - 1)
            reply = self.replies[index]
        return reply(request) if callable(reply) else reply

    def __enter__(self) -> FakeLLM:
        fake = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self):  # noqa: N802 - http.server's naming
                length = int(self.headers.get("content-length", 0))
                body = json.loads(self.rfile.read(length) or b"{}")
                request = {"path": self.path, "headers": {k.lower(): v for k, v in self.headers.items()}}
                request["body"] = body
                reply = fake._next(request)
                if isinstance(reply, Slow):
                    time.sleep(reply.seconds)
                    reply = reply.text
                if isinstance(reply, Trickle):
                    self._trickle(reply)
                    return
                if isinstance(reply, Status):
                    payload = {"error": {"message": reply.message, "type": "error", "code": reply.code}}
                    self._send(reply.code, payload)
                    return
                self._send(
                    200,
                    {
                        "id": f"chatcmpl-{len(fake.requests)}",
                        "object": "chat.completion",
                        "created": 0,
                        "model": body.get("model", "fake"),
                        "choices": [
                            {
                                "index": 0,
                                "message": {"role": "assistant", "content": reply},
                                "finish_reason": "stop",
                            }
                        ],
                        "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2},
                    },
                )

            def _trickle(self, reply: Trickle) -> None:
                message = {"role": "assistant", "content": reply.text}
                data = json.dumps({"choices": [{"index": 0, "message": message}]}).encode()
                try:
                    self.send_response(200)
                    self.send_header("content-type", "application/json")
                    self.send_header("content-length", str(len(data)))
                    self.end_headers()
                    for i in range(len(data)):
                        self.wfile.write(data[i : i + 1])
                        self.wfile.flush()
                        time.sleep(reply.interval)
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def _send(self, code: int, payload: dict) -> None:
                data = json.dumps(payload).encode()
                try:
                    self.send_response(code)
                    self.send_header("content-type", "application/json")
                    self.send_header("content-length", str(len(data)))
                    self.end_headers()
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):
                    pass  # the client gave up (timeout tests)

            def log_message(self, *args):  # keep test output clean
                pass

        self._server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self._server.daemon_threads = True
        threading.Thread(target=self._server.serve_forever, daemon=True).start()
        return self

    def __exit__(self, *exc) -> None:
        assert self._server is not None
        self._server.shutdown()
        self._server.server_close()


def last_user(request: dict) -> str:
    return [m for m in request["body"]["messages"] if m["role"] == "user"][-1]["content"]


# --- the fake itself speaks the protocol the official client expects ----------------------------------
def test_fake_server_answers_the_openai_client():
    with FakeLLM(["hello", Status(503, "busy")]) as fake:
        client = openai.OpenAI(api_key="k", base_url=fake.url, max_retries=0)
        reply = client.chat.completions.create(model="m", messages=[{"role": "user", "content": "hi"}])
        assert reply.choices[0].message.content == "hello"
        with pytest.raises(openai.InternalServerError):
            client.chat.completions.create(model="m", messages=[{"role": "user", "content": "hi"}])
    assert fake.requests[0]["path"] == "/v1/chat/completions"
    assert fake.requests[0]["body"]["messages"][0]["content"] == "hi"
