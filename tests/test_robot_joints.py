"""Two real arms (pybullet_data's Franka Panda) in joint space: reach, joint limits at every sample,
the tool on the Cartesian path, and located refusals of what the arms cannot do."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from clasp_cli.motion import MotionLimits
from clasp_cli.robot.joint_space import MAX_TRACKING_ERROR_M, RobotMotionError, to_joint_space
from clasp_cli.robot.reach import example_chunks
from clasp_cli.robot.transforms import apply
from clasp_cli.robot.workspace import Workspace

# What the built-in workspace's arms play on both instances benchmarks/robot_reach.py tries (docs/robot.md,
# "What two Pandas beside the table reach"); the other five tasks are refused on one or both.
REACHABLE_FAST = ("fold-towel-bottom-to-top", "flatten-towel", "hang-towel", "place-towel")
# The shipped tasks the built-in arms refuse on one or both of those instances (benchmarks/robot_reach.py
# says why: the arms would meet over the table's middle, or a held wrist would have to turn round).
# Every other shipped task, a new one included, must be playable.
REFUSED: frozenset[str] = frozenset()  # every shipped task plays (docs/bench.md, "Robot reach")


def _playable_tasks() -> list[str]:
    from clasp_cli.dsl.task_library import default_tasks

    return [task_id for task_id in default_tasks().ids() if task_id not in REFUSED]


def solve(task_id: str, variant: int, workspace: Workspace | None = None, seed: int | None = None):
    from clasp_cli.dsl.task_library import default_tasks

    workspace = workspace or Workspace()
    chunks, labels = example_chunks(default_tasks()[task_id], workspace, variant, seed)
    with workspace.dual_arm() as arms:
        plan = to_joint_space(chunks, labels, arms, workspace.base_from_table(), MotionLimits.uniform())
        return chunks, plan, arms.arms


def _check_reach(task_ids, splits=("train",)):
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.garments import variants

    library = default_tasks()
    for task_id in task_ids:
        for split in splits:  # the first instance of each split, as benchmarks/robot_reach.py tries
            variant = int(variants(library[task_id].task.garment, split)[0])
            _, plan, _ = solve(task_id, variant)
            assert plan.tracking_error_m < 2e-3 and plan.min_clearance_m >= 0.01, (task_id, variant)


def test_the_built_in_arms_play_a_fold_a_flattening_a_hanging_and_a_placing():
    _check_reach(REACHABLE_FAST)


def test_a_garment_laid_off_the_canonical_pose_is_played_where_it_lies():
    canonical, _, _ = solve("place-towel", 0)
    laid, plan, _ = solve("place-towel", 0, seed=3)  # the flat start of seed 3: shifted and turned
    assert plan.tracking_error_m < 2e-3 and plan.min_clearance_m >= 0.01
    reach = {arm: t.positions[-1] for arm, t in canonical[0].trajectories.items()}  # at the first grasp
    laid_reach = {arm: t.positions[-1] for arm, t in laid[0].trajectories.items()}
    assert any(np.linalg.norm(reach[arm] - laid_reach[arm]) > 0.01 for arm in reach)


@pytest.mark.slow
def test_the_built_in_arms_play_every_shipped_task_but_the_refused_ones():
    _check_reach(_playable_tasks(), splits=("train", "test"))


def test_joint_velocities_and_accelerations_stay_within_the_limits_at_every_sample():
    chunks, plan, descs = solve("fold-towel-bottom-to-top", 0)
    for arm, traj in plan.trajectories.items():
        v_max, a_max = np.array(descs[arm].v_max), np.array(descs[arm].a_max)
        assert np.all(np.abs(traj.velocities) <= v_max + 1e-9)
        # finite differences of the 1/120 s samples a controller gets, not just the solver's own numbers
        v = np.diff(traj.positions, axis=0) / plan.dt
        a = np.diff(v, axis=0) / plan.dt
        assert np.all(np.abs(v) <= v_max * 1.001)
        assert np.all(np.abs(a) <= a_max * 1.02)


def test_the_tool_is_where_the_cartesian_plan_puts_it_at_every_gripper_command():
    from clasp_cli.motion import ArmPlan

    chunks, plan, _ = solve("fold-towel-bottom-to-top", 0)
    cartesian = ArmPlan.concat(chunks)
    workspace = Workspace()
    assert [(e.arm, e.action) for e in plan.events] == [(e.arm, e.action) for e in cartesian.events]
    with workspace.dual_arm() as arms:
        for joint_event, event in zip(plan.events, cartesian.events, strict=True):
            traj = plan.trajectories[event.arm]
            k = int(round(joint_event.time / plan.dt))
            at, rotation = arms.fk(event.arm, traj.positions[min(k, len(traj.times) - 1)])
            expected = apply(workspace.base_from_table(), np.array(event.point))
            assert np.linalg.norm(at - expected) < 2e-3
            assert rotation[2, 2] < -0.999  # pointing straight down


def test_a_step_the_arms_cannot_reach_is_refused_with_its_place_in_the_plan():
    far = Workspace.model_validate(
        {
            "arms": {
                "left": {"base": {"translation": [-1.6, 0, 0]}},
                "right": {"base": {"translation": [1.6, 0, 0]}},
            }
        }
    )
    with pytest.raises(
        RobotMotionError, match=r'step 1 \(grasp\("top left", "bottom left"\)\).*cannot reach'
    ):
        solve("fold-towel", 0, far)


def test_arms_that_would_collide_are_refused():
    # the two grippers 3 cm apart: the hands cannot both be there
    from clasp_cli.dsl.plan_text import parse_plan_text
    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.execution import Executor
    from clasp_cli.primitives import ArmState, ExpandContext, Grounding, expand_step
    from clasp_cli.robot.recorder import RecordingRobot
    from clasp_cli.sim.camera import Camera

    workspace = Workspace()
    points = {"top left": np.array([-0.015, 0.0, 0.003]), "top right": np.array([0.015, 0.0, 0.003])}
    robot = RecordingRobot.for_garment("towel", 1 / 120, Camera())
    executor = Executor(robot)
    grounding = Grounding(points, workspace.scene())
    state = ArmState(positions=robot.gripper_positions())
    step = parse_plan_text('garment towel\ngrasp("top left", "top right")\n').steps[0]
    executor.play(expand_step(step, ExpandContext(default_primitives()["grasp"], grounding, state)))
    with workspace.dual_arm() as arms, pytest.raises(RobotMotionError, match="collide"):
        to_joint_space(
            executor.record, ["step 1"] * len(executor.record), arms, np.eye(4), MotionLimits.uniform()
        )


# ----- the tool's lean --------------------------------------------------------------------------------
def _tilt(rotation: np.ndarray) -> float:
    """Degrees between a lean (applied to a straight-down tool) and straight down."""
    down = rotation @ np.array([0.0, 0.0, -1.0])
    return float(np.degrees(np.arccos(np.clip(-down[2], -1.0, 1.0))))


def test_a_tool_near_the_middle_of_its_arms_reach_points_straight_down():
    with Workspace().dual_arm() as arms:
        # 40 cm in front of the left arm's base, on the table: comfortable
        assert np.allclose(
            arms.lean("left", np.array([-0.15, 0.0, 0.01]), np.array([0.0, 0.0, 1.0])), np.eye(3)
        )


def test_near_the_edge_of_reach_the_fingers_lean_outward_more_the_farther_and_never_past_the_limit():
    up = np.array([0.0, 0.0, 1.0])
    with Workspace().dual_arm() as arms:
        # on the table: up to the table's 45 degrees
        tilts = [_tilt(arms.lean("left", np.array([-0.55 + r, 0.2, 0.6]), up)) for r in (0.2, 0.4, 0.5, 0.7)]
        assert tilts[0] == 0.0 < tilts[1] < tilts[2] < tilts[3] <= 45.0 + 1e-6, tilts
        # far across, lifted: up to 85 degrees; a point as far on the table gets at most 45
        assert 45.0 < _tilt(arms.lean("left", np.array([0.4, 0.2, 0.9]), up, height=0.9)) <= 85.0 + 1e-6
        assert _tilt(arms.lean("left", np.array([0.4, 0.2, 0.01]), up, height=0.01)) <= 45.0 + 1e-6
        lean = arms.lean("left", np.array([-0.1, 0.2, 0.8]), up, height=0.8)
        fingers = lean @ np.array([0.0, 0.0, -1.0])
        assert fingers[0] > 0.0  # away from the left arm (at x = -0.5): the wrist comes back toward it
        # continuous: a millimetre further, a fraction of a degree more
        a, b = (_tilt(arms.lean("left", np.array([x, 0.2, 0.6]), up)) for x in (-0.1, -0.099))
        assert abs(a - b) < 0.5
    with Workspace(max_tool_tilt_deg=0, max_lifted_tilt_deg=0).dual_arm() as arms:
        assert np.allclose(arms.lean("left", np.array([-0.1, 0.2, 0.8]), up, height=0.8), np.eye(3))


def test_a_high_far_lift_is_reachable_only_with_the_lean():
    from clasp_cli.robot.formats import tool_rotation

    target, up = np.array([-0.2, 0.42, 0.85]), np.array([0.0, 0.0, 1.0])  # over the hanger bar
    with Workspace(max_tool_tilt_deg=0, max_lifted_tilt_deg=0).dual_arm() as arms:
        assert not arms.ik("left", target, tool_rotation(0.0)).ok
    with Workspace().dual_arm() as arms:
        lean = arms.lean("left", target, up, height=float(target[2]))
        assert arms.ik("left", target, lean @ tool_rotation(0.0)).ok


def test_two_hands_close_together_lean_apart_so_their_hands_clear():
    up = np.array([0.0, 0.0, 1.0])
    left, right = np.array([0.0, 0.0, 0.05]), np.array([0.12, 0.0, 0.05])
    with Workspace().dual_arm() as arms:
        lean = arms.lean("left", left, up, other=right)
        fingers = lean @ np.array([0.0, 0.0, -1.0])
        assert fingers[0] > 0.0  # the fingertips toward the other gripper, the hand above away from it
        assert 0.0 < _tilt(lean) <= 25.0
        far = arms.lean("left", left, up, other=np.array([0.4, 0.0, 0.05]))
        assert np.allclose(far, np.eye(3))


def test_a_fold_whose_second_grasp_closes_two_hands_17_cm_apart_is_played():
    # fold-towel-twice's step 4 grasps "bottom middle" and "bottom right" of the folded towel: straight
    # down and turned late, the hands met above the fingers (links -0.9 cm apart)
    _check_reach(("fold-towel-twice",))


def test_a_free_gripper_is_turned_to_its_grasp_yaw_by_the_middle_of_its_travel():
    from clasp_cli.robot.formats import _fill_free

    yaw = np.array([0.0, np.nan, np.nan, np.nan, np.nan, np.nan, np.nan, np.nan, 1.0])
    filled = _fill_free(yaw)
    assert filled[0] == 0.0 and filled[-1] == 1.0
    assert np.all(np.diff(filled) >= 0.0)
    assert filled[4] == 1.0 and 0.0 < filled[2] < 1.0  # turned by the middle, held after


def test_a_free_hand_turns_only_once_the_grippers_are_apart():
    """Two hands that let go of one edge 18 cm apart and turned at once met (fold-towel-three-times)."""
    from clasp_cli.robot.formats import _fill_free

    yaw = np.array([0.0, *[np.nan] * 9, 1.0])
    clear = np.array([False] * 5 + [True] * 6)  # apart from sample 5 on
    filled = _fill_free(yaw, clear)
    assert np.all(filled[:5] == 0.0)  # still side by side: no turn
    assert 0.0 < filled[6] < 1.0 and filled[8] == 1.0  # then turned half way from there to the grasp
    assert np.array_equal(_fill_free(yaw, np.ones(11, dtype=bool)), _fill_free(yaw))  # apart all along


@pytest.mark.slow
def test_the_two_plans_whose_hands_met_are_played():
    """fold-towel-three-times (hands turning side by side after the second fold) and fold-tshirt-storage
    (the second sleeve carried under the hand that had laid the first): refused until the release parked
    the free hand at its own side and the hands turned only once apart."""
    _check_reach(("fold-towel-three-times", "fold-tshirt-storage"))


def test_close_in_front_of_its_base_the_fingers_lean_inward():
    up = np.array([0.0, 0.0, 1.0])
    with Workspace().dual_arm() as arms:
        lean = arms.lean("left", np.array([-0.4, 0.05, 0.15]), up, height=0.15)
        fingers = lean @ np.array([0.0, 0.0, -1.0])
        assert fingers[0] < 0.0 and _tilt(lean) <= 45.0 + 1e-6  # toward the base at x = -0.55


def test_a_free_hand_takes_the_half_turn_that_leaves_its_wrist_room_for_the_held_move():
    # the trousers carried into the box turn the held edge further than the wrist's range allowed from
    # the half turn the hand happened to arrive with (7 mm off the path, a posture change mid-move)
    from clasp_cli.garments import variants

    _, plan, _ = solve("place-trousers", int(variants("trousers", "test")[0]))
    assert plan.tracking_error_m < 2e-3


def test_a_free_hand_turns_for_the_whole_held_move_after_its_grasp():
    """fold-tshirt, test instance: carried to the shoulders, the right arm's base swings round beneath
    the held wrist and turns it 1.45 rad; the half turn nearest mid-range at the grasp left too little of
    the range. Judged with the held move in view, the hand grasps turned the other way and plays it."""
    from clasp_cli.garments import variants

    _, plan, _ = solve("fold-tshirt", int(variants("tshirt", "test")[0]))
    assert plan.tracking_error_m < 2e-3


def test_a_held_wrist_that_would_have_to_turn_round_is_refused_saying_so(monkeypatch):
    # the same move with the hand's half turn chosen without looking ahead (as before the look-ahead)
    from clasp_cli.garments import variants
    from clasp_cli.robot import joint_space

    monkeypatch.setattr(joint_space, "_next_hold", lambda held, at: None)
    with pytest.raises(RobotMotionError, match=r"step 2 .*wrist would have to turn half round"):
        solve("fold-tshirt", int(variants("tshirt", "test")[0]))


def test_elbows_closing_in_swing_apart_with_the_tools_where_they_were():
    """fold-shorts, first instance: both grippers carry one side of the shorts across, 30 cm apart one
    behind the other, and the arms' links came 0.8 cm apart; swung apart in the null space of the tool
    poses they clear, and the tools stay on the Cartesian path."""
    from clasp_cli.garments import variants

    _, plan, _ = solve("fold-shorts", int(variants("shorts", "train")[0]))
    assert plan.min_clearance_m >= 0.01 and plan.tracking_error_m < 2e-3


def test_parting_keeps_both_tool_poses_and_widens_the_gap():
    up = np.array([0.0, 0.0, 1.0])
    with Workspace().dual_arm() as arms:
        down = np.diag([1.0, -1.0, -1.0])  # fingers pointing down
        q = {}
        for arm, x in (("left", -0.05), ("right", 0.05)):
            target = np.array([x, 0.25, 0.15])
            solution = arms.ik(arm, target, arms.lean(arm, target, up) @ down)
            assert solution.ok
            q[arm] = solution.q
        before = arms.clearance(q, within=0.15)
        poses = {arm: arms.fk(arm, q[arm]) for arm in q}
        parted, gap = arms.part(q)
        assert gap == arms.clearance(parted, within=0.15) >= before
        for arm in q:
            at, rot = arms.fk(arm, parted[arm])
            turned = np.arccos(np.clip((np.trace(rot.T @ poses[arm][1]) - 1.0) / 2.0, -1.0, 1.0))
            assert np.linalg.norm(at - poses[arm][0]) < 5e-4 and turned < 0.01  # the IK's own tolerances


def _played_motion(name: str):
    """A simulated episode's recorded motion (chunks, labels), saved in tests/data/NAME-motion.npz."""
    from clasp_cli.motion import ArmPlan, GripperEvent, Trajectory

    data = np.load(Path(__file__).parent / "data" / f"{name}-motion.npz")
    dt, chunks = float(data["dt"]), []
    for i in range(len([k for k in data.files if k.endswith("_events")])):
        trajectories = {}
        for arm in ("left", "right"):
            positions = data[f"c{i}_{arm}_pos"]
            times = np.arange(len(positions)) * dt
            trajectories[arm] = Trajectory(times, positions, data[f"c{i}_{arm}_vel"])
        events = tuple(GripperEvent(float(t), ("left", "right")[int(a)], ("close", "open")[int(c)], (x, y, z))
                       for t, a, c, x, y, z in data[f"c{i}_events"])  # fmt: skip
        chunks.append(ArmPlan(dt, trajectories, events))
    return chunks, [str(label) for label in data["labels"]]


def _solve_without_and_with_backtracking(monkeypatch, name: str, refusal: str):
    from clasp_cli.robot import joint_space

    chunks, labels = _played_motion(name)
    ws = Workspace()
    with ws.dual_arm() as arms:
        monkeypatch.setattr(joint_space, "MAX_BACKTRACKS", 0)
        with pytest.raises(RobotMotionError, match=refusal):
            to_joint_space(chunks, labels, arms, ws.base_from_table(), MotionLimits.uniform())
        monkeypatch.undo()
        return to_joint_space(chunks, labels, arms, ws.base_from_table(), MotionLimits.uniform())


def test_a_half_turn_chosen_before_a_grasp_that_fails_the_held_move_is_taken_the_other_way(monkeypatch):
    # `clasp run "fold the T-shirt"` with the detector (seed 0, PyBullet): the right shoulder detected 26 cm
    # out, in front of the right arm's base. Judged a few points ahead, the right hand's half turn looked
    # fine both ways, and the one kept ran its wrist out of range on the way to the shoulders
    plan = _solve_without_and_with_backtracking(
        monkeypatch, "detected-tshirt-fold", r"moveto.*right arm.*wrist would have to turn half round"
    )
    assert plan.tracking_error_m <= MAX_TRACKING_ERROR_M
    assert [(e.arm, e.action) for e in plan.events] == [("left", "close"), ("right", "close"),
                                                        ("left", "open"), ("right", "open")]  # fmt: skip


def test_arms_that_would_meet_go_back_to_a_half_turn_choice_too(monkeypatch):
    # fold-shorts (MuJoCo, seed 1, oracle keypoints): both hands carry the left side onto the right one
    plan = _solve_without_and_with_backtracking(monkeypatch, "fold-shorts", r"moveto.*the arms would collide")
    assert plan.min_clearance_m >= 0.01 and plan.tracking_error_m <= MAX_TRACKING_ERROR_M
