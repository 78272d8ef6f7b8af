"""A task for an instruction that no task file asks for: the scene and success criterion derived from it.

`clasp run "fold the towel lengthwise"` should run even though no tasks/*.yaml phrases it. The
instruction is read by the embedded planner's rules on the garment's *nominal flat* layout (never on a
detection, and never from the plan that will be executed: a plan must not make its own target), and:

- the scene, initial state and loop settings come from the library's task of the same family and
  garment (a hanger for hanging, a box for placing; a crumpled start for flattening);
- the criterion is the family's: for folds, the fold lines the instruction's geometry makes, in order,
  each named by where it crosses the flat outline (a keypoint, or between two neighbouring ones) and a
  keypoint on the side that moves; for flatten, hang and place, the criterion (and thresholds) of that
  sibling task, or the family's defaults.

The result is an ordinary LoadedTask, written out as YAML too (a task file the user may keep).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clasp_cli.dsl.task_library import TaskLibrary, default_tasks

DERIVED_PATH = "<derived>"
FLAT_VIEW_M = 4.0  # metres a virtual 224 px top view spans, to hand flat positions to the planner
SNAP = 0.03  # a crossing this close to an outline keypoint (fraction of its edge) is that keypoint


class DerivationError(Exception):
    def __init__(self, message: str, hint: str | None = None):
        super().__init__(message)
        self.message, self.hint = message, hint


@dataclass
class DerivedTask:
    loaded: Any  # clasp_cli.dsl.files.LoadedTask
    yaml_text: str
    sibling: str | None  # the task file whose scene, start and thresholds were borrowed

    @property
    def task(self):
        return self.loaded.task


FlatPoints = Callable[[str], dict[str, np.ndarray]]  # garment -> descriptor -> (x, y) of the flat garment


def derive_task(
    instruction: str,
    garment: str | None = None,
    library: TaskLibrary | None = None,
    flat_points: FlatPoints | None = None,
) -> DerivedTask:
    """The task an instruction asks for, when no task file does; DerivationError when it cannot be read.

    `flat_points(garment)`: the keypoints of the garment instance the episode will use, lying flat (the
    simulator's ground truth, metres, y up). Where the fold goes can depend on the instance's shape
    ("lengthwise" on a towel taller than wide); without it the nominal layout decides.
    """
    import yaml

    from clasp_cli.dsl.files import task_from_doc
    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.dsl.yaml_source import parse_yaml
    from clasp_cli.planning.base import PlanningError
    from clasp_cli.planning.embedded.planner import EmbeddedPlanner

    library = library or default_tasks()
    try:
        reading = EmbeddedPlanner().plan(instruction, garment, None, library)
        if flat_points is not None:  # the same reading, on the instance's flat shape
            flat = _flat_keypoints(reading.garment, flat_points(reading.garment))
            reading = EmbeddedPlanner(camera_width_m=FLAT_VIEW_M).plan(
                instruction, reading.garment, flat, library
            )
    except PlanningError as exc:
        raise DerivationError(
            f"no task file asks for {instruction!r}, and its success criterion cannot be derived: "
            + exc.message,
            "rephrase it, or write a task file (`clasp tasks new ID`, docs in README 'Tasks')",
        ) from None
    family, garment = reading.family, reading.garment
    sibling = _sibling(library, family, garment)
    layout, folds = reading.geometry
    if family == "fold":
        if not folds:
            raise DerivationError(f"{instruction!r} reads as a fold, but no fold line came of it")
        success: dict[str, Any] = {
            "criterion": "fold",
            "symmetric": False,
            "folds": [_fold_entry(layout, line, contacts) for line, contacts in folds],
        }
        if sibling is not None:
            success["threshold"] = sibling.task.success.threshold
    else:
        success = (
            sibling.task.success.model_dump(mode="json") if sibling is not None else {"criterion": family}
        )
    from clasp_cli.dsl.plan_yaml import plan_to_yaml

    steps = yaml.safe_load(plan_to_yaml(reading.plan))["steps"]
    document: dict[str, Any] = {
        "id": f"{family}-{garment}-derived",
        "family": family,
        "garment": garment,
        "split": "unseen",
        "description": f"Derived by clasp from the instruction {instruction!r} (no task file asks for it).",
        "instructions": [instruction],
        "initial_state": sibling.task.initial_state
        if sibling
        else ("crumpled" if family == "flatten" else "flat"),
        "success": success,
        "example_plan": steps,
    }
    if sibling is not None:
        document["scene"] = sibling.task.scene.model_dump(mode="json", exclude_none=True)
        if sibling.task.loop is not None:
            document["loop"] = sibling.task.loop.model_dump(mode="json", exclude_none=True)
    elif family in ("hang", "place"):
        document["scene"] = {"hanger": {}} if family == "hang" else {"box": {}}
    text = "# A task derived from an instruction (criterion_source: derived); keep it as tasks/<id>.yaml\n"
    text += yaml.safe_dump(document, sort_keys=False, allow_unicode=True, width=100)
    loaded = task_from_doc(parse_yaml(text, DERIVED_PATH), Path(DERIVED_PATH), default_primitives())
    return DerivedTask(loaded, text, sibling.task.id if sibling else None)


def instance_flat_points(seed: int, variant: int | None = None) -> FlatPoints:
    """The flat keypoints of the garment instance an episode with this seed draws (a derived task is
    unseen: test instances, as run_episode's choose_variant picks them)."""

    def points(garment: str) -> dict[str, np.ndarray]:
        from clasp_cli.episode import choose_variant
        from clasp_cli.garments import make_garment

        drawn = variant if variant is not None else choose_variant(garment, "unseen", seed)
        mesh = make_garment(garment, drawn)
        return {name: mesh.vertices[index][:2] for name, index in mesh.keypoint_vertices.items()}

    return points


def _flat_keypoints(garment: str, points: dict[str, np.ndarray]):
    """Flat positions (metres, y up) as a keypoint detection in a virtual top view (pixels, y down)."""
    from clasp_cli.dsl.keypoints import Keypoint, KeypointSet

    scale = 224 / FLAT_VIEW_M
    keypoints = {
        name: Keypoint(u=112 + float(p[0]) * scale, v=112 - float(p[1]) * scale, visible=True, score=1.0)
        for name, p in points.items()
    }
    return KeypointSet(garment=garment, image_size=(224, 224), keypoints=keypoints)


def _sibling(library: TaskLibrary, family: str, garment: str):
    """The library's task of this family and garment to borrow a scene from: the plainest one (the
    shortest id, seen before unseen)."""
    same = [t for t in library if t.task.family == family and t.task.garment == garment]
    if not same:
        return None
    return min(same, key=lambda t: (t.task.split != "seen", len(t.task.id), t.task.id))


def _fold_entry(layout, line, contacts: list[np.ndarray]) -> dict[str, Any]:
    """One fold line as a task file writes it: two points where it crosses the flat outline, and the
    flat keypoint furthest on the moving side."""
    through = _crossings(layout, line)
    if len(through) < 2:
        raise DerivationError("a fold line misses the garment's outline")
    names = list(layout.points)
    moving = min(names, key=lambda n: line.signed(layout.points[n]))
    if line.signed(layout.points[moving]) >= -1e-6:
        raise DerivationError("no keypoint lies on the side a fold moves")
    return {"through": through, "moving": moving}


def _crossings(layout, line) -> list[Any]:
    """Where the line crosses the outline polygon, the two furthest apart, as point references."""
    outline = layout.outline()
    hits: list[tuple[np.ndarray, Any]] = []
    for a, b in zip(outline, outline[1:] + outline[:1], strict=True):
        pa, pb = layout.points[a], layout.points[b]
        sa, sb = line.signed(pa), line.signed(pb)
        if sa == sb or sa * sb > 0:
            continue
        t = sa / (sa - sb)
        point = pa + t * (pb - pa)
        if t <= SNAP:
            ref: Any = a
        elif t >= 1 - SNAP:
            ref = b
        else:
            ref = {"between": [a, b, round(float(t), 4)]}
        if all(np.linalg.norm(point - q) > 1e-6 * max(1.0, layout.size()) for q, _ in hits):
            hits.append((point, ref))
    if len(hits) < 2:
        return [ref for _, ref in hits]
    best = max(
        ((i, j) for i in range(len(hits)) for j in range(i + 1, len(hits))),
        key=lambda ij: float(np.linalg.norm(hits[ij[0]][0] - hits[ij[1]][0])),
    )
    return [hits[best[0]][1], hits[best[1]][1]]
