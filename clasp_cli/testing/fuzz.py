"""A fuzz harness over every surface that reads untrusted text: plan text, YAML plans, task files,
keypoints JSON and LLM replies.

Each surface has valid seeds (the shipped examples and tasks) and a check that runs the same code the
commands run on that input. `mutate` damages a seed the way hand edits, truncated downloads and hostile
servers do (deleting, duplicating and swapping spans, inserting structure characters, extreme numbers,
control and line-separator characters, YAML tags and aliases). `classify` runs one input and says what
happened: accepted, rejected with located errors, rejected with an error that names no place (a defect),
or an exception that escaped (a defect); with the seconds it took.

Used by tests/test_fuzz.py (a short run in every test run) and benchmarks/fuzz.py (the long run whose
counts are in docs/reliability.md).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

# What a fuzzed input may be made of, besides its seed's own text
TOKENS = (
    '"', "'", "(", ")", "[", "]", "{", "}", ",", ":", "-", "#", "\n", "  ", "\t", "\r", "\x00", "\x0c",
    "\u2028", "\u00e9", "\u202e", "\x1b[31m", "\x1b]0;x\x07", "nan", "inf", "-inf", "1e400", "-0", "1" * 400,
    "0.5", "between(", "grasp(", "release()", "garment ", "steps:", "- ", "!!python/object:os.system",
    "!!int x", "!!timestamp x", "!!bool maybe", "&a ", "*a", "<<: *a", "---", "...", "null", "~", "true",
    "top left", "center", "towel", "tshirt", "keypoints", "visible", "image_size", "```", "```clasp\n",
    '"": ', "\u2028", "\x85", "- ''\n",
)  # fmt: skip


@dataclass(frozen=True)
class Outcome:
    kind: str  # "ok", "located", "unlocated" or "crash"
    seconds: float
    detail: str = ""

    @property
    def defect(self) -> bool:
        return self.kind in ("unlocated", "crash")


# Diagnostics about a whole file: their place is the file itself
FILE_LEVEL = {"too-large", "binary", "encoding", "empty-reply", "io", "not-a-plan", "reply-too-long"}


def _located(diagnostics) -> tuple[bool, str]:
    for d in diagnostics:
        if d.is_error and d.span is None and not d.path and d.code not in FILE_LEVEL:
            return False, f"{d.code}: {d.message}"
    return True, ""


def _dsl_outcome(run: Callable[[], list]) -> tuple[str, str]:
    from clasp_cli.dsl.diagnostics import DslError

    try:
        diagnostics = run()
    except DslError as exc:
        diagnostics = exc.diagnostics
        if not any(d.is_error for d in diagnostics):
            return "unlocated", "DslError without an error diagnostic"
    if not any(d.is_error for d in diagnostics):
        return "ok", ""
    located, why = _located(diagnostics)
    return ("located", "") if located else ("unlocated", why)


def check_plan_text(text: str, name: str = "fuzz.clasp") -> tuple[str, str]:
    from clasp_cli.dsl.checker import CheckContext, check_plan
    from clasp_cli.dsl.diagnostics import Source
    from clasp_cli.dsl.files import parse_plan_source

    def run():
        source = Source(text, name)
        plan = parse_plan_source(source)
        return check_plan(plan, CheckContext(source=source))

    return _dsl_outcome(run)


def check_plan_yaml(text: str) -> tuple[str, str]:
    return check_plan_text(text, "fuzz.yaml")


def check_task_file(text: str) -> tuple[str, str]:
    from pathlib import Path

    from clasp_cli.dsl.files import check_task, task_from_doc
    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.dsl.yaml_source import parse_yaml

    def run():
        doc = parse_yaml(text, "task.yaml")  # checked as any task file, its name aside
        return check_task(task_from_doc(doc, Path("task"), default_primitives()))

    return _dsl_outcome(run)


def check_keypoints_json(text: str) -> tuple[str, str]:
    from pydantic import ValidationError

    from clasp_cli.dsl.keypoints import KeypointSet

    try:
        KeypointSet.model_validate_json(text)
    except ValidationError as exc:
        for err in exc.errors():  # located: a field path, or the JSON position for a syntax error
            file_level = err["type"] in ("json_invalid", "string_unicode", "model_type")  # the whole file
            if not err["loc"] and not file_level:
                return "unlocated", err["msg"]
        return "located", ""
    return "ok", ""


def check_llm_reply(text: str) -> tuple[str, str]:
    from clasp_cli.dsl.checker import CheckContext, check_plan
    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.planning.llm.planner import MAX_REPLY_CHARS
    from clasp_cli.planning.llm.reply import parse_reply

    if len(text) > MAX_REPLY_CHARS:
        return "located", ""  # refused unparsed by the planner (its own test covers it)

    def run():
        plan, source = parse_reply(text, "towel", default_primitives(), "text")
        return check_plan(plan, CheckContext(source=source))

    return _dsl_outcome(run)


@lru_cache(maxsize=1)
def seeds() -> dict[str, list[str]]:
    """Valid inputs per surface, from the shipped tasks and examples."""
    from clasp_cli.dsl.plan_text import plan_to_text
    from clasp_cli.dsl.plan_yaml import plan_to_yaml
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.garments.ontology import DESCRIPTORS

    tasks = list(default_tasks())
    texts = [plan_to_text(t.example) for t in tasks]
    keypoints = [
        json.dumps(
            {
                "garment": garment,
                "image_size": [224, 224],
                "keypoints": {
                    n: {"u": 20.0 + 9 * i, "v": 30.5 + 7 * i, "visible": i % 3 > 0}
                    for i, n in enumerate(names)
                },
            }  # fmt: skip
        )
        for garment, names in DESCRIPTORS.items()
    ]
    return {
        "plan text": texts,
        "plan yaml": [plan_to_yaml(t.example) for t in tasks],
        "task file": [t.source.text for t in tasks],
        "keypoints json": keypoints,
        "llm reply": [f"Sure, here is the plan:\n```clasp\n{t}```\nDone." for t in texts if "towel" in t]
        + [t for t in texts if "garment towel" in t],
    }


SURFACES: dict[str, Callable[[str], tuple[str, str]]] = {
    "plan text": check_plan_text,
    "plan yaml": check_plan_yaml,
    "task file": check_task_file,
    "keypoints json": check_keypoints_json,
    "llm reply": check_llm_reply,
}


def mutate(text: str, rng: np.random.Generator, rounds: int | None = None) -> str:
    """`text` damaged by 1-4 random edits."""
    out = text
    for _ in range(int(rng.integers(1, 5)) if rounds is None else rounds):
        op = int(rng.integers(7))
        n = len(out)
        i = int(rng.integers(n + 1))
        j = min(n, i + int(rng.integers(1, 40)))
        if op == 0 and n:  # delete a span
            out = out[:i] + out[j:]
        elif op == 1:  # duplicate a span
            out = out[:j] + out[i:j] + out[j:]
        elif op == 2:  # insert a token
            out = out[:i] + TOKENS[int(rng.integers(len(TOKENS)))] + out[i:]
        elif op == 3:  # swap two lines
            lines = out.split("\n")
            if len(lines) > 1:
                a, b = (int(x) for x in rng.integers(len(lines), size=2))
                lines[a], lines[b] = lines[b], lines[a]
            out = "\n".join(lines)
        elif op == 4:  # truncate
            out = out[:i]
        elif op == 5:  # replace a number with an extreme one
            digits = [k for k, ch in enumerate(out) if ch.isdigit()]
            if digits:
                k = digits[int(rng.integers(len(digits)))]
                out = out[:k] + ("1e400", "nan", "-1", "0", "1" * 300)[int(rng.integers(5))] + out[k + 1 :]
        else:  # a random character, anywhere in the basic multilingual plane
            out = out[:i] + chr(int(rng.integers(1, 0xFFFF))) + out[i:]
    return out


def classify(check: Callable[[str], tuple[str, str]], text: str) -> Outcome:
    started = time.perf_counter()
    try:
        kind, detail = check(text)
    except Exception as exc:  # noqa: BLE001 - an escaped exception is exactly what the harness looks for
        kind, detail = "crash", f"{type(exc).__name__}: {exc}"[:300]
    return Outcome(kind, time.perf_counter() - started, detail)


def fuzz_surface(name: str, count: int, seed: int = 0, on_input: Callable[[], None] | None = None):
    """`count` mutated inputs of one surface; yields (input, Outcome)."""
    rng = np.random.default_rng([seed, list(SURFACES).index(name)])
    pool = seeds()[name]
    check = SURFACES[name]
    for _ in range(count):
        text = mutate(pool[int(rng.integers(len(pool)))], rng)
        yield text, classify(check, text)
        if on_input is not None:
            on_input()
