"""`clasp execute`: a real depth frame, intrinsics and a camera-to-base transform give the same motion
as the simulated episode, in the robot's base frame, with no simulator in the loop."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.observation import MASK_CLEARANCE_M
from clasp_cli.robot.intrinsics import Intrinsics
from clasp_cli.robot.session import CameraSetup
from clasp_cli.robot.transforms import apply, invert, make_transform
from clasp_cli.robot.workspace import Workspace


class FrameRecorder:
    """A ClothScene whose every depth image is kept: the camera frames a real robot would have taken."""

    def __init__(self, backend: str = "pybullet"):
        self.backend, self.frames = backend, []

    def built(self, task, mesh, state, seed):
        from clasp_cli.sim import ClothScene

        scene = ClothScene(task.scene, mesh, state, seed=seed, backend=self.backend)
        observe = scene.observe

        def recorded():
            depth = observe()
            self.frames.append(np.array(depth))
            return depth

        scene.observe = recorded
        return scene


def sim_camera_setup(view, workspace: Workspace) -> CameraSetup:
    """The simulator's camera as a user would describe a real one: intrinsics and its pose in base."""
    # optical frame (x right, y down, z forward) of a camera looking down at the table from view height
    table_from_camera = make_transform(np.diag([1.0, -1.0, -1.0]), (view.x0, view.y0, view.camera_height))
    intrinsics = Intrinsics(view.fx, view.fy, view.cx, view.cy, view.width, view.height)
    return CameraSetup(intrinsics, workspace.base_from_table() @ table_from_camera)


def simulated(task_id: str, seed: int, open_loop: bool, tmp_path):
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, run_episode

    loaded = default_tasks()[task_id]
    recorder = FrameRecorder()
    spec = EpisodeSpec(task=loaded, instruction=loaded.task.instructions[0], seed=seed, keypoints="model",
                       open_loop=open_loop, reobserve=False)  # fmt: skip
    result = run_episode(spec, make_scene=recorder.built)
    paths = []
    for k, frame in enumerate(recorder.frames):
        paths.append(tmp_path / f"frame{k}.npy")
        np.save(paths[-1], frame)
    return loaded, result, paths


def write_inputs(tmp_path, sim_dt: float):
    """What a user has: camera info, the camera's pose in the robot base, a workspace file."""
    import yaml

    from clasp_cli.sim.camera import Camera

    view = Camera()
    table = {"origin": [0.1, 0.8, -0.05], "yaw_deg": 7.0}
    base_from_table = Workspace.model_validate({"table": table}).base_from_table()
    # the built-in cell's arms, standing where they do beside this table
    arms = {arm: {"base": {"matrix": (base_from_table @ mount.base.transform()).tolist()}}
            for arm, mount in Workspace().arms.items()}  # fmt: skip
    # the simulator's depth is exact: its cloth counts from 1.5 mm up (a real camera's file says its noise)
    workspace_doc = {
        "table": table,
        "arms": arms,
        "control_rate_hz": 1 / sim_dt,
        "clearance_m": MASK_CLEARANCE_M,
    }
    workspace = Workspace.model_validate(workspace_doc)
    setup = sim_camera_setup(view, workspace)
    k = [view.fx, 0, view.cx, 0, view.fy, view.cy, 0, 0, 1]
    info = {"image_width": view.width, "image_height": view.height,
            "camera_matrix": {"rows": 3, "cols": 3, "data": k},
            "distortion_coefficients": {"rows": 1, "cols": 5, "data": [0, 0, 0, 0, 0]}}  # fmt: skip
    (tmp_path / "camera_info.yaml").write_text(yaml.safe_dump(info))
    (tmp_path / "camera.yaml").write_text(yaml.safe_dump({"matrix": setup.base_from_camera.tolist()}))
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump(workspace_doc))
    return workspace


def invoke(argv, stdin=None):
    from typer.testing import CliRunner

    from clasp_cli.cli import app

    return CliRunner().invoke(app, argv, input=stdin)


def common_args(tmp_path, frame):
    return [
        "--depth",
        str(frame),
        "--camera-info",
        str(tmp_path / "camera_info.yaml"),
        "--camera-to-base",
        str(tmp_path / "camera.yaml"),
        "--workspace",
        str(tmp_path / "cell.yaml"),
        "-o",
        str(tmp_path / "out"),
        "--no-joints",
    ]  # fmt: skip (arms: tests/test_robot_joints.py)


def multidof_in_table_frame(path, workspace: Workspace) -> dict[str, np.ndarray]:
    """The exported base-frame gripper positions, mapped back into the simulator's (task) frame."""
    import json

    doc = json.loads(path.read_text())
    table_from_base = invert(workspace.base_from_table())
    out = {}
    for j, name in enumerate(doc["joint_names"]):
        base = np.array([[p["transforms"][j]["translation"][c] for c in "xyz"] for p in doc["points"]])
        out[name.removesuffix("_gripper")] = apply(table_from_base, base)
    return out


def test_one_frame_gives_the_simulated_gripper_path_in_the_base_frame(tmp_path):
    loaded, sim, frames = simulated("fold-towel", 3, True, tmp_path)
    workspace = write_inputs(tmp_path, sim.trajectory.dt)
    run = invoke(["execute", "fold the towel", *common_args(tmp_path, frames[0])])
    assert run.exit_code == 0, run.output

    exported = multidof_in_table_frame(tmp_path / "out" / "trajectory.multidof.json", workspace)
    for arm in ("left", "right"):
        assert exported[arm].shape == sim.trajectory.positions(arm).shape
        assert np.abs(exported[arm] - sim.trajectory.positions(arm)).max() < 1e-3  # within a millimetre


@pytest.fixture(scope="module")
def twice(tmp_path_factory):
    """A closed-loop simulated episode of a two-fold task with the detector, and its camera frames."""
    # seed 0: since the six-garment detector, seed 4's second fold trips PyBullet's guard (not step mode's)
    return simulated("fold-towel-twice", 0, False, tmp_path_factory.mktemp("twice"))


def test_step_mode_plays_the_closed_loop_one_cycle_per_frame(tmp_path, twice):
    import json

    loaded, sim, frames = twice
    assert len(sim.cycles) >= 2 and not any("error" in c for c in sim.cycles)
    workspace = write_inputs(tmp_path, sim.trajectory.dt)
    after_each_cycle = frames[1 : 1 + len(sim.cycles)]  # the frames the simulated loop decided on
    argv = ["execute", "fold the towel twice", *common_args(tmp_path, frames[0]), "--step"]
    for frame in after_each_cycle:
        argv += ["--next-frame", str(frame)]
    run = invoke(argv)
    assert run.exit_code == 0, run.output

    lines = [json.loads(line) for line in run.stdout.splitlines() if line.startswith("{")]
    assert [line["cycle"] for line in lines] == list(range(1, len(sim.cycles) + 1))
    record = json.loads((tmp_path / "out" / "result.json").read_text())
    assert [c["decision"] for c in record["cycles"]] == [c["decision"] for c in sim.cycles]
    exported = multidof_in_table_frame(tmp_path / "out" / "trajectory.multidof.json", workspace)
    for arm in ("left", "right"):
        assert np.abs(exported[arm] - sim.trajectory.positions(arm)).max() < 1e-3
    first = multidof_in_table_frame(tmp_path / "out" / "cycles" / "001.multidof.json", workspace)
    n = len(first["left"])
    assert np.abs(first["left"] - sim.trajectory.positions("left")[:n]).max() < 1e-3


def test_step_mode_reads_each_next_frame_from_stdin_and_stops_at_its_end(tmp_path, twice):
    import json

    loaded, sim, frames = twice
    write_inputs(tmp_path, sim.trajectory.dt)
    argv = [
        "execute",
        "fold the towel twice",
        *common_args(tmp_path, frames[0]),
        "--step",
        "--next-frames",
        "-",
    ]
    run = invoke(argv, stdin=f"{frames[1]}\n")  # one frame after the first cycle, then the end of input
    assert run.exit_code == 0, run.output
    lines = [json.loads(line) for line in run.stdout.splitlines() if line.startswith("{")]
    assert [line["cycle"] for line in lines] == [1, 2]  # the second cycle is written, then no frame comes
    record = json.loads((tmp_path / "out" / "result.json").read_text())
    assert record["stopped"].startswith("no next frame") and len(record["frames"]) == 2
