"""The YAML form of plans, read (with located diagnostics) and written.

    garment: towel
    instruction: fold the towel in half from left to right
    steps:
      - grasp: [top left, bottom left]
      - moveto: [top right, bottom right]
      - release: []

Every step is a one-key mapping from the primitive to its argument list. YAML strings are untyped, so
each argument is read by the type the primitive's spec declares: for a `target`, a receptacle name
(hanger, box) is a receptacle and anything else a descriptor; for an `arm`, left/right.
"""

from __future__ import annotations

import math
from typing import Any

import yaml

from clasp_cli.dsl.diagnostics import Diagnostic, DslError
from clasp_cli.dsl.models import (
    ARMS,
    AcrossArg,
    Argument,
    ArmArg,
    BetweenArg,
    KeypointArg,
    NumberArg,
    Plan,
    ReceptacleArg,
    Step,
)
from clasp_cli.dsl.primitive_spec import PrimitiveLibrary, default_primitives
from clasp_cli.dsl.scene import RECEPTACLES
from clasp_cli.dsl.yaml_source import KeyPath, YamlDocument, format_path, parse_yaml
from clasp_cli.garments.ontology import CATEGORIES

PLAN_KEYS = ("garment", "instruction", "steps")


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _is_finite(value: Any) -> bool:
    """A number a float can hold that is neither infinite nor NaN (YAML reads .inf, .nan, 1e999)."""
    try:
        return math.isfinite(float(value))
    except OverflowError:  # an integer too large for a float
        return False


def _arg_from_yaml(
    value: Any, arg_type: str | None, doc: YamlDocument, path: KeyPath, problems: list[Diagnostic]
) -> Argument | None:
    span = doc.span(path)
    arg: Argument
    if isinstance(value, dict):
        if set(value) == {"between"} and isinstance(value["between"], list) and len(value["between"]) == 3:
            start, end, fraction = value["between"]
            if not (isinstance(start, str) and isinstance(end, str) and _is_number(fraction)):
                problems.append(
                    doc.diagnostic(
                        "between-args",
                        "between takes two descriptors and a fraction",
                        path,
                        hint="write {between: [bottom left, top left, 0.33]}",
                    )
                )
                return None
            if not _is_finite(fraction) or not 0.0 <= float(fraction) <= 1.0:
                problems.append(
                    doc.diagnostic(
                        "between-fraction",
                        f"between fraction {fraction} is outside [0, 1]",
                        path + ("between", 2),
                        hint="the fraction is how far from the first keypoint to the second",
                    )
                )
                return None
            arg = BetweenArg(start=start, end=end, fraction=float(fraction))
        elif set(value) == {"across"}:
            names = value["across"]
            if not (
                isinstance(names, list) and len(names) == 3 and all(isinstance(n, str) and n for n in names)
            ):
                problems.append(
                    doc.diagnostic(
                        "across-args",
                        "across takes three descriptors: the point, then two points on the fold line",
                        path,
                        hint="write {across: [top left, top right, bottom left]}",
                    )
                )
                return None
            arg = AcrossArg(point=names[0], start=names[1], end=names[2])
        else:
            problems.append(
                doc.diagnostic(
                    "bad-argument",
                    f"cannot read argument {_short(value)}",
                    path,
                    hint="arguments are descriptors, numbers, arms, receptacles, "
                    "{between: [a, b, fraction]} or {across: [point, a, b]}",
                )
            )
            return None
    elif _is_number(value) and not _is_finite(value):
        problems.append(
            doc.diagnostic(
                "not-finite",
                f"argument {_short(value)} is not a finite number",
                path,
                hint="write an ordinary number, e.g. 90",
            )
        )
        return None
    elif _is_number(value):
        arg = NumberArg(value=float(value))
    elif isinstance(value, str) and value.strip():
        name = value.strip()
        if arg_type == "arm" and name in ARMS:
            arg = ArmArg(name=name)
        elif arg_type == "target" and name in RECEPTACLES:
            arg = ReceptacleArg(name=name)
        else:
            arg = KeypointArg(name=name)
    else:
        problems.append(
            doc.diagnostic(
                "bad-argument",
                f"cannot read argument {_short(value)}",
                path,
                hint="write a descriptor such as top left, or a number",
            )
        )
        return None
    arg._span = span
    return arg


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def steps_from_yaml(
    items: Any, doc: YamlDocument, path: KeyPath, library: PrimitiveLibrary, problems: list[Diagnostic]
) -> list[Step]:
    """Read a YAML list of one-key step mappings. Problems are appended to `problems`."""
    if items is None:
        return []
    if not isinstance(items, list):
        problems.append(
            doc.diagnostic(
                "schema",
                "steps must be a list",
                path,
                hint="write each step on its own line as `- grasp: [top left]`",
            )
        )
        return []
    steps: list[Step] = []
    for index, item in enumerate(items):
        here = path + (index,)
        if isinstance(item, str):  # `- release` is shorthand for `- release: []`
            item = {item: []}
        if not (isinstance(item, dict) and len(item) == 1 and isinstance(next(iter(item)), str)):
            problems.append(
                doc.diagnostic(
                    "schema",
                    "a step must be a one-key mapping from the primitive to its arguments",
                    here,
                    hint="write `- grasp: [top left]`",
                )
            )
            continue
        ((primitive, raw),) = item.items()
        if not primitive.strip():  # an empty key `"": [...]` made Step() raise from inside
            problems.append(
                doc.diagnostic(
                    "schema", "a step names no primitive", here, hint="write `- grasp: [top left]`"
                )
            )
            continue
        raw = [] if raw is None else raw if isinstance(raw, list) else [raw]
        arg_type = library[primitive].arguments.type if primitive in library else None
        args = [_arg_from_yaml(v, arg_type, doc, here + (primitive, i), problems) for i, v in enumerate(raw)]
        step = Step(primitive=primitive, args=[a for a in args if a is not None])
        step._span = doc.span(here)
        step._path = format_path(here)
        steps.append(step)
    return steps


def plan_from_yaml_doc(
    doc: YamlDocument, library: PrimitiveLibrary | None = None, garment: str | None = None
) -> Plan:
    library = library or default_primitives()
    data = doc.data
    if not isinstance(data, dict):
        raise DslError(
            [
                doc.diagnostic(
                    "schema",
                    "a plan file is a mapping with garment and steps",
                    (),
                    hint="start with `garment: towel` and a `steps:` list",
                )
            ]
        )
    problems: list[Diagnostic] = []
    for key in data:
        if key not in PLAN_KEYS:
            problems.append(
                doc.diagnostic(
                    "schema",
                    f"unknown key {key!r}",
                    (key,),
                    hint=f"a plan has the keys {', '.join(PLAN_KEYS)}",
                )
            )
    garment_name = data.get("garment", garment)
    if not isinstance(garment_name, str):
        problems.append(
            doc.diagnostic(
                "missing-garment",
                "the plan has no garment",
                ("garment",),
                hint=f"add `garment: towel` (or {', '.join(CATEGORIES[1:])})",
            )
        )
        garment_name = ""  # never read: the problem above refuses the plan
    instruction = data.get("instruction")
    if instruction is not None and not isinstance(instruction, str):
        problems.append(doc.diagnostic("schema", "instruction must be text", ("instruction",)))
        instruction = None
    steps = steps_from_yaml(data.get("steps"), doc, ("steps",), library, problems)
    if problems:
        raise DslError(problems)
    from clasp_cli.garments.ontology import DESCRIPTORS, canonical_garment, closest_garment

    if canonical_garment(garment_name) is None:
        guess = closest_garment(garment_name)
        raise DslError(
            [
                doc.diagnostic(
                    "unknown-garment",
                    f"unknown garment {garment_name!r}",
                    ("garment",),
                    hint=f'did you mean "{guess}"?' if guess else f"use one of: {', '.join(DESCRIPTORS)}",
                )
            ]
        )
    return Plan(garment=garment_name, instruction=instruction, steps=steps)


def parse_plan_yaml(text: str, name: str = "<input>", library: PrimitiveLibrary | None = None) -> Plan:
    return plan_from_yaml_doc(parse_yaml(text, name), library)


def arg_to_yaml(arg) -> Any:
    if isinstance(arg, BetweenArg):
        return {"between": [arg.start, arg.end, arg.fraction]}
    if isinstance(arg, AcrossArg):
        return {"across": [arg.point, arg.start, arg.end]}
    if isinstance(arg, NumberArg):
        return int(arg.value) if arg.value.is_integer() and abs(arg.value) < 1e15 else arg.value
    return arg.name


def steps_to_yaml_data(steps: list[Step]) -> list[dict]:
    return [{step.primitive: [arg_to_yaml(a) for a in step.args]} for step in steps]


def _flow(value: Any) -> str:
    return yaml.safe_dump(value, default_flow_style=True, width=10**9, sort_keys=False).strip()


def steps_to_yaml_lines(steps: list[Step], indent: str = "  ") -> list[str]:
    """One line per step in flow style, as people write them: `- grasp: [top left, bottom left]`."""
    return [f"{indent}- {_flow(item)[1:-1]}" for item in steps_to_yaml_data(steps)]


def plan_to_yaml(plan: Plan) -> str:
    lines = [f"garment: {plan.garment}"]
    if plan.instruction:
        lines.append(_flow({"instruction": plan.instruction})[1:-1])
    lines.append("steps:")
    lines += steps_to_yaml_lines(plan.steps)
    return "\n".join(lines) + "\n"
