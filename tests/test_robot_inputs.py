"""What `clasp execute` reads from a user: depth frames, camera info, poses, the workspace file.
Bad input is a clear error naming the file (and the line for YAML), never a traceback."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.robot.depth_io import DepthFrameError, load_depth
from clasp_cli.robot.intrinsics import Intrinsics, IntrinsicsError
from clasp_cli.robot.reproject import to_top_down
from clasp_cli.robot.transforms import make_transform, rpy_matrix


def invoke(argv, stdin=None):
    from typer.testing import CliRunner

    from clasp_cli.cli import app

    return CliRunner().invoke(app, argv, input=stdin)


def test_depth_frames_are_metres_in_npy_and_millimetres_in_png(tmp_path):
    import cv2

    depth = np.full((32, 40), 1.2)
    depth[5:9, 5:9] = 0.0  # no return
    np.save(tmp_path / "d.npy", depth)
    cv2.imwrite(str(tmp_path / "d.png"), np.round(depth * 1000).astype(np.uint16))
    for name in ("d.npy", "d.png"):
        loaded = load_depth(tmp_path / name)
        assert np.isnan(loaded[6, 6]) and loaded[0, 0] == pytest.approx(1.2)
    np.save(tmp_path / "mm.npy", (depth * 1000).astype(np.uint16))
    cv2.imwrite(str(tmp_path / "gray.png"), np.zeros((32, 40), np.uint8))
    np.save(tmp_path / "mm-float.npy", depth * 1000)
    for name, says in (("mm.npy", "float metres"), ("gray.png", "16-bit"), ("mm-float.npy", "millimetres")):
        with pytest.raises(DepthFrameError, match=says):
            load_depth(tmp_path / name)


def test_camera_info_in_both_ros_shapes():
    k = [600, 0, 320, 0, 610, 240, 0, 0, 1]
    calibration = {
        "image_width": 640,
        "image_height": 480,
        "camera_matrix": {"rows": 3, "cols": 3, "data": k},
    }
    message = {"width": 640, "height": 480, "k": [600, 0, 320, 0, 610, 240, 0, 0, 1], "d": [0.1, 0, 0, 0, 0]}
    a, b = Intrinsics.from_mapping(calibration), Intrinsics.from_mapping(message)
    assert (a.fx, a.fy, a.cx, a.cy) == (b.fx, b.fy, b.cx, b.cy) == (600, 610, 320, 240)
    assert b.distorted and not a.distorted
    with pytest.raises(IntrinsicsError, match="9 numbers"):
        Intrinsics.from_mapping({"k": [1, 2, 3]})
    with pytest.raises(IntrinsicsError, match="fx,fy,cx,cy"):
        Intrinsics.parse("600,610,320")


def test_a_tilted_camera_is_seen_as_the_detector_sees_a_top_down_one():
    from clasp_cli.sim.camera import Camera

    view = Camera()
    # a 640x480 camera 1 m up and 0.5 m back, pitched 30 degrees toward the table: a raised box on it
    intr = Intrinsics(520.0, 520.0, 319.5, 239.5, 640, 480)
    tilt = rpy_matrix(np.radians(-150), 0, 0)  # optical z toward the table and forward
    table_from_camera = make_transform(tilt, (0.0, -0.5, 1.0))
    rows, cols = np.mgrid[0:480, 0:640]
    rays = np.stack([(cols - intr.cx) / intr.fx, (rows - intr.cy) / intr.fy, np.ones_like(cols, float)], -1)
    world_rays = rays @ tilt.T
    origin = table_from_camera[:3, 3]
    # hit the plane z = 0, or the top of a 5 cm box over [-0.1, 0.1]^2
    t_table = -origin[2] / world_rays[..., 2]
    hit = origin + t_table[..., None] * world_rays
    t_box = (0.05 - origin[2]) / world_rays[..., 2]
    box_hit = origin + t_box[..., None] * world_rays
    on_box = (np.abs(box_hit[..., 0]) < 0.1) & (np.abs(box_hit[..., 1]) < 0.1)
    t = np.where(on_box, t_box, t_table)
    depth = t * rays[..., 2]  # depth along the optical axis
    del hit
    top = to_top_down(depth, intr, table_from_camera, view)
    centre = view.project(np.array([[0.0, 0.0, 0.05]]))[0].round().astype(int)
    assert top[centre[1], centre[0]] == pytest.approx(view.camera_height - 0.05, abs=1e-6)
    far = view.project(np.array([[0.3, 0.3, 0.0]]))[0].round().astype(int)
    assert top[far[1], far[0]] == pytest.approx(view.camera_height, abs=1e-6)
    box_pixels = (np.abs(top - (view.camera_height - 0.05)) < 1e-4).sum()
    expected = (0.2 * view.fx / (view.camera_height - 0.05)) ** 2
    assert abs(box_pixels - expected) / expected < 0.1


def test_a_bad_workspace_file_is_reported_at_its_line(tmp_path):
    (tmp_path / "cell.yaml").write_text("table:\n  origin: [0, 0.7, 0]\n  yaw: 5\narms:\n  left: {}\n")
    np.save(tmp_path / "f.npy", np.full((224, 224), 1.2))
    frame, cell = str(tmp_path / "f.npy"), str(tmp_path / "cell.yaml")
    camera = ["--intrinsics", "298.7,298.7,111.5,111.5", "--camera-to-base", "0,0.7,1.2,1,0,0,0"]
    run = invoke(["execute", "fold the towel", "-d", frame, "-w", cell, *camera, "-o", str(tmp_path / "out")])
    assert run.exit_code == 1
    assert "cell.yaml:3:" in run.output and "unknown key 'yaw'" in run.output
    assert "Traceback" not in run.output


def test_inputs_that_cannot_work_say_what_to_give(tmp_path):
    np.save(tmp_path / "f.npy", np.full((224, 224), 1.2))
    base = ["execute", "fold the towel", "-d", str(tmp_path / "f.npy"), "-o", str(tmp_path / "out")]
    no_camera = invoke(base)
    assert no_camera.exit_code == 2 and "--camera-info" in no_camera.output
    bad_pose = invoke([*base, "--intrinsics", "298.7,298.7,111.5,111.5", "--camera-to-base", "0,0,1,0,0,0,3"])
    assert bad_pose.exit_code == 2 and "length 1" in bad_pose.output
    (tmp_path / "bare.yaml").write_text("hanger: null\nbox: null\n")  # a cell with no receptacles
    hang = invoke(["execute", "hang the towel on the hanger", "-d", str(tmp_path / "f.npy"), "-o",
                   str(tmp_path / "out"), "--intrinsics", "298.7,298.7,111.5,111.5", "-w",
                   str(tmp_path / "bare.yaml"), "--camera-to-base", "0,0.75,1.2,1,0,0,0"])  # fmt: skip
    assert hang.exit_code == 1 and "add `hanger:`" in hang.output


def test_a_cell_plays_with_its_own_primitive_parameters():
    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.robot.workspace import Workspace

    simulator = default_primitives()["moveto"]
    builtin = Workspace().primitives()["moveto"]
    # the built-in Pandas lift lower than the simulated workspace's top, and cross the bar closer
    assert builtin.param("max_carry_height") == 0.95 < simulator.param("max_carry_height")
    assert builtin.param("hang_clearance_ratio") == 0.0 < simulator.param("hang_clearance_ratio")
    assert builtin.param("place_height") == simulator.param("place_height")  # the rest as the simulator's
    tall = Workspace(primitive_parameters={"moveto": {"max_carry_height": 1.2}}).primitives()["moveto"]
    assert tall.param("max_carry_height") == 1.2 and tall.param("hang_clearance_ratio") == 0.2


def test_a_workspace_naming_an_unknown_primitive_parameter_is_reported_at_its_line(tmp_path):
    (tmp_path / "cell.yaml").write_text("primitive_parameters:\n  moveto:\n    max_lift: 0.9\n")
    run = invoke(["validate", str(tmp_path / "cell.yaml")])
    assert run.exit_code == 1 and "cell.yaml:" in run.output
    assert "max_lift" in run.output and "max_carry_height" in run.output  # what it could have meant
    assert "Traceback" not in run.output


def test_clasp_validate_knows_a_workspace_file(repo, tmp_path):
    assert invoke(["validate", str(repo / "examples" / "robot" / "workspace.yaml")]).exit_code == 0
    (tmp_path / "cell.yaml").write_text("arms:\n  left:\n    model: ur5\n")
    run = invoke(["validate", str(tmp_path / "cell.yaml")])
    assert run.exit_code == 1 and "cell.yaml:3:12" in run.output and "panda" in run.output


def test_the_shipped_example_runs_end_to_end(repo, tmp_path):
    import json

    example = repo / "examples" / "robot"
    # (the towel's bottom edge: "fold the towel" grasps its left edge with both arms, which the built-in
    # cell's two Pandas reach with under 1 cm between their links, a margin the detector's pixel moves flip)
    run = invoke(["execute", "fold the towel from bottom to top", "-d", str(example / "towel-depth.png"),
                  "-w", str(example / "workspace.yaml"), "-o", str(tmp_path / "out"), "--json"])  # fmt: skip
    assert run.exit_code == 0, run.output
    record = json.loads(run.stdout)
    assert record["joint_space"]["min_clearance_cm"] >= 1.0
    assert {"multidof", "waypoints", "joints", "task-frame"} <= set(record["files"])
