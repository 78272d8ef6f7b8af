"""Full episodes, one per task family, on coarse meshes: the walk from task to metric really runs."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from clasp_cli.cli import app
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.episode import EpisodeSpec, run_episode

COARSE = 0.04  # m between cloth nodes: a few hundred nodes, a few seconds an episode


@pytest.mark.parametrize(
    ("task_id", "max_cycles"),
    [pytest.param(t, None, id=t) for t in ("fold-towel", "hang-towel", "place-towel")]
    # one cycle of the flattening loop (3 s) runs the same code as the family's whole budget (8 s)
    + [pytest.param("flatten-towel", 1, id="flatten-towel-one-cycle"),
       pytest.param("flatten-towel", None, marks=pytest.mark.slow, id="flatten-towel")],
)  # fmt: skip
def test_episode_per_family_reports_its_metric(task_id, max_cycles):
    loaded = default_tasks()[task_id]
    spec = EpisodeSpec(
        task=loaded, instruction=loaded.task.instructions[0], seed=1, resolution=COARSE, max_cycles=max_cycles
    )
    result = run_episode(spec)
    assert result.stage == "done", result.reason
    assert result.metric, "the criterion's numbers are recorded"
    assert result.sim_steps > 100
    assert set(result.timings) >= {"setup", "observe", "plan", "validate", "execute", "evaluate"}
    if task_id == "fold-towel":  # the most reliable task: on a coarse mesh too it must succeed
        assert result.success, result.reason


def test_invalid_plan_is_never_executed():
    from clasp_cli.dsl.plan_text import parse_plan_text

    loaded = default_tasks()["fold-towel"]
    plan = parse_plan_text('garment towel\ngrasp("top left")\nmoveto(hanger)\nrelease()\n')
    result = run_episode(EpisodeSpec(task=loaded, instruction="x", plan=plan, resolution=COARSE))
    assert result.stage == "validate" and not result.success and result.sim_steps == 0
    assert "hanger" in result.reason


# The coarse mesh (3 s) in the default run; the garments' own resolution (5-10 s) is slow.
@pytest.mark.parametrize(
    "resolution",
    [
        pytest.param(["--resolution", "4"], id="coarse"),
        pytest.param([], marks=pytest.mark.slow, id="default"),
    ],
)
def test_clasp_run_writes_its_files_and_exit_codes(tmp_path, resolution):
    plan = tmp_path / "fold.clasp"
    plan.write_text(
        '# fold\ngarment towel\ngrasp("top left", "bottom left")\nmoveto("top right", '
        '"bottom right")\nrelease()\n'
    )
    out = tmp_path / "run"
    result = CliRunner().invoke(
        app,
        [
            "run",
            "--task",
            "fold-towel",
            "--plan",
            str(plan),
            "-o",
            str(out),
            "--export",
            str(tmp_path / "traj.json"),
            "--json",
            "--no-gif",
            *resolution,
        ],
    )
    assert result.exit_code in (0, 3), result.output
    record = json.loads((out / "result.json").read_text())
    assert record["task"] == "fold-towel" and "error" in record["metric"]
    assert record["keypoint_source"] == "model"  # `clasp run` detects keypoints unless told otherwise
    for name in ("plan.clasp", "keypoints.json", "before.png", "after.png"):
        assert (out / name).stat().st_size > 0
    traj = json.loads((tmp_path / "traj.json").read_text())
    assert set(traj["arms"]) == {"left", "right"} and traj["gripper_events"]
    bad = CliRunner().invoke(app, ["run", "--task", "fold-towel", "--plan", str(tmp_path / "missing.clasp")])
    assert bad.exit_code == 2
    assert CliRunner().invoke(app, ["run", "iron the shirt"]).exit_code == 1


def test_episode_files_include_a_gif_and_a_folder_holds_one_episodes_files(tmp_path):
    from clasp_cli.dsl.plan_text import parse_plan_text
    from clasp_cli.episode_files import write_episode

    loaded = default_tasks()["fold-towel"]
    plan = parse_plan_text('garment towel\ngrasp("top left")\nmoveto("bottom right")\nrelease()\n')
    result = run_episode(
        EpisodeSpec(task=loaded, instruction="x", plan=plan, resolution=COARSE, record_frames=True)
    )
    assert len(result.frames) > 10
    files = write_episode(result, tmp_path)
    assert files["gif"].read_bytes()[:6] == b"GIF89a"
    # a second episode without frames into the same folder: its files only, nothing left from the first
    result.frames = []
    again = write_episode(result, tmp_path)
    assert "gif" not in again and not (tmp_path / "episode.gif").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in again.values())


@pytest.mark.parametrize("task_id", ["fold-towel-twice", "hang-towel"])
def test_closed_loop_plays_the_open_loops_motions_where_nothing_needs_correcting(task_id):
    """Folds, hanging and placing follow their plans: with corrections off and every grasp finding cloth,
    the closed loop only adds observations between cycles, so the cloth ends bit for bit the same."""
    loaded = default_tasks()[task_id]
    results = [
        run_episode(
            EpisodeSpec(
                task=loaded,
                instruction=loaded.task.instructions[0],
                seed=2,
                resolution=COARSE,
                open_loop=open_loop,
            )
        )
        for open_loop in (True, False)
    ]
    opened, closed = results
    assert closed.cycles and closed.loop["mode"] == "follow" and not opened.cycles
    assert opened.sim_steps == closed.sim_steps
    assert opened.metric == closed.metric and opened.success == closed.success
