"""The trajectory files a robot reads: poses with the yaw the primitives imply, ROS time, gripper commands."""

from __future__ import annotations

import math

import numpy as np
import pytest

from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.robot.formats import (
    Duration,
    MultiDOFTrajectory,
    ToolPath,
    WaypointPlan,
    gripper_yaws,
    multidof_document,
    waypoint_document,
)
from clasp_cli.robot.transforms import make_transform, matrix_quaternion, quaternion_matrix, yaw_matrix

TOWEL = {"top left": (-0.2, 0.15, 0.003), "top right": (0.2, 0.15, 0.003),
         "bottom left": (-0.2, -0.15, 0.003), "bottom right": (0.2, -0.15, 0.003)}  # fmt: skip


def played(text: str):
    """The timed ArmPlan of a plan on the towel above, as `clasp execute` times it."""
    from clasp_cli.dsl.plan_text import parse_plan_text
    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.execution import Executor
    from clasp_cli.primitives import ArmState, ExpandContext, Grounding, expand_step
    from clasp_cli.robot.recorder import RecordingRobot
    from clasp_cli.sim.camera import Camera

    robot = RecordingRobot.for_garment("towel", 1 / 120, Camera())
    executor = Executor(robot)
    grounding = Grounding({k: np.array(v) for k, v in TOWEL.items()}, SceneSpec())
    state = ArmState(positions=robot.gripper_positions())
    library = default_primitives()
    for step in parse_plan_text(text).steps:
        executor.play(expand_step(step, ExpandContext(library[step.primitive], grounding, state)))
    return executor.exported_plan()


FOLD = 'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\nrelease()\n'
ROTATE = 'garment towel\ngrasp("bottom left", "bottom right")\nrotate(90)\nrelease()\n'


def test_time_from_start_is_whole_seconds_and_nanoseconds():
    assert Duration.of(2.3416666666) == Duration(sec=2, nanosec=341666667)
    assert Duration.of(0.0) == Duration(sec=0, nanosec=0)
    assert Duration.of(1.9999999999).model_dump() == {"sec": 2, "nanosec": 0}
    with pytest.raises(ValueError):
        Duration(sec=1, nanosec=1_000_000_000)


def test_quaternions_round_trip_through_matrices():
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        q = q if q[3] >= 0 else -q
        assert np.allclose(matrix_quaternion(quaternion_matrix(q)), q, atol=1e-9)


def test_grippers_grasp_an_edge_across_it_and_turn_with_a_rotation():
    fold = played(FOLD)
    yaw = gripper_yaws(fold)
    # the left edge runs along y: both grippers' fingers close across it, the tool's x along the edge
    closes = [k for k, e in fold.event_steps() if e.action == "close"]
    assert abs(abs(yaw["left"][closes[0]]) - math.pi / 2) < 1e-6
    rotate = played(ROTATE)
    yaw = gripper_yaws(rotate)
    events = rotate.event_steps()
    grasped = next(k for k, e in events if e.action == "close")
    opened = next(k for k, e in events if e.action == "open")
    turned = yaw["left"][opened] - yaw["left"][grasped]
    assert abs(abs(turned) - math.pi / 2) < 0.05  # rotate(90) turns the wrists a quarter turn
    assert np.abs(np.diff(yaw["left"])).max() < 0.05  # no jumps: free travel turns evenly


def test_the_multidof_document_is_in_the_base_frame_and_matches_its_schema():
    plan = played(FOLD)
    base_from_table = make_transform(yaw_matrix(0.3), (0.2, 0.7, -0.1))
    doc = multidof_document(ToolPath(plan, base_from_table), "base_link")
    again = MultiDOFTrajectory.model_validate_json(doc.model_dump_json())
    assert again == doc and doc.header.frame_id == "base_link"
    assert doc.joint_names == ["left_gripper", "right_gripper"]
    assert len(doc.points) == len(plan.times)
    k = len(plan.times) // 2
    t = doc.points[k].transforms[0].translation
    expected = base_from_table[:3, :3] @ plan.positions("left")[k] + base_from_table[:3, 3]
    assert np.allclose([t.x, t.y, t.z], expected)
    # tool z points down the table's vertical, whatever the yaw
    q = doc.points[k].transforms[0].rotation
    rotation = quaternion_matrix((q.x, q.y, q.z, q.w))
    assert np.allclose(rotation[:, 2], -base_from_table[:3, 2], atol=1e-9)
    times = [c.time_from_start.seconds() for c in doc.gripper_commands]
    assert (
        times == sorted(times) and [c.command for c in doc.gripper_commands] == ["close"] * 2 + ["open"] * 2
    )


def test_waypoints_follow_the_timed_path_within_a_millimetre():
    plan = played(FOLD)
    path = ToolPath(plan, np.eye(4))
    doc = WaypointPlan.model_validate_json(waypoint_document(path, "base_link").model_dump_json())
    left = [s for s in doc.segments if s.arm == "left"]
    assert [s.then for s in left] == ["close", "open", None]
    dense = path.positions["left"]
    for segment in left:
        a = int(round(segment.start.seconds() / plan.dt))
        b = a + int(round(segment.duration.seconds() / plan.dt))
        pts = np.array([[w.position.x, w.position.y, w.position.z] for w in segment.waypoints])
        assert len(pts) < (b - a + 1) / 4 or b - a < 8  # far fewer than the samples
        for p in dense[a : b + 1]:  # every sample lies within 1 mm of the waypoints' polyline
            d = (
                min(_segment_distance(p, pts[i], pts[i + 1]) for i in range(len(pts) - 1))
                if len(pts) > 1
                else 0
            )
            assert d <= 1.0e-3 + 1e-9


def _segment_distance(p, a, b) -> float:
    ab = b - a
    t = 0.0 if not ab.any() else float(np.clip((p - a) @ ab / (ab @ ab), 0, 1))
    return float(np.linalg.norm(p - (a + t * ab)))
