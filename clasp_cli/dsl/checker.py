"""Semantic checks of a plan against the primitive specs, the garment, the scene and detected keypoints.

The checker walks the plan once, keeping track of what each arm holds, and reports every problem it finds
(never stopping at the first) as located diagnostics with a hint.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from clasp_cli.dsl.arms import assign_arms
from clasp_cli.dsl.diagnostics import Diagnostic, Severity, Source, Span
from clasp_cli.dsl.models import (
    ARMS,
    AcrossArg,
    ArmArg,
    BetweenArg,
    KeypointArg,
    NumberArg,
    Plan,
    ReceptacleArg,
    Step,
)
from clasp_cli.dsl.primitive_spec import (
    PrimitiveLibrary,
    PrimitiveSpec,
    default_primitives,
    unnamed_contact_label,
)
from clasp_cli.dsl.scene import RECEPTACLES
from clasp_cli.garments.ontology import DESCRIPTORS, closest_descriptor

if TYPE_CHECKING:  # the keypoints and scene models come with the objects checked against (issue 19)
    from clasp_cli.dsl.keypoints import KeypointSet
    from clasp_cli.dsl.scene import SceneSpec

# Which argument kinds each declared argument type accepts.
ACCEPTS: dict[str, tuple[type, ...]] = {
    "keypoint": (KeypointArg, BetweenArg),
    "target": (KeypointArg, BetweenArg, AcrossArg, ReceptacleArg),
    "number": (NumberArg,),
    "arm": (ArmArg,),
}
_KIND_WORDS = {
    KeypointArg: "a descriptor",
    BetweenArg: "between(...)",
    AcrossArg: "across(...)",
    ReceptacleArg: "a receptacle",
    ArmArg: "an arm",
    NumberArg: "a number",
}
_TYPE_WORDS = {
    "keypoint": 'descriptors (e.g. "top left") or between(...)',
    "target": "descriptors, between(...), across(...) or a receptacle (hanger, box)",
    "number": "a number",
    "arm": "an arm (left or right)",
}


# A cloth task takes a few dozen steps (the longest shipped example: 23); a planner reply of 180,000 steps
# was accepted before this limit and took 102 s and 1.26 GB to check.
MAX_PLAN_STEPS = 200


@dataclass
class CheckContext:
    """What the plan is checked against; everything but the library is optional."""

    library: PrimitiveLibrary = field(default_factory=default_primitives)
    scene: SceneSpec | None = None  # receptacles of the task's scene
    keypoints: KeypointSet | None = None  # detected keypoints: contact points must be visible among them
    source: Source | None = None  # to quote offending lines


class _Walker:
    def __init__(self, plan: Plan, ctx: CheckContext):
        self.plan = plan
        self.ctx = ctx
        self.out: list[Diagnostic] = []
        self.held: list[tuple[str, str]] = []  # (arm, contact point text), in grasp order
        self.descriptors = DESCRIPTORS[plan.garment]

    def report(
        self,
        severity: Severity,
        code: str,
        message: str,
        span: Span | None,
        path: str | None,
        hint: str | None = None,
    ) -> None:
        source = self.ctx.source or Source("", "<plan>")
        self.out.append(source.diagnostic(severity, code, message, span, path, hint))

    # --- per-argument checks ---------------------------------------------------------------------
    def check_descriptor(self, name: str, span: Span | None, path: str | None) -> None:
        garment = self.plan.garment
        if name not in self.descriptors:
            if name in RECEPTACLES:
                hint = f"{name} is a receptacle: write it without quotes, moveto({name})"
            else:
                guess = closest_descriptor(garment, name)
                hint = (
                    f'did you mean "{guess}"?'
                    if guess
                    else f"{garment} keypoints: {', '.join(self.descriptors)}"
                )
            self.report(
                "error", "unknown-descriptor", f'"{name}" is not a keypoint of {garment}', span, path, hint
            )
            return
        kps = self.ctx.keypoints
        if kps is not None:
            point = kps.keypoints.get(name)
            if point is None:
                self.report(
                    "error",
                    "not-detected",
                    f'"{name}" was not detected',
                    span,
                    path,
                    "use a detected keypoint: " + ", ".join(kps.visible_names()),
                )
            elif not point.visible:
                self.report(
                    "error",
                    "not-visible",
                    f'"{name}" is detected but not visible (covered)',
                    span,
                    path,
                    "use a visible keypoint: " + ", ".join(kps.visible_names()),
                )

    def check_receptacle(self, name: str, span: Span | None, path: str | None) -> None:
        if name not in RECEPTACLES:
            guess = difflib.get_close_matches(name, RECEPTACLES, n=1)
            hint = (
                f"did you mean {guess[0]}?"
                if guess
                else f'receptacles are {", ".join(RECEPTACLES)}; quote descriptors: "{name}"'
            )
            self.report("error", "unknown-receptacle", f"{name!r} is not a receptacle", span, path, hint)
        elif self.ctx.scene is not None and name not in self.ctx.scene.receptacles():
            have = ", ".join(self.ctx.scene.receptacles()) or "none"
            self.report(
                "error",
                "missing-receptacle",
                f"the task's scene has no {name}",
                span,
                path,
                f"receptacles in this scene: {have}",
            )

    def check_args(self, step: Step, spec: PrimitiveSpec) -> bool:
        """Arity and types; returns False when the step is too broken for state tracking."""
        a = spec.arguments
        n = len(step.args)
        if not a.min <= n <= a.max:
            self.report(
                "error",
                "arity",
                f"{spec.name} takes {spec.arity_text()} argument(s), got {n}",
                step._span,
                step._path,
                f"example: {spec.example}",
            )
            return False
        ok = True
        for index, arg in enumerate(step.args):
            span = arg._span or step._span
            path = f"{step._path}.{spec.name}[{index}]" if step._path else None
            if not isinstance(arg, ACCEPTS[a.type]):
                self.report(
                    "error",
                    "arg-type",
                    f"{spec.name} takes {_TYPE_WORDS[a.type]}, got {_KIND_WORDS[type(arg)]}",
                    span,
                    path,
                    f"example: {spec.example}",
                )
                ok = False
                continue
            if isinstance(arg, KeypointArg):
                self.check_descriptor(arg.name, span, path)
            elif isinstance(arg, BetweenArg):
                self.check_descriptor(arg.start, span, path)
                self.check_descriptor(arg.end, span, path)
                if arg.start == arg.end:
                    self.report(
                        "warning",
                        "between-same",
                        "between a keypoint and itself is that keypoint",
                        span,
                        path,
                    )
            elif isinstance(arg, AcrossArg):
                for name in (arg.point, arg.start, arg.end):
                    self.check_descriptor(name, span, path)
                if arg.start == arg.end:
                    self.report(
                        "error",
                        "across-line",
                        "across needs two different keypoints to make a fold line",
                        span,
                        path,
                        'e.g. across("top left", "top right", "bottom left")',
                    )
                    ok = False
            elif isinstance(arg, ReceptacleArg):
                self.check_receptacle(arg.name, span, path)
            elif isinstance(arg, NumberArg) and a.range is not None:
                low, high = a.range
                if not low <= arg.value <= high:
                    unit = f" {a.unit}" if a.unit else ""
                    self.report(
                        "error",
                        "out-of-range",
                        f"{spec.name} argument {arg.value:g}{unit} is outside [{low:g}, {high:g}]",
                        span,
                        path,
                    )
                    ok = False
        return ok

    # --- state: what is held ---------------------------------------------------------------------
    def check_state(self, step: Step, spec: PrimitiveSpec) -> None:
        held_names = ", ".join(f'"{name}" ({arm} arm)' for arm, name in self.held) or "nothing"
        free = [arm for arm in ARMS if arm not in {h[0] for h in self.held}]
        name = spec.name
        arms_used = spec.arms_used(len(step.args))
        if spec.requires == "free_arms" and arms_used > len(free):
            self.report(
                "error",
                "arm-busy",
                f"{name} needs {arms_used} free arm(s) but {held_names} is already held",
                step._span,
                step._path,
                "release() first",
            )
        elif spec.requires == "held" and not self.held:
            self.report(
                "error",
                "nothing-held",
                f"{name} while nothing is held",
                step._span,
                step._path,
                "grasp(...) a keypoint first",
            )
        elif spec.requires == "two_held" and len(self.held) < 2:
            self.report(
                "error",
                "needs-two",
                f"{name} needs both arms holding, but {held_names} is held",
                step._span,
                step._path,
                'grasp two points first, e.g. grasp("top left", "top right")',
            )
        if spec.arguments.match_held and self.held:
            n, h = len(step.args), len(self.held)
            single_receptacle = n == 1 and isinstance(step.args[0], ReceptacleArg)
            if n != h and not single_receptacle:
                what = "more targets than held points" if n > h else "fewer targets than held points"
                self.report(
                    "error",
                    "target-count",
                    f"{name}: {what} ({n} target(s), {h} held: {held_names})",
                    step._span,
                    step._path,
                    "give one target per held point, in grasp order",
                )
        if spec.effect == "acquire" and arms_used <= len(free):
            self.acquire(step, free, arms_used)
        elif spec.effect == "release":
            self.release(step)

    def acquire(self, step: Step, free: list[str], arms_used: int) -> None:
        if not step.args:  # contact points chosen at run time (e.g. the silhouette's ends)
            for k, arm in enumerate(free[:arms_used], start=1):
                self.held.append((arm, unnamed_contact_label(step.primitive, k)))
            return
        names = [arg.label for arg in step.args]
        xs = None
        kps = self.ctx.keypoints
        if kps is not None:
            xs = [kps.keypoints[n].u if n in kps.keypoints else None for n in names]
        centre = kps.image_size[0] / 2 if kps is not None else 0.0
        for arm, name in zip(assign_arms(names, free, xs, centre), names, strict=True):
            self.held.append((arm, name))

    def release(self, step: Step) -> None:
        arms = [a.name for a in step.args if isinstance(a, ArmArg)]
        if not arms:
            self.held = []
            return
        for arm in arms:
            if arm not in {h[0] for h in self.held}:
                self.report(
                    "error",
                    "arm-not-holding",
                    f"release({arm}): the {arm} arm holds nothing",
                    step._span,
                    step._path,
                    "held: " + (", ".join(f"{a} arm" for a, _ in self.held) or "nothing"),
                )
        self.held = [h for h in self.held if h[0] not in arms]

    def run(self) -> list[Diagnostic]:
        library = self.ctx.library
        if not self.plan.steps:
            self.report("warning", "empty-plan", "the plan has no steps", None, "steps")
        if len(self.plan.steps) > MAX_PLAN_STEPS:
            extra = self.plan.steps[MAX_PLAN_STEPS]
            self.report(
                "error",
                "too-many-steps",
                f"the plan has {len(self.plan.steps)} steps; at most {MAX_PLAN_STEPS} are accepted",
                extra._span,
                extra._path,
                "a cloth task takes a few dozen steps; split the work into several plans",
            )
            return self.out
        for step in self.plan.steps:
            if step.primitive not in library:
                guess = difflib.get_close_matches(step.primitive, library.names(), n=1)
                hint = f"did you mean {guess[0]}?" if guess else "primitives: " + ", ".join(library.names())
                self.report(
                    "error",
                    "unknown-primitive",
                    f"unknown primitive {step.primitive!r}",
                    step._span,
                    step._path,
                    hint,
                )
                continue
            spec = library[step.primitive]
            if self.check_args(step, spec):
                self.check_state(step, spec)
        if self.held:
            last = self.plan.steps[-1] if self.plan.steps else None
            self.report(
                "warning",
                "ends-holding",
                "the plan ends holding " + ", ".join(f'"{n}"' for _, n in self.held),
                last._span if last else None,
                last._path if last else None,
                "end with release()",
            )
        return self.out


def check_plan(plan: Plan, ctx: CheckContext | None = None) -> list[Diagnostic]:
    """All semantic problems of `plan`, errors and warnings, in plan order."""
    ctx = ctx or CheckContext()
    if ctx.keypoints is not None and ctx.keypoints.garment != plan.garment:
        source = ctx.source or Source("", "<plan>")
        return [
            source.diagnostic(
                "error",
                "garment-mismatch",
                f"the plan is for a {plan.garment} but the keypoints are of a {ctx.keypoints.garment}",
                hint="use matching files",
            )
        ]
    return _Walker(plan, ctx).run()
