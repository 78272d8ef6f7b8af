"""Physics backends: chosen by name everywhere a scene is built, with clear errors and the same contract."""

from __future__ import annotations

import os

import numpy as np
import pytest
from typer.testing import CliRunner

from clasp_cli.cli import app
from clasp_cli.garments import make_garment
from clasp_cli.sim.backends import BACKENDS, BackendError, check_backend

runner = CliRunner()


def test_every_registered_backend_names_its_module_class_and_install_hint():
    for name, backend in BACKENDS.items():
        assert backend.name == name and backend.module and backend.cls
        assert backend.extra is None or backend.extra == name, "the extra is named after the backend"
    assert BACKENDS["pybullet"].extra is None, "the default needs no extra"


def test_an_unknown_backend_is_refused_with_a_suggestion():
    with pytest.raises(BackendError, match=r"unknown backend 'mujocco' \(did you mean 'mujoco'\?\)"):
        check_backend("mujocco")


def test_a_missing_engine_says_which_extra_to_install(monkeypatch):
    import clasp_cli.sim.backends as backends

    monkeypatch.setattr(backends.importlib.util, "find_spec", lambda name: None)
    with pytest.raises(BackendError, match=r"pip install 'clasp-cloth\[mujoco\]'"):
        check_backend("mujoco")


@pytest.mark.parametrize("command", [["run", "--task", "fold-towel"], ["bench", "--trials", "1"],
                                     ["sim", "render", "--garment", "towel"]])  # fmt: skip
def test_the_commands_refuse_an_unknown_backend_as_a_usage_error(tmp_path, command):
    result = runner.invoke(app, [*command, "--backend", "bullet", "-o", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    said = " ".join(result.output.replace("│", " ").split())  # rich wraps the error box's lines
    assert "'bullet' is not one of 'pybullet', 'mujoco'" in said and "Traceback" not in said


def test_each_backend_has_its_own_time_step_and_the_scene_reports_it(make_scene, backend):
    mesh = make_garment("towel", 0)
    with make_scene(None, mesh, isolated=False) as scene:
        assert scene.backend == backend
        assert scene.dt == pytest.approx(BACKENDS[backend].dt(scene.params, mesh.area, mesh.num_nodes, None))
        assert scene.limits == BACKENDS[backend].limits


def test_mujoco_takes_its_hanger_step_in_a_scene_with_a_hanger():
    from clasp_cli.dsl.scene import HangerSpec, SceneSpec
    from clasp_cli.sim.params import ClothParams, MujocoParams

    rule = BACKENDS["mujoco"].dt
    assert rule(ClothParams(), 0.1, 200, None) == pytest.approx(MujocoParams().dt) == pytest.approx(1 / 60)
    assert rule(ClothParams(), 0.1, 200, SceneSpec(hanger=HangerSpec())) == pytest.approx(
        MujocoParams().hanger_dt
    )


def test_a_held_patch_follows_its_gripper_within_millimetres(make_scene):
    """Both engines hold the grasped nodes at their offsets while the cloth hangs from them."""
    mesh = make_garment("towel", 0, resolution=0.04)
    with make_scene(None, mesh) as scene:
        corner = mesh.keypoint_positions(scene.node_positions())["top left"]
        grasp = scene.grasp("left", corner, 0.03)
        offsets = scene.node_positions()[grasp.nodes] - corner
        up = corner + [0.0, 0.0, 0.3]
        scene.follow({"left": np.linspace(corner, up, max(2, round(1.0 / scene.dt)))})
        scene.settle(0.5)
        assert scene.status.ok, scene.status.reason
        held = scene.node_positions()[grasp.nodes]
        assert np.abs(held - (up + offsets)).max() < 0.005
        assert scene.node_positions()[:, 2].min() < 0.02, "the rest of the towel still lies on the table"


def test_bench_records_which_backend_simulated_them():
    from clasp_cli.bench.runner import TrialConfig

    assert TrialConfig().identity()["backend"] == "pybullet"
    assert TrialConfig(backend="mujoco").identity() != TrialConfig().identity(), "--resume tells them apart"


def test_dataset_manifests_name_a_non_default_physics_backend_only():
    from clasp_cli.perception.dataset.generate import GenerateConfig

    assert "physics_backend" not in GenerateConfig().to_dict(), "older manifests still resume"
    assert GenerateConfig(physics_backend="mujoco").to_dict()["physics_backend"] == "mujoco"


def test_the_scene_on_either_engine_and_the_kinematic_stand_in_are_execution_backends(make_scene):
    from loop_scene import towel

    from clasp_cli.sim.protocol import ExecutionBackend

    with make_scene(None, make_garment("towel", 0, resolution=0.04), isolated=False) as scene:
        assert isinstance(scene, ExecutionBackend)
    assert isinstance(towel(), ExecutionBackend)


def test_a_grasp_holds_no_more_nodes_than_its_engine_can(make_scene, backend):
    """MuJoCo holds at most its pool of connect equalities per arm; the grasp reports what it holds."""
    from clasp_cli.sim.params import MujocoParams

    mesh = make_garment("towel", 0)
    with make_scene(None, mesh, isolated=False) as scene:
        result = scene.grasp("left", mesh.keypoint_positions(scene.node_positions())["center"], 0.09)
        assert result.ok and scene.gripper_state()["left"].nodes == tuple(result.nodes)
        if backend == "mujoco":
            assert len(result.nodes) == MujocoParams().grasp_pool
        scene.follow({"left": np.linspace(scene.gripper_positions()["left"], [0.0, 0.0, 0.3], 30)})
        assert scene.status.ok, scene.status.reason


def test_a_backend_says_whether_its_scenes_need_a_process_of_their_own(make_scene, backend):
    from clasp_cli.garments import make_garment

    with make_scene(None, make_garment("towel", 0, resolution=0.05)) as scene:
        # PyBullet's cloth leaves process-wide state behind (sim/worker.py); a MuJoCo model does not
        assert scene.isolated == (backend == "pybullet" and os.name == "posix")


def _lift_and_drop(isolated: bool) -> np.ndarray:
    from clasp_cli.garments import make_garment
    from clasp_cli.sim import ClothScene

    mesh = make_garment("towel", 1, resolution=0.05)
    with ClothScene(None, mesh, "flat", seed=0, backend="mujoco", isolated=isolated) as scene:
        corner = scene.keypoints_3d()["top left"] + np.array([0.0, 0.0, 0.004])
        assert scene.grasp("left", corner, 0.03).ok
        scene.follow({"left": np.linspace(corner, corner + [0.25, -0.1, 0.2], 40)})
        scene.release("left")
        scene.settle(0.5)  # the towel lands partly on itself: cloth-cloth contact
        return scene.node_positions()


def test_mujoco_scenes_in_one_process_give_the_nodes_of_fresh_processes():
    pytest.importorskip("mujoco", reason="the mujoco backend's extra is not installed")
    fresh = _lift_and_drop(isolated=True)
    first, second = _lift_and_drop(isolated=False), _lift_and_drop(isolated=False)
    assert np.array_equal(first, fresh) and np.array_equal(second, fresh)


def test_mujoco_solver_iterations_follow_the_task_family():
    from clasp_cli.sim.params import MujocoParams

    params = MujocoParams()
    assert params.for_family("fold").iterations == 15 and params.for_family("place").iterations == 15
    assert params.for_family("flatten").iterations == params.iterations == 30  # its loop needs the 30
    assert params.for_family(None).iterations == 30


def test_pybullet_flattening_runs_without_self_collision_and_folding_with_it():
    """PyBullet's experimental deformable self-collision threw nodes through the table in flattening
    (clasp_cli/sim/params.py); folded layers need it, and a scene given explicit parameters keeps them."""
    from clasp_cli.garments import make_garment
    from clasp_cli.sim.params import ClothParams
    from clasp_cli.sim.scene import ClothScene

    assert ClothParams().for_family("flatten").self_collision is False
    assert all(ClothParams().for_family(f).self_collision for f in ("fold", "hang", "place", None))
    mesh = make_garment("towel", 0, resolution=0.05)
    with ClothScene(None, mesh, family="flatten", isolated=False) as scene:
        assert scene.params.self_collision is False
    with ClothScene(None, mesh, family="flatten", params=ClothParams(), isolated=False) as scene:
        assert scene.params.self_collision is True


def test_an_engine_may_run_a_task_family_on_its_own_mesh_spacing(monkeypatch):
    import dataclasses

    from loop_scene import towel

    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, run_episode
    from clasp_cli.sim import backends
    from clasp_cli.sim.backends import garment_spacing
    from clasp_cli.sim.params import ClothParams, MujocoParams

    for family in ("flatten", "fold", "hang", "place", None):  # each engine's choice is its parameters'
        assert garment_spacing("pybullet", family) == ClothParams().spacing_for(family)
        assert garment_spacing("mujoco", family) == MujocoParams().spacing_for(family)
    for params in (ClothParams, MujocoParams):
        assert params(family_spacing=(("fold", 0.03),)).spacing_for("fold") == 0.03
        assert params(family_spacing=(("fold", 0.03),)).spacing_for("flatten") is None
    fold_at_4cm = lambda family: 0.04 if family == "fold" else None  # noqa: E731
    coarse = dataclasses.replace(BACKENDS["mujoco"], spacing=fold_at_4cm)
    monkeypatch.setitem(backends.BACKENDS, "mujoco", coarse)
    seen = []

    def built(task, mesh, state, seed):
        seen.append(mesh.spacing)
        return towel().built(task, mesh, state, seed)

    loaded = default_tasks()["fold-towel"]
    for resolution in (None, 0.05):  # an episode's own resolution wins over the engine's choice
        spec = EpisodeSpec(loaded, loaded.task.instructions[0], backend="mujoco", resolution=resolution)
        run_episode(spec, make_scene=built)
    assert seen == [0.04, 0.05]


def test_pybullet_episodes_end_settles_once_calm_and_mujoco_waits_them_out():
    from loop_scene import towel

    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, run_episode

    loaded = default_tasks()["fold-towel"]
    settles = {}
    for backend in ("pybullet", "mujoco"):
        scene = towel()
        spec = EpisodeSpec(loaded, loaded.task.instructions[0], backend=backend)
        result = run_episode(
            spec, make_scene=lambda task, mesh, state, seed, s=scene: s.built(task, mesh, state, seed)
        )
        assert result.stage == "done", result.reason  # played to the verdict (a kinematic towel's fold)
        settles[backend] = [entry[1:] for entry in scene.log if entry[0] == "settle"]
    # PyBullet: release's settle and the settle before the verdict, each until calm at most its time
    assert [seconds for seconds, _ in settles["pybullet"]] == [None, None]
    assert [calm["max_seconds"] for _, calm in settles["pybullet"]] == pytest.approx([0.5, 0.5], abs=0.01)
    # MuJoCo: release's settle is played step by step (no settle call), the verdict's waits 0.5 s
    assert settles["mujoco"] == [(0.5, {})]
