"""Two arms on one clock, gripper events, and the trajectory file."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from clasp_cli.motion import (
    FORMAT,
    ArmPlan,
    GripperEvent,
    MotionLimits,
    TrajectoryFileError,
    export_trajectory,
    load_trajectory,
    make_path,
    plan_step,
    synchronise,
    synchronise_trajectories,
    time_parameterize,
)

DT = 1 / 240
LIM = MotionLimits()


def timed(waypoints):
    return time_parameterize(make_path(waypoints), LIM)


def test_both_arms_arrive_together_and_stay_within_limits():
    short = timed([[0, 0, 0.1], [0, 0.05, 0.1]])
    long = timed([[0.3, 0, 0.1], [0.3, 0.5, 0.1]])
    synced = synchronise_trajectories({"left": short, "right": long}, DT)
    left, right = synced["left"], synced["right"]
    np.testing.assert_array_equal(left.times, right.times)
    assert left.duration >= long.duration
    np.testing.assert_array_equal(left.positions[-1], [0, 0.05, 0.1])
    np.testing.assert_array_equal(right.positions[-1], [0.3, 0.5, 0.1])
    for t in (left, right):
        assert np.all(np.abs(t.velocities) <= np.asarray(LIM.v_max) * (1 + 1e-3))
        assert np.all(np.abs(t.accelerations) <= np.asarray(LIM.a_max) * (1 + 1e-3))
    # The short move is stretched over the whole step, not done early and then padded: it is still
    # moving halfway through, and reaches its goal only at the end.
    half = len(left.times) // 2
    assert np.linalg.norm(left.velocities[half]) > 0
    assert np.linalg.norm(left.positions[-2] - left.positions[-1]) > 0


def test_synchronise_returns_positions_per_arm_and_an_idle_arm_holds():
    moving = timed([[0, 0, 0.1], [0.2, 0, 0.1]])
    idle = timed([[0.4, 0.1, 0.02]])
    out = synchronise({"left": moving, "right": idle}, DT)
    assert out["left"].shape == out["right"].shape == (len(out["left"]), 3)
    np.testing.assert_array_equal(out["right"], np.tile([0.4, 0.1, 0.02], (len(out["right"]), 1)))


def test_plan_step_builds_a_synchronised_plan_with_events():
    plan = plan_step({"left": [[0, 0, 0.1], [0, 0, 0.01]], "right": [[0.3, 0, 0.1], [0.3, 0.2, 0.01]]}, DT)
    plan = plan.with_gripper("left", "close").with_gripper("right", "close")
    assert plan.arms == ("left", "right")
    assert [e.action for e in plan.events] == ["close", "close"]
    assert plan.events[1].point == (0.3, 0.2, 0.01)
    last = len(plan.times) - 1
    assert [k for k, _ in plan.event_steps()] == [last, last]


def test_concatenated_plans_shift_events_and_refuse_jumps():
    grasp = plan_step({"left": [[0, 0, 0.1], [0, 0, 0.01]]}, DT).with_gripper("left", "close")
    lift = plan_step({"left": [[0, 0, 0.01], [0, 0, 0.2]]}, DT).with_gripper("left", "open")
    both = ArmPlan.concat([grasp, lift])
    assert both.duration == pytest.approx(grasp.duration + lift.duration)
    assert [e.time for e in both.events] == pytest.approx([grasp.duration, both.duration])
    elsewhere = plan_step({"left": [[0.5, 0, 0.01], [0.5, 0, 0.2]]}, DT)
    with pytest.raises(ValueError, match="position jumps"):
        ArmPlan.concat([grasp, elsewhere])


def test_plan_rejects_unknown_arms_in_events_and_unsynchronised_arms():
    plan = plan_step({"left": [[0, 0, 0.1], [0, 0, 0.01]]}, DT)
    with pytest.raises(ValueError, match="unknown arm 'right'"):
        ArmPlan(DT, plan.trajectories, (GripperEvent(0.0, "right", "close", (0, 0, 0)),))
    with pytest.raises(ValueError, match="gripper action"):
        GripperEvent(0.0, "left", "squeeze", (0, 0, 0))
    other = timed([[0, 0, 0], [0.5, 0, 0]]).sample(DT)
    with pytest.raises(ValueError, match="share one clock"):
        ArmPlan(DT, {"left": plan.trajectories["left"], "right": other})


def two_arm_plan() -> ArmPlan:
    a = plan_step({"left": [[0, 0, 0.1], [0, 0, 0.01]], "right": [[0.3, 0, 0.1], [0.3, 0.2, 0.01]]}, DT)
    a = a.with_gripper("left", "close").with_gripper("right", "close")
    b = plan_step({"left": [[0, 0, 0.01], [0.1, 0, 0.2]], "right": [[0.3, 0.2, 0.01], [0.4, 0.2, 0.2]]}, DT)
    return ArmPlan.concat([a, b.with_gripper("left", "open")])


def test_export_and_load_round_trip(tmp_path):
    plan = two_arm_plan()
    path = export_trajectory(plan, tmp_path / "plan.json")
    doc = json.loads(path.read_text())
    assert doc["format"] == FORMAT and doc["frame"] == "world" and doc["units"]["position"] == "m"
    left = doc["arms"]["left"]
    assert left["joint_names"] == ["x", "y", "z"]
    assert set(left["points"][0]) == {"time_from_start", "positions", "velocities", "accelerations"}
    back = load_trajectory(path)
    assert back.arms == plan.arms and back.dt == plan.dt and back.events == plan.events
    for arm in plan.arms:
        np.testing.assert_array_equal(back.trajectories[arm].positions, plan.trajectories[arm].positions)
        np.testing.assert_array_equal(back.trajectories[arm].velocities, plan.trajectories[arm].velocities)


def test_export_replaces_atomically_and_leaves_no_temporary_files(tmp_path):
    target = tmp_path / "plan.json"
    target.write_text("old")
    export_trajectory(two_arm_plan(), target)
    assert os.listdir(tmp_path) == ["plan.json"]
    assert load_trajectory(target).duration > 0


def broken(tmp_path, edit) -> str:
    doc = json.loads(export_trajectory(two_arm_plan(), tmp_path / "ok.json").read_text())
    edit(doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    return str(path)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d.update(format="other/1"), "format"),
        (lambda d: d["arms"]["left"]["points"][3].pop("velocities"), r"arms.left.points\[3\].velocities"),
        (lambda d: d["arms"]["left"]["points"][2].update(time_from_start=0.0), "increase strictly"),
        (lambda d: d["arms"]["right"]["points"].pop(), "share one clock"),
        (lambda d: d["gripper_events"][0].update(action="squeeze"), r"gripper_events\[0\]"),
        (lambda d: d["units"].update(position="cm"), "units"),
    ],
)
def test_loader_names_what_is_wrong(tmp_path, edit, message):
    with pytest.raises(TrajectoryFileError, match=message):
        load_trajectory(broken(tmp_path, edit))
