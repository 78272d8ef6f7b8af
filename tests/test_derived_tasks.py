"""Instructions no task file asks for still run: the scene and success criterion are derived from them.

The criterion comes from reading the instruction on the flat garment (never from the plan that is
executed); each family's derived criterion is checked here, and one derived fold runs a real episode.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from clasp_cli.cli import app
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.episode import EpisodeSpec, run_episode
from clasp_cli.metrics.fold import FoldLine as TableFoldLine
from clasp_cli.planning.derive import DerivationError, derive_task
from clasp_cli.planning.embedded.layout import Layout
from clasp_cli.planning.reading.resolve import resolve_task

COARSE = 0.04


def point(layout: Layout, ref) -> np.ndarray:
    if isinstance(ref, str):
        return layout.points[ref]
    a, b, t = ref.between
    return layout.points[a] + t * (layout.points[b] - layout.points[a])


def test_the_instructions_here_have_no_task_file():
    library = default_tasks()
    for instruction in ("fold the towel diagonally from the bottom right corner", "fold the towel lengthwise",
                        "fold the right third of the skirt over"):  # fmt: skip
        assert resolve_task(instruction, None, library) is None


def test_a_derived_diagonal_fold_runs_along_the_other_diagonal():
    task = derive_task("fold the towel diagonally from the bottom right corner").task
    (fold,) = task.success.folds
    assert set(fold.through) == {"top right", "bottom left"} and fold.moving == "bottom right"
    assert task.id == "fold-towel-derived" and task.split == "unseen" and not task.success.symmetric


def test_a_derived_third_fold_puts_its_line_a_third_in_from_the_moving_edge():
    task = derive_task("fold the right third of the skirt over").task
    (fold,) = task.success.folds
    layout = Layout.nominal("skirt")
    xs = [float(point(layout, ref)[0]) for ref in fold.through]
    width = layout.points["right hem"][0] - layout.points["left hem"][0]
    assert xs == pytest.approx([layout.points["right hem"][0] - width / 3] * 2, abs=1e-3)
    assert fold.moving in ("right hem", "right waist")


def test_a_derived_sequence_has_one_line_per_fold_in_order():
    folds = derive_task("fold the towel twice").task.success.folds
    layout = Layout.nominal("towel")
    first = TableFoldLine(*(point(layout, r) for r in folds[0].through), point(layout, folds[0].moving))
    assert first.moving(np.array([layout.points["top left"]]))[0]  # left onto right first
    assert len(folds) == 2 and folds[1].moving in ("bottom left", "bottom right", "bottom middle")


def towel_points(width: float, height: float):
    """Flat keypoints of a width x height towel (metres, y up)."""
    corners = {"top left": (0, height), "top right": (width, height), "bottom left": (0, 0),
               "bottom right": (width, 0)}  # fmt: skip
    p = {k: np.array(v, float) for k, v in corners.items()}
    p["top middle"], p["bottom middle"] = (
        (p["top left"] + p["top right"]) / 2,
        (p["bottom left"] + p["bottom right"]) / 2,
    )
    p["left middle"], p["right middle"] = (
        (p["top left"] + p["bottom left"]) / 2,
        (p["top right"] + p["bottom right"]) / 2,
    )
    p["center"] = (p["top left"] + p["bottom right"]) / 2
    return lambda garment: p


def test_lengthwise_is_decided_on_the_instance_it_will_run_on():
    # "lengthwise": the crease runs along the long side (the garment ends long and narrow)
    (tall,) = derive_task("fold the towel lengthwise", flat_points=towel_points(0.3, 0.6)).task.success.folds
    (wide,) = derive_task("fold the towel lengthwise", flat_points=towel_points(0.6, 0.3)).task.success.folds
    assert set(tall.through) == {"top middle", "bottom middle"}
    assert set(wide.through) == {"left middle", "right middle"}


@pytest.mark.parametrize(
    ("instruction", "criterion", "receptacle", "state"),
    [("hang the T-shirt by the shoulders", "hang", "hanger", "flat"),
     ("get the wrinkles out of the skirt", "flatten", None, "crumpled"),
     ("fold the towel in half and pack it in the box by the top corners", "place", "box", "flat")],
)  # fmt: skip
def test_other_families_take_the_family_criterion_and_scene(instruction, criterion, receptacle, state):
    derived = derive_task(instruction)
    task = derived.task
    assert task.success.criterion == criterion and task.initial_state == state
    assert task.scene.receptacles() == ((receptacle,) if receptacle else ())
    assert derived.sibling == f"{criterion}-{task.garment}"
    assert derived.yaml_text.startswith("# A task derived")


def test_an_unreadable_instruction_cannot_be_derived():
    with pytest.raises(DerivationError, match="cannot be derived"):
        derive_task("polish the towel")


def test_dry_run_shows_the_criterion_and_its_source(tmp_path):
    runner = CliRunner()
    derived = runner.invoke(app, ["run", "fold the towel lengthwise", "--dry-run", "--json"])
    assert derived.exit_code == 0, derived.output
    shown = json.loads(derived.output)
    assert shown["criterion_source"] == "derived" and shown["success"]["criterion"] == "fold"
    from_file = runner.invoke(app, ["run", "fold the towel", "--dry-run", "--json"])
    assert json.loads(from_file.output)["criterion_source"] == "task"
    assert json.loads(from_file.output)["task"] == "fold-towel"
    assert not (tmp_path / "runs").exists()


def test_a_derived_fold_runs_and_says_where_its_criterion_came_from(tmp_path):
    result = CliRunner().invoke(
        app,
        ["run", "fold the towel diagonally from the bottom right corner", "--keypoints", "oracle",
         "--resolution", "4", "--no-gif", "--seed", "1", "-o", str(tmp_path), "--json"],
    )  # fmt: skip
    assert result.exit_code in (0, 3), result.output
    record = json.loads((tmp_path / "result.json").read_text())
    assert record["criterion_source"] == "derived" and record["task"] == "fold-towel-derived"
    assert "error" in record["metric"]
    assert (tmp_path / "task.yaml").read_text().startswith("# A task derived")


def test_task_files_report_their_source():
    loaded = default_tasks()["fold-towel"]
    spec = EpisodeSpec(
        task=loaded, instruction="fold the towel", seed=1, resolution=COARSE, keypoints="oracle"
    )
    assert run_episode(spec).record()["criterion_source"] == "task"


@pytest.mark.slow
@pytest.mark.parametrize(
    "instruction",
    ["fold the towel diagonally from the bottom right corner", "fold the towel lengthwise",
     "fold the right third of the skirt over"],
)  # fmt: skip
@pytest.mark.parametrize("seed", [11, 12, 13])
def test_derived_tasks_succeed_in_simulation(instruction, seed, tmp_path):
    result = CliRunner().invoke(
        app,
        ["run", instruction, "--keypoints", "oracle", "--no-gif", "--seed", str(seed), "-o", str(tmp_path)],
    )
    record = json.loads((tmp_path / "result.json").read_text())
    assert record["criterion_source"] == "derived"
    assert result.exit_code == 0, record["reason"]


def test_a_run_keeps_the_planners_warnings_in_result_json(tmp_path):
    args = ["run", "fold the towel slowly", "--keypoints", "oracle", "--resolution", "4", "--no-gif"]
    refused = CliRunner().invoke(app, [*args, "-o", str(tmp_path / "strict")])
    assert (
        refused.exit_code == 1
        and "slowly" in json.loads((tmp_path / "strict" / "result.json").read_text())["reason"]
    )
    lenient = CliRunner().invoke(app, [*args, "--lenient", "-o", str(tmp_path / "lenient")])
    assert lenient.exit_code in (0, 3), lenient.output
    planning = json.loads((tmp_path / "lenient" / "result.json").read_text())["planning"]
    assert planning["planner"] == "embedded" and "'slowly'" in planning["warnings"][0]
