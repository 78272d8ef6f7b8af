"""benchmarks/loop_report.py reads audited flattening records: which grasps held a real edge, and what
each kind of grasp gained."""

from __future__ import annotations

from benchmarks.loop_report import grasp_kind, summarise

TRUTH = {"top left": [-0.2, 0.2], "top right": [0.2, 0.2], "bottom left": [-0.2, -0.2],
         "bottom right": [0.2, -0.2], "center": [0.0, 0.0]}  # fmt: skip


def test_a_grasp_is_read_against_the_true_keypoints_nearest_its_ends():
    assert grasp_kind("towel", [[0.19, 0.21], [-0.2, 0.18]], TRUTH) == "a lay edge"
    assert grasp_kind("towel", [[-0.2, 0.18], [0.19, 0.21]], TRUTH) == "a lay edge"  # either order
    assert grasp_kind("towel", [[0.01, 0.0], [0.2, 0.2]], TRUTH) == "two other keypoints"
    assert grasp_kind("towel", [[0.1, 0.1], [0.2, 0.2]], TRUTH) == "off"  # 14 cm from every keypoint


def test_grasps_are_tallied_by_kind_and_belief_for_the_first_and_later_cycles():
    seen = {"top left": [0.2, 0.2], "top right": [-0.2, 0.2], "center": [0.0, 0.01]}  # mirrored names
    look = {"seen_xy": seen, "true_xy": TRUTH, "score": {"top left": 0.9, "top right": 0.5, "center": 0.1}}
    record = {
        "garment": "towel", "success": False, "wall_time": 1.0, "reason": "not flat enough",
        "loop": {"initial_audit": look},
        "cycles": [
            {"cycle": 1, "grasped": ["top left", "top right"], "measure": {"coverage": 0.7, "progress": 0.3},
             "observed": {"audit": look}},
            {"cycle": 2, "grasped": ["top left", "center"], "measure": {"coverage": 0.6, "progress": -0.1}},
        ],
    }  # fmt: skip
    grasps = summarise([record])["grasps"]
    assert grasps["first: a lay edge"] == {"cycles": 1, "mean_gain": 0.3, "gained": 1.0}
    assert grasps["first: belief >= 0.4"]["cycles"] == 1
    assert grasps["later: two other keypoints"] == {"cycles": 1, "mean_gain": -0.1, "gained": 0.0}
    assert grasps["later: belief < 0.4"]["cycles"] == 1
