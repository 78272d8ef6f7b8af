"""Which kind of OpenAI-compatible server the LLM planner talks to, and how each one takes a constraint.

Every server speaks chat completions, but each reads output constraints from its own fields and most
ignore the others' without a word (vLLM drops an unknown top-level `grammar`; Ollama has no grammar at
all). So the constraint is sent in the form of the server at hand:

| server   | --constrain grammar                         | --constrain json                              |
|----------|---------------------------------------------|-----------------------------------------------|
| llamacpp | `grammar` (GBNF)                            | `json_schema`                                 |
| vllm     | `structured_outputs.grammar` (>= 0.10.2),   | `structured_outputs.json` (>= 0.10.2),        |
|          | `guided_grammar` before                     | `guided_json` before                          |
| ollama   | cannot (no grammar support)                 | `response_format` json_schema (Ollama >= 0.5  |
|          |                                             | turns it into its `format` schema)            |
| openai   | cannot                                      | `response_format` json_schema                 |

`--server auto` asks the server: GET /v1/models (`owned_by` is "llamacpp" or "vllm" there, llama.cpp's
entries carry `meta`), then Ollama's GET /api/version, vLLM's GET /version and llama.cpp's GET /props; a
host of api.openai.com is OpenAI. A server none of these identify is treated as plain OpenAI. A constraint
that the server cannot take is not sent: the planner warns (or, strict, refuses) and the record says
which constraint was applied.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal
from urllib.parse import urlsplit, urlunsplit

ServerKind = Literal["llamacpp", "vllm", "ollama", "openai"]
SERVERS: tuple[str, ...] = ("auto", "llamacpp", "vllm", "ollama", "openai")
# vLLM moved guided_* into structured_outputs in 0.10.2 and removed guided_* in 0.12.0
VLLM_STRUCTURED_OUTPUTS_SINCE = (0, 10, 2)


@dataclass
class ServerInfo:
    kind: ServerKind
    version: str | None = None
    detected_by: str = "--server"  # how we know: "--server", "GET /v1/models owned_by", ...
    probes: list[dict[str, Any]] = field(default_factory=list)  # each GET: path, status or error

    def to_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "version": self.version, "detected_by": self.detected_by,
                "probes": self.probes}  # fmt: skip


@dataclass
class Constraint:
    """What goes into the request for a constraint, and what the record and the user are told."""

    requested: str  # none | grammar | json
    applied: str  # none | grammar | json
    fields: dict[str, Any] = field(default_factory=dict)  # top-level body fields (extra_body)
    response_format: dict[str, Any] | None = None
    via: str | None = None  # the field it travels in, e.g. "structured_outputs.grammar"
    warning: str | None = None  # set when requested != applied

    def to_dict(self) -> dict[str, Any]:
        return {"requested": self.requested, "applied": self.applied, "via": self.via,
                "warning": self.warning}  # fmt: skip


def version_tuple(version: str | None) -> tuple[int, ...] | None:
    if not version:
        return None
    import re

    parts = []
    for piece in version.lstrip("v").split("."):
        leading = re.match(r"\d+", piece)  # "0rc1" is 0
        if leading is None:
            break
        parts.append(int(leading.group()))
    return tuple(parts) or None


def build_constraint(
    server: ServerInfo,
    requested: str,
    grammar: Callable[[], str],
    schema: Callable[[], dict],
) -> Constraint:
    """The request fields for `requested` on `server` (grammar/schema are built only when sent)."""
    if requested == "none":
        return Constraint("none", "none")
    kind = server.kind
    if requested == "grammar":
        if kind == "llamacpp":
            return Constraint("grammar", "grammar", {"grammar": grammar()}, via="grammar")
        if kind == "vllm":
            if _vllm_legacy(server):
                return Constraint("grammar", "grammar", {"guided_grammar": grammar()}, via="guided_grammar")
            return Constraint(
                "grammar", "grammar", {"structured_outputs": {"grammar": grammar()}},
                via="structured_outputs.grammar",
            )  # fmt: skip
        why = "Ollama has no grammar support" if kind == "ollama" else "OpenAI's API takes no grammar"
        return Constraint(
            "grammar",
            "none",
            warning=f"--constrain grammar cannot be applied: {why}; the reply goes unconstrained "
            "(use --constrain json, which this server supports)",
        )
    if requested == "json":
        if kind == "llamacpp":
            return Constraint("json", "json", {"json_schema": schema()}, via="json_schema")
        if kind == "vllm":
            if _vllm_legacy(server):
                return Constraint("json", "json", {"guided_json": schema()}, via="guided_json")
            return Constraint("json", "json", {"structured_outputs": {"json": schema()}},
                              via="structured_outputs.json")  # fmt: skip
        response_format = {"type": "json_schema", "json_schema": {"name": "clasp_plan", "schema": schema()}}
        return Constraint("json", "json", response_format=response_format, via="response_format")
    raise ValueError(f"constrain must be none, grammar or json, not {requested!r}")


def _vllm_legacy(server: ServerInfo) -> bool:
    version = version_tuple(server.version)
    return version is not None and version < VLLM_STRUCTURED_OUTPUTS_SINCE


# --- detection ------------------------------------------------------------------------------------------
Getter = Callable[[str], tuple[int | None, Any]]  # url -> (status or None on a transport error, JSON or None)


def root_of(url: str) -> str:
    """The base URL without a trailing /v1 (Ollama's /api and vLLM's /version live there)."""
    parts = urlsplit(url.rstrip("/"))
    path = parts.path[: -len("/v1")] if parts.path.endswith("/v1") else parts.path
    return urlunsplit((parts.scheme, parts.netloc, path, "", ""))


def detect_server(url: str, get: Getter) -> ServerInfo:
    """Which server answers at `url` (an OpenAI-compatible base URL), from what it says about itself."""
    probes: list[dict[str, Any]] = []
    if (urlsplit(url).hostname or "").endswith("api.openai.com"):
        return ServerInfo("openai", detected_by="host api.openai.com")

    def probe(target: str, label: str) -> Any:
        status, body = get(target)
        probes.append({"path": label, "status": status})
        return body if status == 200 else None

    base, root = url.rstrip("/"), root_of(url)
    models = probe(base + "/models", "/models")
    entries = models.get("data") if isinstance(models, dict) else None
    if isinstance(entries, list):
        owners = {str(e.get("owned_by", "")).lower() for e in entries if isinstance(e, dict)}
        if "llamacpp" in owners or any(isinstance(e, dict) and "meta" in e for e in entries):
            return ServerInfo("llamacpp", detected_by="GET /v1/models owned_by", probes=probes)
        if "vllm" in owners:
            version = _version(probe(root + "/version", "/version"))
            return ServerInfo("vllm", version, "GET /v1/models owned_by", probes)
        if owners & {"openai", "system", "openai-internal"}:
            return ServerInfo("openai", detected_by="GET /v1/models owned_by", probes=probes)
    version = _version(probe(root + "/api/version", "/api/version"))
    if version:
        return ServerInfo("ollama", version, "GET /api/version", probes)
    version = _version(probe(root + "/version", "/version"))
    if version:
        return ServerInfo("vllm", version, "GET /version", probes)
    props = probe(root + "/props", "/props")
    if isinstance(props, dict) and "default_generation_settings" in props:
        return ServerInfo("llamacpp", detected_by="GET /props", probes=probes)
    return ServerInfo("openai", detected_by="unidentified: treated as plain OpenAI", probes=probes)


def vllm_version(url: str, get: Getter) -> ServerInfo:
    """--server vllm: the version still decides the field names (structured_outputs or guided_*)."""
    status, body = get(root_of(url) + "/version")
    return ServerInfo("vllm", _version(body if status == 200 else None), "--server",
                      [{"path": "/version", "status": status}])  # fmt: skip


def _version(body: Any) -> str | None:
    if isinstance(body, dict) and isinstance(body.get("version"), str):
        return body["version"][:40]
    return None


def http_getter(headers: dict[str, str], timeout_s: float) -> Getter:
    """GET with the standard library (no redirects followed), JSON or None, never raising."""

    def get(url: str) -> tuple[int | None, Any]:
        import urllib.error
        import urllib.request

        class NoRedirect(urllib.request.HTTPRedirectHandler):
            def redirect_request(self, *args, **kwargs):  # a probe never follows a server elsewhere
                return None

        opener = urllib.request.build_opener(NoRedirect)
        request = urllib.request.Request(url, headers={"Accept": "application/json", **headers})
        try:
            with opener.open(request, timeout=timeout_s) as response:
                status, data = response.status, response.read(1_000_000)
        except urllib.error.HTTPError as exc:
            return exc.code, None
        except (urllib.error.URLError, OSError, ValueError):
            return None, None
        try:
            return status, json.loads(data)
        except (json.JSONDecodeError, UnicodeDecodeError, ValueError):
            return status, None

    return get
