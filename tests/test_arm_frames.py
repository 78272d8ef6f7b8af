"""The arms in the GIF (`clasp run --arms`): every frame carries its time on the recorded motion's clock,
the arms are the joint-space solution a robot would be sent, drawn where the simulated grippers are, and
an episode the arms cannot play says so instead of being drawn."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from loop_scene import towel

from clasp_cli.dsl.plan_text import parse_plan_text
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.episode import EpisodeSpec, run_episode
from clasp_cli.motion import ArmPlan
from clasp_cli.primitives import HOME
from clasp_cli.robot.arm_frames import solve_arm_frames
from clasp_cli.robot.joint_space import RobotMotionError
from clasp_cli.robot.workspace import ArmMount, Pose, Workspace

FOLD = 'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\nrelease()\n'


def _episode(scene, plan: str = FOLD):
    """A fold on the kinematic towel with frames, logging where the grippers are at every frame."""
    seen: dict[int, dict[str, np.ndarray]] = {}  # id of each rendered depth image -> the grippers then
    observe = scene.observe

    def observed():
        depth = observe()
        seen[id(depth)] = scene.gripper_positions()
        return depth

    scene.observe = observed
    loaded = default_tasks()["fold-towel"]
    spec = EpisodeSpec(task=loaded, instruction=loaded.task.instructions[0], plan=parse_plan_text(plan),
                       variant=0, resolution=0.04, record_frames=True, frame_every=6)  # fmt: skip
    result = run_episode(spec, make_scene=scene.built)
    return result, seen


def _arms_apart(x: float) -> Workspace:
    """The built-in cell with the two arms `x` metres either side of the table's centre."""
    left, right = Pose(translation=(-x, 0.0, 0.0)), Pose(translation=(x, 0.0, 0.0), rpy_deg=(0, 0, 180))
    return Workspace(arms={"left": ArmMount(base=left), "right": ArmMount(base=right)})


def _solved(result, workspace=None):
    return solve_arm_frames(result.motion, result.motion_labels, result.frame_times, workspace or Workspace())


@pytest.fixture(scope="module")
def fold():
    result, seen = _episode(towel())
    assert result.stage == "done" and len(result.frames) > 10
    return (
        result,
        seen,
        solve_arm_frames(result.motion, result.motion_labels, result.frame_times, Workspace()),
    )


def test_every_frame_is_stamped_with_the_time_of_the_recorded_motion_it_shows(fold):
    result, seen, _ = fold
    whole = ArmPlan.concat(result.motion)
    assert len(result.frame_times) == len(result.frames) and result.frame_times[0] == 0.0
    for t, depth in zip(result.frame_times, result.frames, strict=True):
        for arm, at in seen[id(depth)].items():
            recorded = whole.trajectories[arm].evaluate([t])[0][0]
            assert np.allclose(recorded, at, atol=1e-9), (t, arm)


def test_the_drawn_arms_hold_their_tools_where_the_simulated_grippers_are_in_every_frame(fold):
    result, _, frames = fold
    whole = ArmPlan.concat(result.motion)
    assert len(frames.poses) == len(result.frames)
    for t, frame in zip(result.frame_times, frames.poses, strict=True):
        for arm, pose in frame.items():
            gripper = whole.trajectories[arm].evaluate([t])[0][0]
            assert np.linalg.norm(pose.chain[-1] - gripper) < 5e-4, (t, arm)
            assert np.allclose(pose.chain[0], [-0.55 if arm == "left" else 0.55, 0.0, 0.0])  # its base


def test_the_episode_files_have_the_arms_in_the_gif_and_their_joint_trajectory(fold, tmp_path):
    from PIL import Image

    from clasp_cli.episode_files import write_episode

    result, _, frames = fold
    plain = write_episode(result, tmp_path / "plain")
    drawn = write_episode(result, tmp_path / "arms", arms=frames)
    assert "joints" in drawn and "joints" not in plain
    joints = json.loads(drawn["joints"].read_text())
    assert joints["format"] == "clasp-joint-trajectory/1" and set(joints["arms"]) == {"left", "right"}
    with Image.open(plain["gif"]) as a, Image.open(drawn["gif"]) as b:
        # the arms move while the cloth lies still (free travel): frames Pillow merges without them stay
        assert b.n_frames > a.n_frames


def test_each_frames_arms_are_drawn_along_their_links_and_nowhere_else(fold):
    from clasp_cli.pictures import DepthScale, depth_picture

    result, _, frames = fold
    pixels = frames.pixels(result.camera)
    h, w = result.camera.shape
    scale = DepthScale.of(*result.frames)
    in_view = [i for i, frame in enumerate(pixels)
               if any(result.camera.in_image(arm.chain[-1:]).all() for arm in frame.values())]  # fmt: skip
    assert len(in_view) > 5
    for index in (in_view[0], in_view[len(in_view) // 2], in_view[-1]):
        depth = result.frames[index]
        before = depth_picture(depth, None, scale, upscale=1, text="x").astype(int)
        after = depth_picture(depth, None, scale, upscale=1, text="x", arms=pixels[index]).astype(int)
        changed = np.argwhere(np.abs(after[:h, :w] - before[:h, :w]).sum(axis=2) > 0)
        assert len(changed) > 50, index  # the arms are drawn ...
        # ... and only along them: every changed pixel lies within a link's half width of its centre line
        along, reach = [], []
        for arm in pixels[index].values():
            for i in range(len(arm.chain) - 1):
                for f in np.linspace(0.0, 1.0, 60):
                    along.append((1 - f) * arm.chain[i] + f * arm.chain[i + 1])
                    reach.append(0.5 * max(arm.width[i], arm.width[i + 1]) + 2.5)
            along += [tip for finger in arm.fingers for tip in finger]
            reach += [2.5] * (2 * len(arm.fingers))
        along, reach = np.array(along), np.array(reach)
        gap = np.linalg.norm(changed[:, None, ::-1] - along[None, :, :], axis=2) - reach[None, :]
        assert (gap.min(axis=1) <= 0).all(), index
        assert (after[h:] == before[h:]).all()  # the caption strip is left alone


def test_a_missed_grasp_goes_home_as_recorded_motion_that_the_arms_can_follow():
    result, _ = _episode(towel(failing_grasps=1))
    assert [c["kind"] for c in result.cycles] == ["plan", "retry"]
    whole = ArmPlan.concat(result.motion)  # no jump home: the way back is in the record
    back = next(i for i, label in enumerate(result.motion_labels) if "grasp" in label)
    assert any(np.allclose(p.positions(arm)[-1], HOME[arm]) for p in result.motion[back:] for arm in HOME)
    frames = solve_arm_frames(result.motion, result.motion_labels, result.frame_times, Workspace())
    assert frames.joint_plan.duration >= whole.duration - 1e-9


def test_motion_the_arms_cannot_play_is_refused_with_the_step_it_belongs_to(fold):
    result, _, _ = fold
    far = _arms_apart(1.6)
    with pytest.raises(RobotMotionError, match=r"step 1/3: grasp.*cannot reach"):
        solve_arm_frames(result.motion, result.motion_labels, result.frame_times, far)


def test_a_motion_that_does_not_join_up_is_refused_not_drawn_wrongly(fold):
    result, _, _ = fold
    jumped = [*result.motion[:1], *result.motion[2:]]
    with pytest.raises(RobotMotionError, match="does not join up"):
        solve_arm_frames(jumped, result.motion_labels[:-1], result.frame_times, Workspace())


def test_run_arms_on_an_episode_the_arms_cannot_play_warns_and_records_why(fold, capsys):
    from clasp_cli.commands.run import _solve_arms

    result, _, _ = fold
    far = _arms_apart(1.6)
    frames, record = _solve_arms(result, far, as_json=True)
    assert frames is None and record["solved"] is False and "cannot reach" in record["why"]
    nothing = dataclasses.replace(result, motion=[], motion_labels=[])
    assert _solve_arms(nothing, Workspace(), as_json=True) == (
        None,
        {"solved": False, "why": "nothing was played"},
    )


@pytest.mark.slow
def test_clasp_run_arms_writes_the_gif_with_arms_and_the_joint_trajectory(tmp_path):
    from typer.testing import CliRunner

    from clasp_cli.cli import app

    out = tmp_path / "run"
    args = ["run", "--task", "fold-towel", "--keypoints", "oracle", "--resolution", "4", "--arms", "--json",
            "-o", str(out)]  # fmt: skip
    result = CliRunner().invoke(app, args)
    assert result.exit_code in (0, 3), result.output
    record = json.loads(result.stdout)
    assert record["arms"]["solved"] is True and record["arms"]["tracking_error_mm"] < 2.0
    assert (out / "joints.json").exists() and (out / "episode.gif").exists()


def test_run_workspace_without_arms_is_a_usage_error():
    from typer.testing import CliRunner

    from clasp_cli.cli import app

    result = CliRunner().invoke(app, ["run", "--task", "fold-towel", "--workspace", "cell.yaml"])
    assert result.exit_code == 2 and "needs --arms" in result.output


def test_with_arms_the_episode_uses_the_cells_receptacles_that_the_task_needs_and_no_others():
    from clasp_cli.robot.session import task_in_workspace

    library, cell = default_tasks(), Workspace()
    placed = task_in_workspace(library["place-towel"], cell, only_used=True).task.scene
    assert placed.receptacles() == ("box",) and placed.box == cell.box  # the cell's box, where it stands
    assert task_in_workspace(library["hang-towel"], cell, only_used=True).task.scene.hanger == cell.hanger
    assert task_in_workspace(library["fold-towel"], cell, only_used=True).task.scene.receptacles() == ()
