"""A task's success criterion, as declared in its task file, evaluated on the final cloth state.

The bridge between task files (clasp_cli/dsl/task_spec.py) and the pure metric functions
(clasp_cli/metrics/): it turns fold lines over keypoints of the flat garment into table points, the
scene's hanger and box into metric geometry, and judges with the criterion's entry in JUDGES.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from clasp_cli import metrics
from clasp_cli.dsl.task_spec import FoldCriterion, PointRef, TaskSpec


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
class Judge:
    """How a criterion is judged: its evaluation and how long the cloth settles first (seconds)."""

    evaluate: Callable[..., metrics.MetricResult]  # (criterion, task, nodes, flat_nodes, flat_kps, floor_z)
    settle_time: Callable[[Any], float]


def _judge_flatten(criterion, task, nodes, flat_nodes, flat_keypoints, box_floor_z):
    radius = metrics.particle_radius_for(flat_nodes)
    return metrics.flatten_success(nodes, flat_nodes, radius, threshold=criterion.threshold)


def _judge_fold(criterion, task, nodes, flat_nodes, flat_keypoints, box_floor_z):
    target = metrics.fold_target(flat_nodes, fold_lines(criterion, flat_keypoints))
    symmetries = _symmetries(flat_nodes) if criterion.symmetric else []
    return metrics.fold_success(
        nodes, target, metrics.garment_size(flat_nodes), criterion.threshold, symmetries=symmetries
    )


def _judge_hang(criterion, task, nodes, flat_nodes, flat_keypoints, box_floor_z):
    hanger = task.scene.hanger
    assert hanger is not None  # the task model guarantees a hanger for hanging tasks
    bar = metrics.Hanger.from_yaw(hanger.position, math.radians(hanger.yaw_deg), hanger.length, hanger.radius)
    return metrics.hang_success(nodes, bar, clearance=criterion.clearance)


def _judge_place(criterion, task, nodes, flat_nodes, flat_keypoints, box_floor_z):
    spec = task.scene.box
    assert spec is not None  # the task model guarantees a box for placing tasks
    box = metrics.Box(
        spec.position, spec.inner_size, spec.wall_height, math.radians(spec.yaw_deg), box_floor_z
    )
    radius = metrics.particle_radius_for(flat_nodes)
    flat_area = metrics.coverage_area(flat_nodes, radius)
    return metrics.place_success(
        nodes, box, radius, criterion.min_floor_coverage, criterion.max_height, flat_area=flat_area
    )


# The one place a criterion is judged: its name (task files' `success.criterion`) -> judge. A new
# criterion is a model in dsl/task_spec.py, its metric in metrics/, and an entry here.
FOLD_SETTLE_S = 0.5  # folds and flattening: the layers come to rest before they are measured
JUDGES: dict[str, Judge] = {
    "flatten": Judge(_judge_flatten, lambda c: FOLD_SETTLE_S),
    "fold": Judge(_judge_fold, lambda c: FOLD_SETTLE_S),
    "hang": Judge(_judge_hang, lambda c: c.settle_time),
    "place": Judge(_judge_place, lambda c: c.settle_time),
}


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
    judge = JUDGES.get(criterion.criterion)
    if judge is None:
        raise TypeError(f"no evaluation for criterion {criterion.criterion!r}")
    return judge.evaluate(criterion, task, nodes, flat_nodes, flat_keypoints, box_floor_z)
