"""The LLM prompt, built from data: primitive specs, the garment's visible keypoints, seen examples.

Nothing here is hand-written about particular tasks: the language is described from primitives/*.yaml
(description, arguments, what must be held), the contact points are the detected visible descriptors,
and the few-shot examples are the example plans of *seen* task files only (an unseen task's example
must never reach a planner; PromptError guards it).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Literal

from clasp_cli.dsl.diagnostics import Diagnostic
from clasp_cli.dsl.files import LoadedTask
from clasp_cli.dsl.plan_text import step_text
from clasp_cli.dsl.plan_yaml import steps_to_yaml_data
from clasp_cli.dsl.primitive_spec import PrimitiveLibrary, PrimitiveSpec
from clasp_cli.garments.ontology import DESCRIPTORS

_REQUIRES = {
    "none": "",
    "free_arms": "needs one free arm per point",
    "held": "needs something held",
    "two_held": "needs both arms holding",
}
_EFFECT = {"acquire": "the points become held", "release": "lets go", "keep": ""}
_ARG_WORDS = {
    "keypoint": 'contact points ("descriptor" or between("a", "b", fraction))',
    "target": 'targets ("descriptor", between("a", "b", fraction), across("p", "a", "b") = p mirrored across '
    "the line through a and b, or a receptacle: hanger, box)",
    "number": "a number",
    "arm": "an arm (left or right)",
}


class PromptError(ValueError):
    """An unseen task's example was about to be shown to a planner."""


@dataclass
class PromptContext:
    garment: str
    descriptors: tuple[str, ...]  # the visible ones, when keypoints were detected
    receptacles: tuple[str, ...]  # of the task's scene; empty when unknown
    library: PrimitiveLibrary
    examples: list[LoadedTask]
    form: Literal["text", "json"] = "text"  # json: the YAML plan form as a JSON object (--constrain json)
    progress: str | None = None  # closed loop: what has been done and measured so far (replanning)


def primitive_line(spec: PrimitiveSpec) -> str:
    a = spec.arguments
    arity = "no arguments" if a.max == 0 else f"{spec.arity_text()} {_ARG_WORDS[a.type]}"
    if a.unit:
        arity += f" in {a.unit}"
    if a.match_held:
        arity += ", one per held point in grasp order (a receptacle alone applies to all)"
    rules = "; ".join(r for r in (_REQUIRES[spec.requires], _EFFECT[spec.effect]) if r)
    return (
        f"- {spec.name}: {spec.description} Takes {arity}."
        + (f" Rule: {rules}." if rules else "")
        + (f" Example: {spec.example}")
    )


def plan_reply(garment: str, steps, form: str) -> str:
    """A plan as the model is asked to write it."""
    if form == "json":
        return json.dumps({"garment": garment, "steps": steps_to_yaml_data(steps)})
    return f"garment {garment}\n" + "\n".join(step_text(step) for step in steps)


def system_prompt(ctx: PromptContext) -> str:
    primitives = "\n".join(primitive_line(ctx.library[name]) for name in ctx.library.names())
    return (
        "You plan robot clothes manipulation as a short program in the CLASP plan language.\n"
        "A plan is one line `garment <name>` followed by one primitive call per line. Contact points are "
        "semantic keypoints of the garment named by their descriptor in double quotes; left/right/top/"
        "bottom are as seen from above with the garment's opening toward the top. A fold moves the held "
        "edge onto the mirror image of its points across the fold line.\n\n"
        f"Primitives:\n{primitives}\n\n" + _REPLY_FORM[ctx.form] + "\n"
        "If the instruction cannot be done with these primitives and keypoints, reply `CANNOT: <reason>`."
    )


_REPLY_FORM = {
    "text": "Reply with the plan only, in this text form, no explanation.",
    "json": 'Reply with the plan only, as a JSON object {"garment": ..., "steps": [{"grasp": [...]}, ...]}: '
    'each step maps one primitive to its argument list; between is {"between": ["a", "b", fraction]}, '
    'across is {"across": ["p", "a", "b"]}.',
}


def user_prompt(instruction: str, ctx: PromptContext) -> str:
    lines = [
        f"Garment: {ctx.garment}",
        "Visible keypoints: " + ", ".join(f'"{d}"' for d in ctx.descriptors),
    ]
    if ctx.receptacles:
        lines.append("Receptacles: " + ", ".join(ctx.receptacles))
    lines.append(f"Instruction: {instruction}")
    if ctx.progress:
        lines.append(ctx.progress)
        lines.append("Plan only the remaining steps, from the garment as it lies now.")
    return "\n".join(lines)


def example_messages(ctx: PromptContext) -> list[dict[str, str]]:
    """Few-shot pairs from seen tasks: the user turn as a real request would be, the plan as reply."""
    messages: list[dict[str, str]] = []
    for loaded in ctx.examples:
        task = loaded.task
        if task.split != "seen":
            raise PromptError(f"task {task.id} is unseen: its example must not be shown to a planner")
        example_ctx = PromptContext(
            task.garment, DESCRIPTORS[task.garment], task.scene.receptacles(), ctx.library, []
        )
        messages.append({"role": "user", "content": user_prompt(task.instructions[0], example_ctx)})
        reply = plan_reply(task.garment, loaded.example.steps, ctx.form)
        messages.append({"role": "assistant", "content": reply})
    return messages


def choose_examples(
    seen: list[LoadedTask], family: str | None, garment: str, limit: int | None
) -> list[LoadedTask]:
    """Seen tasks, the most relevant first (same family, then same garment), at most `limit`."""
    ranked = sorted(
        (t for t in seen if t.task.split == "seen"),
        key=lambda t: (t.task.family != family, t.task.garment != garment, t.task.id),
    )
    return ranked if limit is None else ranked[:limit]


def build_messages(instruction: str, ctx: PromptContext) -> list[dict[str, str]]:
    return [
        {"role": "system", "content": system_prompt(ctx)},
        *example_messages(ctx),
        {"role": "user", "content": user_prompt(instruction, ctx)},
    ]


REASONING_REQUEST = (
    "Before writing the plan, think step by step: which keypoints must move where, with one or two arms, "
    "and in which order. Answer with your reasoning only; the plan comes next."
)
_FORM_WORDS = {"text": "in the text form", "json": "as the JSON object"}


def plan_after_reasoning(form: str) -> str:
    return f"Now write the plan only, {_FORM_WORDS[form]}."


def repair_message(diagnostics: list[Diagnostic], form: str = "text") -> dict[str, str]:
    """The follow-up turn after a reply that did not parse or check: its diagnostics, verbatim."""
    problems = "\n".join(d.render() for d in diagnostics if d.is_error)
    return {
        "role": "user",
        "content": f"The plan is invalid:\n{problems}\n"
        f"Reply with the corrected plan only, {_FORM_WORDS[form]}.",
    }
