"""A task's success criterion, as declared in its task file, evaluated on the final cloth state.

The bridge between task files (clasp_cli/dsl/task_spec.py) and the pure metric functions
(clasp_cli/metrics/): it turns fold lines over keypoints of the flat garment into table points, the
scene's hanger and box into metric geometry, and judges with the criterion's Judge (JUDGES, one class
registered per criterion).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, Generic, TypeVar

import numpy as np
from pydantic import BaseModel

from clasp_cli import metrics
from clasp_cli.dsl.task_spec import (
    FlattenCriterion,
    FoldCriterion,
    HangCriterion,
    PlaceCriterion,
    PointRef,
    TaskSpec,
)


def table_point(ref: PointRef, keypoints: dict[str, np.ndarray]) -> tuple[float, float]:
    """(x, y) of a descriptor or a between(...) point of the flat garment."""
    if isinstance(ref, str):
        p = np.asarray(keypoints[ref], dtype=float)
    else:
        a, b, t = ref.between
        p = np.asarray(keypoints[a], dtype=float) * (1 - t) + np.asarray(keypoints[b], dtype=float) * t
    return float(p[0]), float(p[1])


def fold_lines(criterion: FoldCriterion, flat_keypoints: dict[str, np.ndarray]) -> list[metrics.FoldLine]:
    lines = []
    for fold in criterion.folds:
        p = np.array(table_point(fold.through[0], flat_keypoints))
        q = np.array(table_point(fold.through[1], flat_keypoints))
        moving = np.array(table_point(fold.moving, flat_keypoints))
        if fold.shift:
            # Slide the line along its normal toward the moving side (a margin left uncovered).
            d = (q - p) / np.linalg.norm(q - p)
            normal = np.array([-d[1], d[0]])
            normal *= np.sign(np.dot(moving - p, normal)) or 1.0
            p, q = p + normal * fold.shift, q + normal * fold.shift
        lines.append(metrics.FoldLine(p=tuple(p), q=tuple(q), moving_side=tuple(moving)))
    return lines


def _symmetries(flat_nodes: np.ndarray) -> list[np.ndarray]:
    """Left-right (and for square-ish meshes top-bottom) mirror permutations, where the mesh has them."""
    out = []
    for axis in (0, 1):
        try:
            out.append(metrics.mirror_permutation(flat_nodes, axis))
        except ValueError:
            continue  # not symmetric about this axis: no such equivalence
    return out


@dataclass(frozen=True)
class FinalState:
    """What a criterion is judged on: the final node positions (N, 3), the same garment lying flat in its
    canonical pose (the reference for coverage and the source of fold targets; never derived from the
    plan that was executed), and the height the box floor's top is at (0.0 without a box)."""

    task: TaskSpec
    nodes: np.ndarray
    flat_nodes: np.ndarray
    flat_keypoints: dict[str, np.ndarray]
    box_floor_z: float = 0.0


C = TypeVar("C", bound=BaseModel)
FOLD_SETTLE_S = 0.5  # folds and flattening: the layers come to rest before they are measured


class Judge(Generic[C]):
    """How one success criterion is judged: how long the cloth settles first, then the verdict.

    A new criterion is its model in dsl/task_spec.py (task files declare it), its metric in metrics/, and
    one subclass here decorated with @judge: `model` is the criterion's class, whose `criterion` literal
    names it (task files' `success.criterion`).
    """

    model: ClassVar[type[BaseModel]]
    settle_s: ClassVar[float] = FOLD_SETTLE_S

    @classmethod
    def name(cls) -> str:
        return cls.model.model_fields["criterion"].default

    def settle_time(self, criterion: C) -> float:
        """Seconds the cloth settles after the last step before it is judged."""
        return self.settle_s

    def evaluate(self, criterion: C, final: FinalState) -> metrics.MetricResult:
        raise NotImplementedError


# The one place a criterion is judged: its name -> its judge, filled by @judge below.
JUDGES: dict[str, Judge[Any]] = {}
J = TypeVar("J", bound=type[Judge[Any]])


def judge(cls: J) -> J:
    """Register a Judge subclass for its criterion."""
    name = cls.name()
    if name in JUDGES:
        raise ValueError(f"criterion {name!r} already has a judge: {type(JUDGES[name]).__name__}")
    JUDGES[name] = cls()
    return cls


@judge
class FlattenJudge(Judge[FlattenCriterion]):
    model = FlattenCriterion

    def evaluate(self, criterion: FlattenCriterion, final: FinalState) -> metrics.MetricResult:
        radius = metrics.particle_radius_for(final.flat_nodes)
        return metrics.flatten_success(final.nodes, final.flat_nodes, radius, threshold=criterion.threshold)


@judge
class FoldJudge(Judge[FoldCriterion]):
    model = FoldCriterion

    def evaluate(self, criterion: FoldCriterion, final: FinalState) -> metrics.MetricResult:
        target = metrics.fold_target(final.flat_nodes, fold_lines(criterion, final.flat_keypoints))
        symmetries = _symmetries(final.flat_nodes) if criterion.symmetric else []
        size = metrics.garment_size(final.flat_nodes)
        return metrics.fold_success(final.nodes, target, size, criterion.threshold, symmetries=symmetries)


@judge
class HangJudge(Judge[HangCriterion]):
    model = HangCriterion

    def settle_time(self, criterion: HangCriterion) -> float:
        return criterion.settle_time

    def evaluate(self, criterion: HangCriterion, final: FinalState) -> metrics.MetricResult:
        h = final.task.scene.hanger
        assert h is not None  # the task model guarantees a hanger for hanging tasks
        bar = metrics.Hanger.from_yaw(h.position, math.radians(h.yaw_deg), h.length, h.radius)
        return metrics.hang_success(final.nodes, bar, clearance=criterion.clearance)


@judge
class PlaceJudge(Judge[PlaceCriterion]):
    model = PlaceCriterion

    def settle_time(self, criterion: PlaceCriterion) -> float:
        return criterion.settle_time

    def evaluate(self, criterion: PlaceCriterion, final: FinalState) -> metrics.MetricResult:
        spec = final.task.scene.box
        assert spec is not None  # the task model guarantees a box for placing tasks
        box = metrics.Box(
            spec.position, spec.inner_size, spec.wall_height, math.radians(spec.yaw_deg), final.box_floor_z
        )
        radius = metrics.particle_radius_for(final.flat_nodes)
        flat_area = metrics.coverage_area(final.flat_nodes, radius)
        return metrics.place_success(
            final.nodes, box, radius, criterion.min_floor_coverage, criterion.max_height, flat_area=flat_area
        )


def settle_time(task: TaskSpec) -> float:
    """Seconds the cloth settles after the last step before the task's criterion is judged."""
    return JUDGES[task.success.criterion].settle_time(task.success)


def evaluate(
    task: TaskSpec,
    nodes: np.ndarray,
    flat_nodes: np.ndarray,
    flat_keypoints: dict[str, np.ndarray],
    box_floor_z: float = 0.0,
) -> metrics.MetricResult:
    """Judge the final node positions (N, 3) against the task's criterion.

    flat_nodes / flat_keypoints: the same garment lying flat in its canonical pose (the reference for
    coverage and the source of fold targets); never derived from the plan that was executed.
    """
    criterion = task.success
    found = JUDGES.get(criterion.criterion)
    if found is None:
        raise TypeError(f"no evaluation for criterion {criterion.criterion!r}")
    return found.evaluate(criterion, FinalState(task, nodes, flat_nodes, flat_keypoints, box_floor_z))
