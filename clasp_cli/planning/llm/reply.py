"""Reading a model's reply into a Plan: tolerant of code fences and prose, strict about the plan itself.

The reply is data, never code: it goes through the plan language's own parser (text form, or the YAML
form when the model was asked for JSON), and the parser's diagnostics are what the model sees in a
repair turn.
"""

from __future__ import annotations

import re

from clasp_cli.dsl.diagnostics import DslError, Source
from clasp_cli.dsl.models import Plan
from clasp_cli.dsl.plan_text import parse_plan_text
from clasp_cli.dsl.plan_yaml import plan_from_yaml_doc
from clasp_cli.dsl.primitive_spec import PrimitiveLibrary
from clasp_cli.dsl.yaml_source import parse_yaml

REPLY_NAME = "<reply>"
_FENCE = re.compile(r"```[ \t]*([A-Za-z0-9_+-]*)[ \t]*\n(.*?)```", re.DOTALL)
# A garment line or anything that starts like a call: a broken call is kept, so the parser reports it.
_PLAN_LINE = re.compile(r"^\s*(?:garment\s+\S+\s*(?:#.*)?|[A-Za-z_][A-Za-z0-9_\-]*\s*\(.*)$")


def extract_plan_text(reply: str) -> str:
    """The plan part of a reply: a fenced block holding plan lines, else the run of plan lines in prose."""
    blocks = [body for _, body in _FENCE.findall(reply)]
    for body in blocks:
        if any(_PLAN_LINE.match(line) for line in body.splitlines()):
            return body.strip() + "\n"
    lines = reply.splitlines()
    start = next((i for i, line in enumerate(lines) if _PLAN_LINE.match(line)), None)
    if start is None:
        return reply.strip() + "\n"  # let the parser say what is wrong with it
    end = start
    while end + 1 < len(lines) and (_PLAN_LINE.match(lines[end + 1]) or not lines[end + 1].strip()):
        end += 1
    return "\n".join(line.strip().rstrip(",") for line in lines[start : end + 1]).strip() + "\n"


def extract_json(reply: str) -> str:
    """The JSON object in a reply (fenced or bare)."""
    for _, body in _FENCE.findall(reply):
        if body.strip().startswith("{"):
            return body.strip()
    start, end = reply.find("{"), reply.rfind("}")
    return reply[start : end + 1] if 0 <= start < end else reply.strip()


def parse_reply(
    reply: str, garment: str, library: PrimitiveLibrary, form: str = "text"
) -> tuple[Plan, Source]:
    """The plan in a reply, and the source it was parsed from (for diagnostics); raises DslError."""
    if not reply or not reply.strip():
        source = Source("", REPLY_NAME)
        raise DslError([source.diagnostic("error", "empty-reply", "the reply is empty")])
    if form == "json":
        text = extract_json(reply)
        source = Source(text, REPLY_NAME)
        doc = parse_yaml(text, REPLY_NAME)
        if not isinstance(doc.data, dict) or "steps" not in doc.data:
            raise DslError(
                [
                    source.diagnostic(
                        "error",
                        "not-a-plan",
                        "the reply is not a JSON plan object",
                        hint='expected {"garment": ..., "steps": [{"grasp": [...]}, ...]}',
                    )
                ]
            )
        return plan_from_yaml_doc(doc, library, garment), source
    text = extract_plan_text(reply)
    source = Source(text, REPLY_NAME)
    return parse_plan_text(text, REPLY_NAME, garment), source
