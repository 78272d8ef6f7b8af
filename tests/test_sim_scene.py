"""ClothScene physics: settling, grasps, hanger and box contact, determinism, the stability guard.

Small coarse meshes (40 mm spacing, 60-160 nodes, dt 1/120) keep each test to a few seconds; the default
25 mm meshes exercise the same code (benchmarks/sim_speed.py, `clasp sim render`).
"""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.dsl.scene import BoxSpec, HangerSpec, SceneSpec
from clasp_cli.garments import make_garment
from clasp_cli.sim import ClothParams, choose_dt

COARSE = 0.04


@pytest.fixture(scope="module")
def towel():
    return make_garment("towel", 0, resolution=COARSE)  # 0.37 m x 0.29 m


def _lift_path(start: np.ndarray, height: float, steps: int) -> np.ndarray:
    t = np.linspace(0.0, 1.0, steps + 1)[1:, None]
    return start + t * np.array([0.0, 0.0, height])


def test_coarse_meshes_get_the_large_step_and_fine_ones_a_smaller_one(towel):
    assert choose_dt(ClothParams(), towel.area, towel.num_nodes) == pytest.approx(1 / 120)
    fine = make_garment("towel", 0, resolution=0.018)
    assert choose_dt(ClothParams(), fine.area, fine.num_nodes) == pytest.approx(1 / 240)


def test_flat_towel_dropped_on_the_table_settles_without_exploding(make_scene, towel):
    with make_scene(None, towel, "flat", seed=0) as scene:
        start = scene.node_positions()
        assert np.allclose(start[:, 2], scene.rest_height)
        scene.set_node_positions(start + [0.0, 0.0, 0.05])
        spent = scene.settle(max_seconds=2.0)
        nodes = scene.node_positions()
        assert scene.status.ok, scene.status.reason
        assert 0.1 < spent < 2.0, "it falls, then comes to rest before the limit"
        assert nodes[:, 2].min() > -0.002 and nodes[:, 2].max() < 0.01
        assert np.abs(nodes[:, :2] - start[:, :2]).max() < 0.02, "lands where it was dropped"
        assert scene.keypoints_3d()["center"] == pytest.approx(nodes[towel.keypoint_vertices["center"]])


def test_a_calm_settle_lasts_at_least_its_hold(make_scene, towel):
    with make_scene(None, towel, "flat", seed=0) as scene:
        scene.settle(max_seconds=2.0)
        at_rest = scene.settle(max_seconds=1.0)
        held = scene.settle(max_seconds=1.0, calm_hold=0.2)
        capped = scene.settle(max_seconds=0.1, calm_hold=0.5)
        assert scene.status.ok, scene.status.reason
    assert at_rest < 0.1, "a cloth at rest is calm at once (after the engine's own short hold)"
    assert 0.2 - scene.dt <= held < 0.3
    assert capped == pytest.approx(0.1, abs=scene.dt), "never longer than asked"


def test_grasp_lift_release_moves_the_held_corner_and_lets_it_fall(make_scene, towel):
    with make_scene(None, towel, "flat", seed=0) as scene:
        corner = scene.keypoints_3d()["top left"]
        far = towel.keypoint_vertices["bottom right"]
        result = scene.grasp("left", corner, radius=0.045)
        assert result.ok and result.nodes[0] == towel.keypoint_vertices["top left"]
        assert len(result.nodes) > 1 and scene.gripper_state()["left"].nodes == tuple(result.nodes)
        scene.follow({"left": _lift_path(corner, 0.2, 60)})
        scene.step(30)
        nodes = scene.node_positions()
        assert scene.status.ok, scene.status.reason
        assert nodes[result.nodes[0], 2] == pytest.approx(corner[2] + 0.2, abs=0.005)
        assert np.allclose(scene.gripper_positions()["left"], corner + [0, 0, 0.2])
        assert nodes[far, 2] < 0.01, "the opposite corner still lies on the table"
        assert scene.release("left") == result.nodes and scene.gripper_state()["left"].nodes == ()
        scene.step(60)
        assert scene.node_positions()[result.nodes[0], 2] < 0.02, "released: it fell back"
        assert scene.status.ok


def test_grasp_with_no_cloth_in_reach_fails_with_a_reason(make_scene, towel):
    with make_scene(None, towel) as scene:
        missed = scene.grasp("right", (0.4, 0.4, 0.003), radius=0.02)
        assert not missed.ok and "no cloth within 2.0 cm" in missed.reason and missed.nodes == []
        outside = scene.grasp("right", (0.0, 0.0, -0.5), radius=0.02)
        assert not outside.ok and "workspace" in outside.reason
        assert scene.status.ok and scene.gripper_state()["right"].nodes == ()
        first_node = scene.node_positions()[0]
        assert scene.grasp("left", first_node + [0, 0, 0.003], 0.02).ok
        again = scene.grasp("left", first_node, 0.02)
        assert not again.ok and "already holds" in again.reason
        with pytest.raises(ValueError, match="unknown arm"):
            scene.grasp("middle", (0, 0, 0), 0.02)


def test_the_two_arms_never_hold_the_same_node(make_scene, towel):
    with make_scene(None, towel) as scene:
        point = scene.keypoints_3d()["center"]
        left = scene.grasp("left", point, 0.05)
        right = scene.grasp("right", point, 0.09)
        assert left.ok and right.ok and not set(left.nodes) & set(right.nodes)


def test_cloth_dropped_over_the_hanger_drapes_over_the_bar(make_scene, towel):
    bar = HangerSpec(position=(0.0, 0.0, 0.25), length=0.6, radius=0.01)
    with make_scene(SceneSpec(hanger=bar), towel) as scene:
        scene.set_node_positions(scene.node_positions() + [0.0, 0.0, 0.28])
        scene.step(150)
        nodes = scene.node_positions()
        assert scene.status.ok, scene.status.reason
        to_axis = np.hypot(nodes[:, 1], nodes[:, 2] - 0.25)
        assert to_axis.min() > 0.01, "no node inside the bar"
        assert nodes[:, 2].max() > 0.255, "the middle rests on top of the bar"
        assert nodes[:, 2].min() < 0.2, "the sides hang down"


def test_cloth_dropped_into_the_box_stays_inside_its_walls(make_scene, towel):
    box = BoxSpec(position=(0.05, -0.75), inner_size=(0.45, 0.40), wall_height=0.1, wall_thickness=0.04)
    with make_scene(SceneSpec(box=box), towel) as scene:  # the towel starts beside it, then is dropped in
        assert scene.box_floor_z == pytest.approx(0.01)
        canonical = towel.vertices.copy()
        canonical[:, 2] = scene.rest_height
        scene.set_node_positions(canonical + [0.05, -0.75, 0.12])
        scene.step(150)
        nodes = scene.node_positions()
        assert scene.status.ok, scene.status.reason
        assert np.all(np.abs(nodes[:, 0] - 0.05) < 0.225) and np.all(np.abs(nodes[:, 1] + 0.75) < 0.2)
        assert nodes[:, 2].min() > scene.box_floor_z - 0.002 and nodes[:, 2].max() < 0.03


def _episode(make_scene, towel, seed: int, isolated: bool = True) -> np.ndarray:
    with make_scene(None, towel, "rotated", seed=seed, isolated=isolated) as scene:
        corner = scene.keypoints_3d()["top left"]
        assert scene.grasp("left", corner, 0.045).ok
        still = np.repeat([[0.3, -0.6, 0.3]], 30, axis=0)
        scene.follow({"left": _lift_path(corner, 0.1, 30), "right": still})
        scene.release("left")
        scene.step(20)
        return scene.node_positions()


def test_same_seed_and_actions_give_bit_identical_nodes(make_scene, towel):
    a, b = _episode(make_scene, towel, 11), _episode(make_scene, towel, 11)
    assert a.tobytes() == b.tobytes()
    assert not np.array_equal(a, _episode(make_scene, towel, 12))


def test_the_in_process_engine_runs_the_same_physics(make_scene, towel):
    assert (
        _episode(make_scene, towel, 11, isolated=False).tobytes() == _episode(make_scene, towel, 11).tobytes()
    )


def test_a_dead_physics_worker_fails_the_status_instead_of_raising(make_scene, towel):
    with make_scene(None, towel, isolated=True) as scene:  # MuJoCo's default is no worker at all
        scene._engine._process.kill()
        status = scene.step(5)
        assert not status.ok and "simulation process died" in status.reason
        assert not scene.grasp("left", (0, 0, 0.003), 0.05).ok
        assert scene.node_positions().shape == (towel.num_nodes, 3), "the last state stays readable"


def _yaw_and_shift(nodes: np.ndarray, flat: np.ndarray) -> tuple[float, np.ndarray]:
    """The rigid in-plane motion taking the canonical `flat` nodes to `nodes` (about flat's box centre)."""
    centre = 0.5 * (flat[:, :2].min(axis=0) + flat[:, :2].max(axis=0))
    a, b = flat[:, :2] - centre, nodes[:, :2] - centre
    yaw = np.arctan2(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]), np.sum(a * b))
    return float(yaw), (b - a @ np.array([[np.cos(yaw), np.sin(yaw)], [-np.sin(yaw), np.cos(yaw)]])).mean(0)


def test_flat_state_is_the_canonical_pose_laid_a_little_differently_for_every_seed(make_scene, towel):
    from clasp_cli.sim.initial import FLAT_SHIFT, FLAT_YAW

    starts = []
    for seed in range(6):
        with make_scene(None, towel, "flat", seed=seed) as scene:
            nodes = scene.node_positions()
            assert np.allclose(nodes[:, 2], scene.rest_height)
            yaw, shift = _yaw_and_shift(nodes, towel.vertices)
            assert abs(yaw) <= FLAT_YAW + 1e-9 and np.all(np.abs(shift) <= FLAT_SHIFT + 1e-9)
            lo, hi = scene.camera.view_footprint()
            assert np.all(nodes[:, :2] > lo) and np.all(nodes[:, :2] < hi)
            named = scene.keypoints_3d()  # a small turn keeps every corner's name
            assert named["top left"][0] < named["center"][0] < named["bottom right"][0]
            assert named["bottom left"][1] < named["center"][1] < named["top right"][1]
            starts.append((yaw, *shift))
    assert len({np.round(s, 4).tobytes() for s in np.array(starts)}) == 6, "no two seeds start alike"
    with make_scene(None, towel, "flat", seed=4) as again:
        assert np.allclose(_yaw_and_shift(again.node_positions(), towel.vertices)[0], starts[4][0])


@pytest.mark.parametrize("state", ["flat", "rotated"])
def test_no_start_lies_on_or_in_the_box(state):
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.sim import initial
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.rigid import scene_parts

    scene = default_tasks()["place-trousers"].task.scene  # its near wall 1 cm from the longest waist
    keep_out = initial.keep_out_parts(scene_parts(scene))
    assert {p.name for p in keep_out} == {
        "box floor",
        "box wall +x",
        "box wall -x",
        "box wall +y",
        "box wall -y",
    }
    near_wall = scene.box.position[1] - scene.box.inner_size[1] / 2 - scene.box.wall_thickness
    rest = initial.flat_pose(make_garment("trousers", 14).vertices, 0.003)  # 0.72 m long
    assert rest[:, 1].max() > near_wall, "its canonical pose reaches into the wall"
    place = initial.flat_placement if state == "flat" else initial.random_placement
    for seed in range(8):
        placed = place(rest, np.random.default_rng(seed), Camera(), 0.003, keep_out)
        assert placed[:, 1].max() <= near_wall - initial.KEEP_OUT_MARGIN + 1e-9


def test_rotated_state_is_turned_and_shifted_but_stays_in_view(make_scene, towel):
    with make_scene(None, towel, "rotated", seed=3) as scene:
        nodes = scene.node_positions()
        lo, hi = scene.camera.view_footprint()
        assert np.all(nodes[:, :2] > lo) and np.all(nodes[:, :2] < hi)
        flat = towel.vertices
        edges = [(0, 1), (5, 17), (30, 2)]
        for i, j in edges:  # a rigid motion: distances kept
            assert np.linalg.norm(nodes[i] - nodes[j]) == pytest.approx(np.linalg.norm(flat[i] - flat[j]))
        assert not np.allclose(nodes[:, :2], flat[:, :2], atol=0.01)
        named = scene.keypoints_3d()  # a towel's corners are named by where they lie in the image
        assert named["top left"][0] < named["center"][0] < named["bottom right"][0]
        assert named["bottom left"][1] < named["center"][1] < named["top right"][1]


def test_crumpled_state_is_piled_up_settled_and_reproducible(make_scene):
    mesh = make_garment("towel", 2, resolution=COARSE)
    with make_scene(None, mesh, "crumpled", seed=5) as scene:
        nodes = scene.node_positions()
        assert scene.status.ok, scene.status.reason
        assert nodes[:, 2].max() > 0.012, "layers lie on layers"
        assert scene.gripper_state()["left"].nodes == (), "the crumpling gripper let go"
        assert scene.mean_speed() < 0.05
    with make_scene(None, mesh, "crumpled", seed=5) as again:
        assert again.node_positions().tobytes() == nodes.tobytes()


def test_nan_injection_fails_the_status_and_further_steps_do_nothing(make_scene, towel):
    with make_scene(None, towel) as scene:
        nodes = scene.node_positions()
        nodes[7] = np.nan
        scene.set_node_positions(nodes)
        status = scene.step(5)
        assert not status.ok and "not finite" in status.reason
        steps = scene.steps
        assert not scene.step(100).ok and scene.steps == steps
        assert not scene.follow({"left": np.zeros((50, 3)) + [0, 0, 0.3]}).ok and scene.steps == steps
        assert scene.settle(max_seconds=5.0) == 0.0
        assert not scene.grasp("left", (0, 0, 0.003), 0.05).ok


def test_a_node_through_the_table_fails_the_status(make_scene, towel):
    with make_scene(None, towel) as scene:
        nodes = scene.node_positions()
        nodes[3, 2] = -0.5
        scene.set_node_positions(nodes)
        status = scene.step()
        assert not status.ok and "through the table" in status.reason


def test_a_gripper_yank_ends_the_episode_with_a_reason(make_scene, towel):
    """PyBullet's rigid anchors drag the cloth until it explodes; MuJoCo's grasp constraints are outrun."""
    with make_scene(None, towel) as scene:
        corner = scene.keypoints_3d()["top left"]
        assert scene.grasp("left", corner, 0.045).ok
        status = scene.follow({"left": np.array([corner + [0.6, 0.0, 0.6]] * 3)})
        assert not status.ok and scene.steps <= 3
        assert "exploded" in status.reason or "slipped out of the left gripper" in status.reason


def test_follow_stops_before_a_sample_outside_the_workspace(make_scene, towel):
    with make_scene(None, towel) as scene:
        path = np.linspace([0.0, -0.6, 0.3], [0.0, -0.6, 1.5], 20)
        status = scene.follow({"right": path})
        assert not status.ok and "outside the workspace" in status.reason
        assert scene.gripper_positions()["right"][2] <= scene.workspace.hi[2]
        assert 0 < scene.steps < 20


def test_set_gripper_positions_rejects_unreachable_targets(make_scene, towel):
    with make_scene(None, towel) as scene:
        result = scene.set_gripper_positions({"left": (0.0, 0.0, 0.2), "right": (5.0, 0.0, 0.2)})
        assert not result.ok and "right gripper" in result.reason
        assert np.allclose(scene.gripper_positions()["left"], [0.0, 0.0, 0.2])
        assert np.allclose(scene.gripper_positions()["right"], [0.3, -0.6, 0.3]), "unmoved"
        assert scene.status.ok


def test_follow_checks_its_samples(make_scene, towel):
    with make_scene(None, towel) as scene:
        with pytest.raises(ValueError, match="different lengths"):
            scene.follow({"left": np.zeros((3, 3)), "right": np.zeros((4, 3))})
        assert scene.follow({}).ok and scene.steps == 0


def test_scenes_coexist_in_one_process_and_close_cleanly(make_scene, towel):
    first = make_scene(None, towel)
    with make_scene(None, towel, "rotated", seed=1) as second:
        first.step(3)
        assert second.steps == 0 and first.steps == 3
        depth = second.observe()
        assert depth.shape == second.camera.shape and depth.dtype == np.float32
        assert depth.min() < second.camera.camera_height - 0.002
    first.close()
    first.close()  # idempotent


def test_unknown_state_is_an_error(make_scene, towel):
    with pytest.raises(ValueError, match="unknown initial state"):
        make_scene(None, towel, "folded")


def test_a_diagonal_fold_hides_the_lower_half_under_the_top_layer(make_scene, towel):
    from clasp_cli.sim.render import project_keypoints, visible_points

    with make_scene(None, towel) as scene:
        k = scene.keypoints_3d()
        a, b = k["top left"], k["bottom right"]
        assert scene.grasp("left", a, 0.03).ok
        t = np.linspace(0.0, 1.0, 72)[:, None]
        top = (a + b) / 2 + [0.0, 0.0, 0.12]
        scene.follow({"left": np.concatenate([a + (top - a) * t, top + (b + [0, 0, 0.01] - top) * t])})
        scene.release("left")
        scene.settle(max_seconds=1.5)
        assert scene.status.ok, scene.status.reason
        bound = towel.keypoint_positions(scene.node_positions())
        assert bound["top left"][2] > bound["bottom right"][2] + 0.003, "the moved corner lies on the other"
        seen = project_keypoints(scene.camera, scene.observe(), bound, towel).keypoints
        assert seen["top left"].visible
        hidden = ~visible_points(scene.camera, scene.observe(), scene.node_positions())
        assert 0.15 < hidden.mean() < 0.6, "the folded half hides much of the half it lies on"
