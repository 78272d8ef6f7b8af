"""The LLM planner: any OpenAI-compatible chat-completions server (Ollama, llama.cpp, vLLM, hosted).

It talks through the official `openai` client. The prompt is built from data (prompt.py); the reply is
parsed into the plan language and checked against the keypoints and scene; the diagnostics of a reply
that fails go back to the model (up to max_repairs times); a plan that still fails raises PlanningError
and is never executed. Output can be constrained by the plan grammar (GBNF) or by a JSON schema, both
narrowed to the visible descriptors, and sent in the fields of the server at hand (servers.py: llama.cpp,
vLLM, Ollama, OpenAI; `server="auto"` asks the server which it is).

The API key is read from CLASP_LLM_API_KEY or OPENAI_API_KEY only, sent as a bearer token, and never
printed, logged or stored in a record (errors are scrubbed of it too).
"""

from __future__ import annotations

import copy
import os
import time
from collections.abc import Callable
from typing import Any, Literal

from clasp_cli import secrets
from clasp_cli.dsl.checker import CheckContext, check_plan
from clasp_cli.dsl.diagnostics import Diagnostic, DslError, has_errors
from clasp_cli.dsl.keypoints import KeypointSet
from clasp_cli.dsl.primitive_spec import PrimitiveLibrary, default_primitives
from clasp_cli.dsl.scene import RECEPTACLES, SceneSpec
from clasp_cli.dsl.task_library import TaskLibrary, default_tasks
from clasp_cli.garments.ontology import CATEGORIES, DESCRIPTORS
from clasp_cli.planning.base import Attempt, PlanningError, PlanRecord, PlanResult, ReplanRequest
from clasp_cli.planning.llm.gbnf import plan_gbnf
from clasp_cli.planning.llm.prompt import (
    REASONING_REQUEST,
    PromptContext,
    build_messages,
    choose_examples,
    plan_after_reasoning,
    repair_message,
)
from clasp_cli.planning.llm.reply import parse_reply
from clasp_cli.planning.llm.servers import (
    SERVERS,
    Constraint,
    ServerInfo,
    build_constraint,
    detect_server,
    http_getter,
    vllm_version,
)
from clasp_cli.planning.reading.intent import parse_instruction
from clasp_cli.planning.reading.resolve import resolve_task

DEFAULT_URL = "http://localhost:11434/v1"  # Ollama's OpenAI-compatible endpoint
KEY_VARIABLES = ("CLASP_LLM_API_KEY", "OPENAI_API_KEY")
Constrain = Literal["none", "grammar", "json"]
CANNOT = "CANNOT"  # the model's way to refuse (see the system prompt)
# A plan is a few hundred characters; a 5 MB reply of 180,000 steps was parsed whole before this cap
MAX_REPLY_CHARS = 32_000
_RETRY_STATUS = {408, 409, 429}
PROBE_TIMEOUT_S = 5.0  # each GET that asks a server what it is (--server auto)


def api_key_from_env() -> str | None:
    for name in KEY_VARIABLES:
        value = os.environ.get(name)
        if value:
            return value
    return None


def plan_json_schema(garment: str, descriptors: tuple[str, ...], library: PrimitiveLibrary) -> dict:
    """The YAML plan form's JSON schema, narrowed to one garment and its visible descriptors."""
    from clasp_cli.dsl.schema import plan_yaml_schema

    every = {d for names in DESCRIPTORS.values() for d in names}
    schema = copy.deepcopy(plan_yaml_schema(library))

    def narrow(node: Any) -> None:
        if isinstance(node, dict):
            enum = node.get("enum")
            if isinstance(enum, list) and enum and set(enum) <= every and len(enum) > 2:
                node["enum"] = list(descriptors)
            elif isinstance(enum, list) and set(enum) == set(CATEGORIES):
                node["enum"] = [garment]
            for value in node.values():
                narrow(value)
        elif isinstance(node, list):
            for value in node:
                narrow(value)

    narrow(schema)
    schema.setdefault("required", [])
    if "garment" not in schema["required"]:
        schema["required"].append("garment")
    return schema


class LLMPlanner:
    name = "llm"

    def __init__(
        self,
        url: str | None = None,
        model: str | None = None,
        constrain: Constrain = "none",
        server: str = "auto",
        strict: bool = False,
        max_repairs: int = 2,
        reasoning: bool = False,
        timeout_s: float = 60.0,
        retries: int = 2,
        budget_s: float = 300.0,
        backoff_s: float = 0.5,
        temperature: float = 0.0,
        examples: int | None = None,
        seed: int | None = None,
        sleep: Callable[[float], None] = time.sleep,
    ):
        if constrain not in ("none", "grammar", "json"):
            raise ValueError(f"constrain must be none, grammar or json, not {constrain!r}")
        if server not in SERVERS:
            raise ValueError(f"server must be one of {', '.join(SERVERS)}, not {server!r}")
        if max_repairs < 0 or retries < 0 or timeout_s <= 0 or not budget_s > 0:
            raise ValueError("max_repairs and retries must be >= 0, timeout_s and budget_s > 0")
        self.url = url or os.environ.get("CLASP_LLM_URL") or DEFAULT_URL
        self.model = model or os.environ.get("CLASP_LLM_MODEL")
        self.constrain: Constrain = constrain
        self.server = server  # auto | llamacpp | vllm | ollama | openai
        self.strict = strict  # a constraint the server cannot take is an error, not a warning
        self._server_info: ServerInfo | None = None
        self.max_repairs = max_repairs
        self.reasoning = reasoning
        self.timeout_s = timeout_s
        self.retries = retries
        self.budget_s = budget_s  # wall time of one plan() call, every request, retry and repair included
        self._deadline = float("inf")
        self.backoff_s = backoff_s
        self.temperature = temperature
        self.examples = examples
        self.seed = seed
        self._sleep = sleep
        self._api_key = api_key_from_env()  # private: never in repr, records or messages
        secrets.register(self._api_key)  # and scrubbed from whatever else echoes it (clasp_cli/secrets.py)
        self._client = None

    def __repr__(self) -> str:
        return (
            f"LLMPlanner(url={self.url!r}, model={self.model!r}, constrain={self.constrain!r}, "
            f"server={self.server!r})"
        )

    # --- transport ---------------------------------------------------------------------------------
    def _openai(self):
        if self._client is None:
            from openai import OpenAI

            # Retries are ours (recorded per try), so the client's own are off. Without a key a local
            # server needs no Authorization header at all: the placeholder is never sent (see _complete).
            self._client = OpenAI(
                api_key=self._api_key or "unused", base_url=self.url, max_retries=0, timeout=self.timeout_s
            )
        return self._client

    def server_info(self) -> ServerInfo:
        """Which server this is (asked once, only when a constraint needs to know)."""
        if self._server_info is None:
            headers = {"Authorization": f"Bearer {self._api_key}"} if self._api_key else {}
            timeout = min(PROBE_TIMEOUT_S, self.timeout_s)
            plain = http_getter(headers, timeout)

            def get(url: str):
                try:  # bounded in wall time like every request (a trickling server cannot hold it)
                    return _within(timeout, lambda: plain(url))
                except TimeoutError:
                    return None, None

            if self.server == "auto":
                self._server_info = detect_server(self.url, get)
            elif self.server == "vllm":
                self._server_info = vllm_version(self.url, get)
            else:
                self._server_info = ServerInfo(self.server)  # type: ignore[arg-type]
        return self._server_info

    def _constraint(self, ctx: PromptContext, record: PlanRecord) -> Constraint:
        if self.constrain == "none":
            return Constraint("none", "none")
        info = self.server_info()
        constraint = build_constraint(
            info,
            self.constrain,
            lambda: plan_gbnf(ctx.garment, ctx.descriptors, tuple(ctx.library.names()), _receptacles(ctx)),
            lambda: plan_json_schema(ctx.garment, ctx.descriptors, ctx.library),
        )
        record.settings["server"] = info.to_dict()
        record.settings["constraint"] = constraint.to_dict()
        if constraint.warning:
            if self.strict:
                raise PlanningError(
                    f"{constraint.warning.split(';')[0]} (the server is {info.kind}, {info.detected_by})",
                    "drop --strict to plan unconstrained, pick another --constrain, or set --server",
                )
            record.warnings.append(constraint.warning)
        return constraint

    def _scrub(self, text: str) -> str:
        return text.replace(self._api_key, "***") if self._api_key else text

    def _complete(self, messages: list[dict], attempt: Attempt, constraint: Constraint | None) -> str:
        import openai

        kwargs: dict[str, Any] = {
            "model": self.model,
            "messages": messages,
            "temperature": self.temperature,
            "timeout": self.timeout_s,
        }
        if self.seed is not None:
            kwargs["seed"] = self.seed
        if not self._api_key:
            kwargs["extra_headers"] = {"Authorization": openai.Omit()}
        if constraint is not None and constraint.fields:
            kwargs["extra_body"] = constraint.fields
        if constraint is not None and constraint.response_format:
            kwargs["response_format"] = constraint.response_format
        last_error = "no attempt made"
        for index in range(self.retries + 1):
            started = time.perf_counter()
            left = self._deadline - started
            if left <= 0:
                raise PlanningError(
                    f"the LLM planner's time budget of {self.budget_s:g} s is spent ({last_error})",
                    "raise --llm-budget, or lower --max-repairs / --retries",
                )
            wait = min(self.timeout_s, left)
            try:
                response = _within(wait, lambda: self._openai().chat.completions.create(**kwargs))
            except (openai.APITimeoutError, TimeoutError):
                last_error = f"timed out after {wait:g} s"
                attempt.http.append({"status": None, "error": last_error, "latency_s": _since(started)})
            except openai.APIConnectionError as exc:
                last_error = f"cannot connect ({self._scrub(str(exc))})"
                attempt.http.append({"status": None, "error": last_error, "latency_s": _since(started)})
            except openai.APIStatusError as exc:
                status = exc.status_code
                last_error = f"HTTP {status}: {self._scrub(_status_message(exc))}"
                entry = {"status": status, "error": last_error, "latency_s": _since(started)}
                attempt.http.append(entry)
                if status not in _RETRY_STATUS and status < 500:
                    raise PlanningError(
                        f"the LLM server at {self.url} refused the request: {last_error}",
                        _status_hint(status, self.model),
                    ) from None
                asked = retry_after_s(getattr(getattr(exc, "response", None), "headers", None))
                if asked is not None and index < self.retries:
                    entry["retry_after_s"] = asked
                    left = self._deadline - time.perf_counter()
                    if asked > left:
                        raise PlanningError(
                            f"the LLM server at {self.url} asks to retry after {asked:g} s ({last_error}); "
                            f"{max(left, 0):.0f} s of the planning budget are left",
                            "raise --llm-budget, or try again later",
                        ) from None
                    self._sleep(max(asked, self.backoff_s * (2**index)))
                    continue
            except ValueError as exc:  # the body is not JSON (a truncated or non-JSON reply)
                last_error = f"the reply is not JSON ({self._scrub(str(exc))[:200]})"
                attempt.http.append({"status": 200, "error": last_error, "latency_s": _since(started)})
            else:
                content = _content(response)
                if content is not None:
                    attempt.http.append({"status": 200, "error": None, "latency_s": _since(started)})
                    return content
                last_error = "the reply is not an OpenAI chat completion (no choices[0].message.content)"
                attempt.http.append({"status": 200, "error": last_error, "latency_s": _since(started)})
            if index < self.retries:
                self._sleep(self.backoff_s * (2**index))  # exponential backoff
        raise PlanningError(
            f"the LLM server at {self.url} did not answer after {self.retries + 1} tries: {last_error}",
            "is the server running? set --llm-url / CLASP_LLM_URL, --timeout, --retries",
        )

    # --- planning ----------------------------------------------------------------------------------
    def plan(
        self,
        instruction: str,
        garment: str | None = None,
        keypoints: KeypointSet | None = None,
        task_library: TaskLibrary | None = None,
        scene: SceneSpec | None = None,
        progress: str | None = None,
    ) -> PlanResult:
        started = time.perf_counter()
        self._deadline = started + self.budget_s
        record = PlanRecord(planner=self.name, instruction=instruction)
        record.settings = {
            "url": self.url,
            "model": self.model,
            "constrain": self.constrain,
            "server_requested": self.server,
            "strict": self.strict,
            "max_repairs": self.max_repairs,
            "reasoning": self.reasoning,
            "timeout_s": self.timeout_s,
            "retries": self.retries,
            "budget_s": self.budget_s,
            "authenticated": bool(self._api_key),
        }
        try:
            result = self._plan(
                instruction, garment, keypoints, task_library or default_tasks(), scene, record, progress
            )
        except PlanningError as exc:
            record.ok, record.error = False, exc.message
            record.latency_s = _since(started)
            exc.record = record
            raise
        record.ok = True
        record.latency_s = _since(started)
        return result

    def replan(self, request: ReplanRequest) -> PlanResult:
        """The rest of the task: the prompt also gets the cycles done, their measures and the keypoints
        observed now."""
        return self.plan(
            request.instruction,
            request.garment,
            request.observation.keypoints,
            None,
            request.scene,
            progress=request.progress_text(),
        )

    def _plan(
        self, instruction, garment, keypoints, library, scene, record: PlanRecord, progress=None
    ) -> PlanResult:
        if not self.model:
            raise PlanningError("no model given", "pass --model or set CLASP_LLM_MODEL")
        if keypoints is not None and garment is not None and keypoints.garment != garment:
            raise PlanningError(f"--garment is {garment} but the keypoints are of a {keypoints.garment}")
        intent = parse_instruction(instruction, garment or (keypoints.garment if keypoints else None))
        record.intent = intent.to_dict()
        garment = intent.garment
        if garment is None:
            raise PlanningError(
                f"which garment? {instruction!r} names none", "name it, or pass --garment / --keypoints"
            )
        if keypoints is not None and keypoints.garment != garment:
            raise PlanningError(
                f"the instruction speaks of a {garment} but the keypoints are of a {keypoints.garment}"
            )
        record.garment = garment
        task = resolve_task(instruction, garment, library)
        record.task_id = task.id if task else None
        record.family = intent.family or (task.family if task else None)
        scene = scene or (task.scene if task else None)
        primitives = default_primitives()
        form = "json" if self.constrain == "json" else "text"
        descriptors = tuple(keypoints.visible_names()) if keypoints else DESCRIPTORS[garment]
        if not descriptors:
            raise PlanningError("no keypoint is visible: there is nothing to grasp")
        examples = choose_examples(library.seen(), intent.family, garment, self.examples)
        ctx = PromptContext(
            garment, descriptors, scene.receptacles() if scene else (), primitives, examples, form, progress
        )
        constraint = self._constraint(ctx, record)
        messages = build_messages(instruction, ctx)
        record.messages = messages
        record.retrieved = [{"task": t.task.id} for t in examples]
        check = CheckContext(library=primitives, scene=scene, keypoints=keypoints)

        if self.reasoning:
            messages[-1] = {**messages[-1], "content": messages[-1]["content"] + "\n\n" + REASONING_REQUEST}
            attempt = Attempt(kind="reasoning")
            record.attempts.append(attempt)
            t0 = time.perf_counter()
            thought = self._complete(messages, attempt, None)
            attempt.reply, attempt.latency_s = thought, _since(t0)
            record.reasoning = thought
            messages += [
                {"role": "assistant", "content": thought},
                {"role": "user", "content": plan_after_reasoning(form)},
            ]

        diagnostics: list[Diagnostic] = []
        for turn in range(self.max_repairs + 1):
            attempt = Attempt(kind="plan" if turn == 0 else "repair")
            record.attempts.append(attempt)
            t0 = time.perf_counter()
            reply = self._complete(messages, attempt, constraint)
            attempt.reply, attempt.latency_s = reply, _since(t0)
            messages.append({"role": "assistant", "content": reply})
            if reply.strip().upper().startswith(CANNOT):
                raise PlanningError(f"the model declined: {reply.strip()}", "rephrase the instruction")
            plan, diagnostics = self._read(reply, garment, form, check, primitives)
            attempt.diagnostics = [d.to_dict() for d in diagnostics]
            if plan is not None and not has_errors(diagnostics):
                plan = plan.model_copy(update={"instruction": instruction})
                return PlanResult(plan, record, diagnostics)
            if turn < self.max_repairs:
                messages.append(repair_message(diagnostics, form))
        raise PlanningError(
            f"the model's plan is still invalid after {self.max_repairs} repair(s)",
            "nothing was executed; see the diagnostics (or try --constrain grammar, another --model)",
            [d for d in diagnostics if d.is_error],
        )

    def _read(self, reply: str, garment: str, form: str, check: CheckContext, primitives: PrimitiveLibrary):
        if len(reply) > MAX_REPLY_CHARS:  # never parse a flood: a plan is a few hundred characters
            return None, [
                Diagnostic(
                    "error",
                    "reply-too-long",
                    f"the reply is {len(reply)} characters; a plan is at most {MAX_REPLY_CHARS}",
                    file="<reply>",
                    hint="answer with the plan only",
                )
            ]
        try:
            plan, source = parse_reply(reply, garment, primitives, form)
        except DslError as exc:
            return None, exc.diagnostics
        if plan.garment != garment:
            return plan, [
                source.diagnostic(
                    "error",
                    "garment-mismatch",
                    f"the plan is for a {plan.garment}, the garment is a {garment}",
                    hint=f"write `garment {garment}`",
                )
            ]
        ctx = CheckContext(library=check.library, scene=check.scene, keypoints=check.keypoints, source=source)
        return plan, check_plan(plan, ctx)


def retry_after_s(headers: Any) -> float | None:
    """Seconds a Retry-After header asks for (delta-seconds or an HTTP date), None when absent or bad."""
    if headers is None:
        return None
    value = headers.get("retry-after")
    if not value:
        return None
    value = str(value).strip()
    try:
        seconds = float(value)
    except ValueError:
        from email.utils import parsedate_to_datetime

        try:
            when = parsedate_to_datetime(value)
        except (TypeError, ValueError):
            return None
        if when is None:
            return None
        import datetime as dt

        now = dt.datetime.now(when.tzinfo or dt.UTC)
        seconds = (when - now).total_seconds()
    if seconds != seconds:  # NaN
        return None
    return max(0.0, min(seconds, 86400.0))


def _receptacles(ctx: PromptContext) -> tuple[str, ...]:
    return ctx.receptacles or RECEPTACLES


def _content(response: Any) -> str | None:
    """choices[0].message.content of a chat completion ('' for an empty or null content), or None when
    the reply does not have that shape (a server answered `"choices": "x"`)."""
    choices = getattr(response, "choices", None)
    if choices is None or choices == []:
        return ""
    if not isinstance(choices, list):
        return None
    message = getattr(choices[0], "message", None)
    content = getattr(message, "content", None) if message is not None else None
    if content is None:
        return "" if message is not None else None
    return content if isinstance(content, str) else None


def _within(seconds: float, call: Callable[[], Any]) -> Any:
    """call() if it returns within `seconds` of wall time, else TimeoutError.

    The HTTP client's timeout bounds each read, not the request: a server trickling one byte a second held
    a 3 s timeout for 60 s. The call runs in a daemon thread, abandoned (never joined) when late, so a
    stalled server can delay neither the answer nor the process's exit.
    """
    import threading

    box: dict[str, Any] = {}

    def run() -> None:
        try:
            box["value"] = call()
        except BaseException as exc:  # noqa: BLE001 - re-raised in the caller's thread
            box["error"] = exc

    worker = threading.Thread(target=run, name="clasp-llm-request", daemon=True)
    worker.start()
    worker.join(seconds)
    if worker.is_alive():
        raise TimeoutError(f"no complete answer within {seconds:g} s")
    if "error" in box:
        raise box["error"]
    return box["value"]


def _since(started: float) -> float:
    return round(time.perf_counter() - started, 4)


def _status_message(exc) -> str:
    body = getattr(exc, "body", None)
    if isinstance(body, dict):
        error = body.get("error", body)
        if isinstance(error, dict) and error.get("message"):
            return str(error["message"])[:300]
        if isinstance(error, str):
            return error[:300]
    return str(getattr(exc, "message", exc))[:300]


def _status_hint(status: int, model: str | None) -> str:
    if status in (401, 403):
        return "authentication failed: set CLASP_LLM_API_KEY (or OPENAI_API_KEY)"
    if status == 404:
        return f"is the model {model!r} available on the server, and the URL's path right (…/v1)?"
    if status == 400:
        return "the server rejected the request; without --constrain it may accept it"
    return "see the server's log"
