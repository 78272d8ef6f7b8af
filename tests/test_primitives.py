"""Primitive expansion: waypoints computed from grounded keypoints follow each primitive's heuristic."""

from __future__ import annotations

import numpy as np
import pytest
from scenes import TOWEL

from clasp_cli.dsl.models import Step
from clasp_cli.dsl.plan_text import parse_plan_text
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.dsl.scene import BoxSpec, HangerSpec, SceneSpec
from clasp_cli.primitives import ArmState, ExpandContext, GripperOp, Grounding, Motion, PrimitiveError, Settle
from clasp_cli.primitives.registry import expand_step


def expand_plan(text: str, scene: SceneSpec | None = None):
    plan = parse_plan_text(text)
    grounding = Grounding({k: np.array(v) for k, v in TOWEL.items()}, scene or SceneSpec())
    state = ArmState()
    library = default_primitives()
    phases = [expand_step(s, ExpandContext(library[s.primitive], grounding, state)) for s in plan.steps]
    return phases, state


def test_grasp_descends_closes_and_lifts_with_uncrossed_arms():
    (phases,), state = expand_plan('garment towel\ngrasp("top right", "top left")\n')
    approach, close_a, close_b, lift = phases
    assert isinstance(approach, Motion) and isinstance(lift, Motion)
    closes = {op.arm: op for op in (close_a, close_b)}
    assert all(isinstance(op, GripperOp) and op.action == "close" for op in closes.values())
    assert closes["left"].point[0] < closes["right"].point[0]  # left arm takes the point further left
    np.testing.assert_allclose(closes["left"].point[:2], TOWEL["top left"][:2])
    for arm, wp in approach.waypoints.items():
        np.testing.assert_allclose(wp[-1], closes[arm].point)
        assert wp[-2][2] > wp[-1][2] and np.allclose(wp[-2][:2], wp[-1][:2])  # straight down at the end
    lift_height = default_primitives()["grasp"].param("lift_height")
    for arm, wp in lift.waypoints.items():
        assert wp[-1][2] == pytest.approx(closes[arm].point[2] + lift_height)
    assert state.held == {"right": "top right", "left": "top left"}
    assert list(state.held) == ["right", "left"]  # in grasp order: moveto targets match it


def test_two_points_one_behind_the_other_are_taken_so_the_grippers_ways_do_not_cross():
    # the left gripper waits at the back, the right at the front; the points lie one behind the other
    # with the back one a hair to the right, so x order alone would send the grippers through each other
    points = {"top right": np.array([0.201, 0.2, 0.003]), "bottom right": np.array([0.2, -0.25, 0.003])}
    grounding = Grounding(points, SceneSpec())
    state = ArmState(positions={"left": np.array([0.05, 0.2, 0.1]), "right": np.array([0.05, -0.25, 0.1])})
    step = parse_plan_text('garment towel\ngrasp("top right", "bottom right")\n').steps[0]
    expand_step(step, ExpandContext(default_primitives()["grasp"], grounding, state))
    assert state.held == {"left": "top right", "right": "bottom right"}


def test_two_points_one_behind_the_other_go_to_the_nearer_hands_even_where_the_ways_would_not_cross():
    # the hands parked at either side after the T-shirt's first third: the x order (a 1 mm tie) sent the
    # left arm 55 cm across to the front point past the right hand beside it, the right arm to the back
    points = {"top right": np.array([0.196, 0.222, 0.003]), "bottom right": np.array([0.195, -0.255, 0.003])}
    grounding = Grounding(points, SceneSpec())
    state = ArmState(
        positions={"left": np.array([-0.085, 0.222, 0.1]), "right": np.array([0.215, -0.255, 0.1])}
    )
    step = parse_plan_text('garment towel\ngrasp("top right", "bottom right")\n').steps[0]
    expand_step(step, ExpandContext(default_primitives()["grasp"], grounding, state))
    assert state.held == {"left": "top right", "right": "bottom right"}


def test_points_side_by_side_keep_the_x_order():
    points = {"top left": np.array([-0.2, 0.2, 0.003]), "top right": np.array([0.2, 0.2, 0.003])}
    grounding = Grounding(points, SceneSpec())
    state = ArmState()  # both at home, in front of the garment
    step = parse_plan_text('garment towel\ngrasp("top right", "top left")\n').steps[0]
    expand_step(step, ExpandContext(default_primitives()["grasp"], grounding, state))
    assert state.held == {"right": "top right", "left": "top left"}


def test_fold_lays_each_held_point_over_its_target_along_an_arc():
    phases, state = expand_plan(
        'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\nrelease()\n'
    )
    (carry,) = phases[1]
    place = default_primitives()["moveto"].param("place_height")
    ends = {arm: wp[-1] for arm, wp in carry.waypoints.items()}
    np.testing.assert_allclose(ends["left"][:2], TOWEL["top right"][:2])
    np.testing.assert_allclose(ends["right"][:2], TOWEL["bottom right"][:2])
    assert ends["left"][2] == pytest.approx(0.003 + place)
    assert all(wp[:, 2].max() > 0.15 for wp in carry.waypoints.values())  # arcs rise above the cloth
    release = phases[2]
    assert [type(p) for p in release] == [GripperOp, GripperOp, Motion, Settle]
    assert state.held == {}


def test_a_released_hand_lifts_off_and_then_parks_at_its_own_side():
    phases, state = expand_plan(
        'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\nrelease()\n'
    )
    spec = default_primitives()["release"]
    retreat = next(p for p in phases[2] if isinstance(p, Motion))
    for arm, side in (("left", -1.0), ("right", 1.0)):
        start, up, parked = retreat.waypoints[arm]
        assert up[2] - start[2] == pytest.approx(spec.param("retreat_height"))  # straight up first
        np.testing.assert_allclose(up[:2], start[:2])
        assert (parked[0] - up[0]) * side == pytest.approx(spec.param("park_distance"))  # then out
        np.testing.assert_allclose(state.positions[arm], parked)


def test_between_target_interpolates():
    phases, _ = expand_plan(
        'garment towel\ngrasp("top left")\nmoveto(between("top left", "top right", 0.25))\n'
    )
    (carry,) = phases[1]
    (wp,) = carry.waypoints.values()
    np.testing.assert_allclose(wp[-1][:2], [-0.1, 0.2])


def test_hanger_path_crosses_the_bar_and_drapes_on_the_far_side():
    hanger = HangerSpec(position=(0.0, 0.42, 0.40), length=0.8)
    phases, _ = expand_plan(
        'garment towel\ngrasp("top left", "top right")\nmoveto(hanger)\n', SceneSpec(hanger=hanger)
    )
    (motion,) = phases[1]
    for wp in motion.waypoints.values():
        assert wp[:, 2].max() > 0.41  # above the bar
        assert wp[-1][1] > 0.42  # ends beyond it
        assert wp[-1][2] < 0.40  # and below its top: the garment hangs over the bar


def _carried(points: dict[str, np.ndarray], scene: SceneSpec, receptacle: str):
    """The moveto(receptacle) motion after grasping the two top corners of `points`, and moveto's spec."""
    grounding = Grounding(points, scene)
    state, library = ArmState(), default_primitives()
    for line in ('grasp("top left", "top right")', f"moveto({receptacle})"):
        step = parse_plan_text(f"garment towel\n{line}\n").steps[0]
        phases = expand_step(step, ExpandContext(library[step.primitive], grounding, state))
    (motion,) = phases
    return motion, library["moveto"]


def test_a_long_garment_is_carried_further_beyond_the_bar_and_crosses_no_higher_than_the_arms_reach():
    # trousers 0.71 m long held by the hems at y 0.2, a bar at 0.55 m: crossing with the bar at its middle
    # would ask over 1 m; it crosses at max_carry_height and is carried beyond the bar by the ratio
    hanger = HangerSpec(position=(0.0, 0.42, 0.55), length=0.8)
    points = {"top left": np.array([-0.19, 0.2, 0.003]), "top right": np.array([0.19, 0.2, 0.003])}
    points |= {"bottom left": np.array([-0.19, -0.51, 0.003]), "bottom right": np.array([0.19, -0.51, 0.003])}
    motion, spec = _carried(points, SceneSpec(hanger=hanger), "hanger")
    hanging = 0.71 * spec.param("hang_stretch")
    for wp in motion.waypoints.values():
        start, up, near, over, down = wp
        assert over[2] == pytest.approx(spec.param("max_carry_height"))
        assert over[1] - 0.42 == pytest.approx(spec.param("hang_clearance_ratio") * hanging)
        assert over[1] - 0.42 > spec.param("hang_clearance")
        np.testing.assert_allclose(down[:2], over[:2])  # then straight down the far side


def test_box_path_ends_low_inside_the_box():
    box = BoxSpec(position=(0.85, 0.0), inner_size=(0.5, 0.5), wall_height=0.1)
    phases, _ = expand_plan(
        'garment towel\ngrasp("top left", "top right")\nmoveto(box)\n', SceneSpec(box=box)
    )
    (motion,) = phases[1]
    for wp in motion.waypoints.values():
        end = wp[-1]
        assert 0.85 - 0.25 < end[0] < 0.85 + 0.25 and -0.25 < end[1] < 0.25
        assert end[2] < 0.1
        assert wp[:, 2].max() > 0.4  # lifted so the garment hangs free before lowering


def test_a_garment_too_long_to_clear_the_box_walls_is_carried_only_as_high_as_the_arms_reach():
    # a 1 m long sheet held by one edge would hang 1.25 m: clearing the walls asks 1.4 m, over the
    # workspace's top; it goes as high as max_carry_height instead of failing outside the workspace
    box = BoxSpec(position=(0.0, 0.78), inner_size=(0.55, 0.78), wall_height=0.1)
    points = {"top left": np.array([-0.2, 0.3, 0.003]), "top right": np.array([0.2, 0.3, 0.003])}
    points |= {"bottom left": np.array([-0.2, -0.7, 0.003]), "bottom right": np.array([0.2, -0.7, 0.003])}
    motion, spec = _carried(points, SceneSpec(box=box), "box")
    reach = spec.param("max_carry_height")
    assert reach < 1.0  # under the simulated workspace's top
    for wp in motion.waypoints.values():
        assert wp[:, 2].max() == pytest.approx(reach)


def test_the_hanging_end_is_carried_clear_of_the_walls_and_laid_down_well_inside_the_near_wall():
    # a 0.47 m towel held by its far edge, carried into a box 0.58 m deep that lies beyond it (+y)
    box = BoxSpec(position=(0.0, 0.62), inner_size=(0.62, 0.58), wall_height=0.1)
    points = {"top left": np.array([-0.27, 0.2, 0.003]), "top right": np.array([0.27, 0.2, 0.003])}
    points |= {"bottom left": np.array([-0.27, -0.27, 0.003]), "bottom right": np.array([0.27, -0.27, 0.003])}
    motion, spec = _carried(points, SceneSpec(box=box), "box")
    near_wall, far_wall = 0.62 - 0.29, 0.62 + 0.29
    hanging = 0.47 * spec.param("hang_stretch")
    for wp in motion.waypoints.values():
        start, lifted_up, over, down, rest = wp
        # the hanging end passes the walls with the clearance to spare
        assert over[2] - hanging >= box.wall_height + spec.param("box_wall_clearance") - 1e-9
        assert lifted_up[2] == pytest.approx(over[2])
        # it is lowered straight down at least the near margin inside the near wall ...
        np.testing.assert_allclose(down[:2], over[:2])
        assert down[1] - near_wall >= spec.param("box_near_margin") - 1e-9
        # ... and laid towards the far wall, the held edge short of it by the far margin
        assert rest[1] > down[1] and far_wall - rest[1] >= spec.param("box_far_margin") - 1e-9
        assert rest[2] < box.wall_height


def test_a_garment_that_fits_the_box_is_laid_centred_in_it():
    box = BoxSpec(position=(0.0, 0.78), inner_size=(0.55, 0.78), wall_height=0.1)
    points = {"top left": np.array([-0.2, 0.2, 0.003]), "top right": np.array([0.2, 0.2, 0.003])}
    points |= {"bottom left": np.array([-0.2, -0.2, 0.003]), "bottom right": np.array([0.2, -0.2, 0.003])}
    motion, _ = _carried(points, SceneSpec(box=box), "box")
    for wp in motion.waypoints.values():
        assert (wp[3][1] + wp[4][1]) / 2 == pytest.approx(0.78)  # 0.4 m laid from y 0.58 to 0.98


def test_pull_stretches_by_the_ratio():
    phases, state = expand_plan('garment towel\ngrasp("left middle", "right middle")\npull()\n')
    before = np.linalg.norm(np.subtract(TOWEL["right middle"], TOWEL["left middle"])[:2])
    after = np.linalg.norm((state.positions["right"] - state.positions["left"])[:2])
    assert after == pytest.approx(before * 1.10)


def test_rotate_turns_about_the_centre():
    phases, state = expand_plan('garment towel\ngrasp("left middle", "right middle")\nrotate(90)\n')
    left, right = state.positions["left"], state.positions["right"]
    np.testing.assert_allclose(left[:2], [0.0, -0.2], atol=1e-9)
    np.testing.assert_allclose(right[:2], [0.0, 0.2], atol=1e-9)
    (motion,) = phases[1]
    assert len(motion.waypoints["left"]) >= 7  # at most 15 degrees apart


def test_press_at_points_goes_down_by_the_press_depth():
    (phases,), _ = expand_plan('garment towel\npress("center")\n')
    presses = [p for p in phases if isinstance(p, Motion) and p.label == "press"]
    (press,) = presses
    (wp,) = press.waypoints.values()
    assert wp[0][2] - wp[-1][2] == pytest.approx(0.01)


def test_unimplemented_primitive_is_a_clear_error():
    grounding = Grounding({}, SceneSpec())
    ctx = ExpandContext(default_primitives()["grasp"], grounding, ArmState())
    with pytest.raises(PrimitiveError, match="no implementation"):
        expand_step(Step(primitive="fling"), ctx)


def test_missing_keypoint_is_a_clear_error():
    grounding = Grounding({}, SceneSpec())
    plan = parse_plan_text('garment towel\ngrasp("top left")\n')
    with pytest.raises(PrimitiveError, match="not available"):
        expand_step(plan.steps[0], ExpandContext(default_primitives()["grasp"], grounding, ArmState()))
