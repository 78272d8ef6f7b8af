"""A scripted OpenAI-compatible chat-completions server on 127.0.0.1, for the LLM planner's tests.

FakeLLM(replies) serves POST /v1/chat/completions on a random free port, in a thread. Each request takes
the next scripted reply (the last one repeats):
  "text"                      -> 200 with that assistant message
  Status(code, message)       -> that HTTP error, OpenAI error body
  Slow(seconds, "text")       -> waits, then answers (for client timeouts)
  callable(request) -> reply  -> computed from the request body (one of the above)
Every request (path, headers, JSON body) is kept in .requests.

FakeLLM(replies, dialect=...) speaks one server's dialect: it answers that server's GET endpoints the
way the real one does (/v1/models owned_by, Ollama's /api/version, vLLM's /version, llama.cpp's
/props; kept in .probes) and answers 400 to a chat request carrying another server's constraint fields
(the real ones mostly ignore them silently, which is what the planner must never rely on). dialect=None
is a bare OpenAI-compatible server that answers no GET.
"""

from __future__ import annotations

import json
import threading
import time
from dataclasses import dataclass
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer


@dataclass
class Status:
    code: int
    message: str = "error"
    headers: dict | None = None  # e.g. {"Retry-After": "2"}


# Which constraint fields each dialect reads (vllm-legacy: vLLM before 0.10.2, guided_* fields)
CONSTRAINT_FIELDS = {"grammar", "json_schema", "structured_outputs", "guided_grammar", "guided_json",
                     "response_format", "format"}  # fmt: skip
DIALECT_FIELDS = {
    "llamacpp": {"grammar", "json_schema", "response_format"},
    "vllm": {"structured_outputs", "response_format"},
    "vllm-legacy": {"guided_grammar", "guided_json", "response_format"},
    "ollama": {"response_format"},
    "openai": {"response_format"},
}


def _older(version: str, than: tuple[int, ...]) -> bool:
    return tuple(int(p) for p in version.split(".")) < than


def dialect_get(dialect: str | None, version: str | None, path: str) -> tuple[int, dict | None]:
    """What each server answers to the GETs that identify it."""
    kind = "vllm" if dialect and dialect.startswith("vllm") else dialect
    models = {
        "llamacpp": {"owned_by": "llamacpp", "meta": {"n_ctx_train": 4096}},
        "vllm": {"owned_by": "vllm", "root": "m", "max_model_len": 4096},
        "ollama": {"owned_by": "library"},
        "openai": {"owned_by": "system"},
    }
    if path == "/v1/models" and kind in models:
        return 200, {"object": "list", "data": [{"id": "m", "object": "model", "created": 0, **models[kind]}]}
    if path == "/version" and kind == "vllm":
        return 200, {"version": version or "0.11.0"}
    if path == "/api/version" and kind == "ollama":
        return 200, {"version": version or "0.6.5"}
    if path == "/props" and kind == "llamacpp":
        return 200, {"default_generation_settings": {"n_ctx": 4096}, "total_slots": 1}
    return 404, {"error": {"message": "not found", "code": 404}}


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
    def __init__(self, replies, dialect: str | None = None, version: str | None = None):
        self.replies = list(replies)
        self.dialect = dialect
        self.version = version
        self.requests: list[dict] = []
        self.probes: list[str] = []  # the GET paths asked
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
            def do_GET(self):  # noqa: N802 - http.server's naming
                with fake._lock:
                    fake.probes.append(self.path)
                if fake.dialect is None:
                    self._send(404, {"error": "not found"})
                    return
                self._send(*dialect_get(fake.dialect, fake.version, self.path))

            def do_POST(self):  # noqa: N802 - http.server's naming
                length = int(self.headers.get("content-length", 0))
                body = json.loads(self.rfile.read(length) or b"{}")
                request = {"path": self.path, "headers": {k.lower(): v for k, v in self.headers.items()}}
                request["body"] = body
                if fake.dialect is not None:
                    dialect = fake.dialect
                    if dialect == "vllm" and fake.version and _older(fake.version, (0, 10, 2)):
                        dialect = "vllm-legacy"
                    foreign = (set(body) & CONSTRAINT_FIELDS) - DIALECT_FIELDS[dialect]
                    if foreign:
                        with fake._lock:
                            fake.requests.append(request)
                        message = f"{dialect} does not read {sorted(foreign)}"
                        self._send(400, {"error": {"message": message, "type": "invalid_request_error"}})
                        return
                reply = fake._next(request)
                if isinstance(reply, Slow):
                    time.sleep(reply.seconds)
                    reply = reply.text
                if isinstance(reply, Trickle):
                    self._trickle(reply)
                    return
                if isinstance(reply, Status):
                    payload = {"error": {"message": reply.message, "type": "error", "code": reply.code}}
                    self._send(reply.code, payload, reply.headers)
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

            def _send(self, code: int, payload: dict | None, headers: dict | None = None) -> None:
                data = json.dumps(payload).encode()
                try:
                    self.send_response(code)
                    for name, value in (headers or {}).items():
                        self.send_header(name, value)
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


GOOD = 'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\nrelease()\n'
LLM_VARIABLES = ("CLASP_LLM_API_KEY", "OPENAI_API_KEY", "CLASP_LLM_URL", "CLASP_LLM_MODEL")


def clear_llm_environment(monkeypatch) -> None:
    """No key, URL or model from the machine the tests run on."""
    for name in LLM_VARIABLES:
        monkeypatch.delenv(name, raising=False)


def planner(fake: FakeLLM, **options):
    """The LLM planner against a fake, with a model name and no real sleeping between retries."""
    from clasp_cli.planning import make_planner

    options.setdefault("model", "fake-model")
    options.setdefault("sleep", lambda s: None)
    return make_planner("llm", url=fake.url, **options)
