"""Task files' criteria judged on hand-made particle sets through clasp_cli.evaluation."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.evaluation import evaluate, fold_lines


def towel_grid(n: int = 21, size: float = 0.4, z: float = 0.003) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    xs = np.linspace(-size / 2, size / 2, n)
    x, y = np.meshgrid(xs, xs)
    nodes = np.stack([x.ravel(), y.ravel(), np.full(n * n, z)], axis=1)
    h = size / 2
    kp = {"top left": (-h, h), "top right": (h, h), "bottom left": (-h, -h), "bottom right": (h, -h),
          "top middle": (0, h), "bottom middle": (0, -h), "left middle": (-h, 0), "right middle": (h, 0),
          "center": (0, 0)}  # fmt: skip
    return nodes, {k: np.array([a, b, z]) for k, (a, b) in kp.items()}


def test_fold_towel_criterion_accepts_the_fold_and_rejects_the_flat_towel():
    task = default_tasks()["fold-towel"].task
    flat, kps = towel_grid()
    (line,) = fold_lines(task.success, kps)
    folded = flat.copy()
    moving = folded[:, 0] < 0
    folded[moving, 0] *= -1
    folded[moving, 2] += 0.005
    assert evaluate(task, folded, flat, kps).success
    result = evaluate(task, flat, flat, kps)
    assert not result.success and result.values


def test_flatten_criterion():
    task = default_tasks()["flatten-towel"].task
    flat, kps = towel_grid()
    assert evaluate(task, flat, flat, kps).success
    crumpled = flat * np.array([0.5, 0.5, 1.0])
    assert not evaluate(task, crumpled, flat, kps).success


def test_hang_criterion_on_a_draped_sheet_and_a_sheet_on_the_table():
    task = default_tasks()["hang-towel"].task
    flat, kps = towel_grid()
    bar = np.array(task.scene.hanger.position)
    # Draped over the bar: half of the sheet hangs on each side, below the bar, clear of the table.
    s = (flat[:, 1] + 0.2) / 0.4  # 0..1 along the sheet
    hang = np.stack(
        [flat[:, 0], bar[1] + np.where(s < 0.5, -0.012, 0.012), bar[2] + 0.012 - np.abs(s - 0.5) * 0.4],
        axis=1,
    )
    assert evaluate(task, hang, flat, kps).success
    assert not evaluate(task, flat, flat, kps).success


def test_place_criterion_inside_and_outside_the_box():
    task = default_tasks()["place-towel"].task
    flat, kps = towel_grid()
    centre = np.array([*task.scene.box.position, 0.0])
    assert evaluate(task, flat + centre, flat, kps).success
    assert not evaluate(task, flat, flat, kps).success


def test_margin_fold_line_is_shifted_toward_the_moving_side():
    task = default_tasks()["fold-towel-margin"].task
    _, kps = towel_grid()
    (line,) = fold_lines(task.success, kps)
    assert line.p[1] == line.q[1] == 0.025  # 5 cm margin: the line moves 2.5 cm toward the top


def test_every_criterion_a_task_file_may_declare_has_a_judge():
    from typing import get_args

    from clasp_cli.dsl.task_spec import SuccessCriterion
    from clasp_cli.evaluation import JUDGES, settle_time

    declared = {model.model_fields["criterion"].default for model in get_args(get_args(SuccessCriterion)[0])}
    assert declared == set(JUDGES)
    from clasp_cli.dsl.task_library import default_tasks

    tasks = default_tasks()
    assert settle_time(tasks["hang-towel"].task) == tasks["hang-towel"].task.success.settle_time
    assert settle_time(tasks["fold-towel"].task) == 0.5


def test_a_judge_is_registered_once_under_its_models_criterion_name():
    from typing import get_args

    from clasp_cli.dsl.task_spec import FlattenCriterion, SuccessCriterion
    from clasp_cli.evaluation import JUDGES, Judge, judge

    models = get_args(get_args(SuccessCriterion)[0])
    assert {name: type(j).model for name, j in JUDGES.items()} == {
        m.model_fields["criterion"].default: m for m in models
    }
    with pytest.raises(ValueError, match="already has a judge"):

        @judge
        class Again(Judge[FlattenCriterion]):
            model = FlattenCriterion

    assert type(JUDGES["flatten"]).__name__ == "FlattenJudge"
