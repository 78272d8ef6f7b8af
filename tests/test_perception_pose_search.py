"""Pose search: the detector names keypoints right under any in-plane turn of the garment, by trying
its four axis-aligned turns and keeping the one that fits the canonical layout."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.perception.pose_search import (
    apply_affine,
    layout_residual,
    principal_angle_deg,
    turn_matrices,
)


def test_the_principal_axis_of_a_bar():
    mask = np.zeros((64, 64), bool)
    mask[30:34, 8:56] = True  # horizontal
    assert abs(principal_angle_deg(mask)) % 180 == pytest.approx(0, abs=1)
    assert abs(principal_angle_deg(mask.T)) == pytest.approx(90, abs=1)


def test_a_similar_layout_fits_and_a_mirrored_one_does_not():
    ref = np.array([[0, 0], [2, 0], [2, 1], [0, 1.5]], float)
    theta = 0.7
    rot = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    assert layout_residual(ref, 3 * ref @ rot.T + 5) == pytest.approx(0, abs=1e-9)
    assert layout_residual(ref, ref * [-1, 1]) > 0.3


def test_turns_map_back_exactly():
    points = np.array([[10.0, 20.0], [100.0, 50.0]])
    for forward, inverse in turn_matrices(33.0, 224):
        assert np.allclose(apply_affine(apply_affine(points, forward), inverse), points)


@pytest.mark.parametrize("turn_deg", [90, 180])
def test_a_turned_tshirt_is_named_right_with_the_search_and_wrong_without(turn_deg):
    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.perception.detector import Detector
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.render import project_keypoints, render_depth

    mesh = make_garment("tshirt", 4)  # a test instance
    a = np.radians(turn_deg)
    rot = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    vertices = mesh.vertices @ rot.T
    vertices[:, 2] = 0.003
    camera = Camera.top_down()
    depth = render_depth(camera, vertices, mesh.faces).astype(np.float32)
    truth = project_keypoints(camera, depth, mesh.keypoint_positions(vertices), mesh)

    def akd(detector) -> float:
        found = detector.detect(depth, "tshirt", camera)
        return float(np.mean([np.hypot(found.keypoints[n].u - k.u, found.keypoints[n].v - k.v)
                              for n, k in truth.keypoints.items() if k.visible]))  # fmt: skip

    assert akd(Detector.load(None, silhouette_names=False)) < 10
    assert akd(Detector.load(None, pose_search=False, silhouette_names=False)) > 30
    # the silhouette names a flat garment right whether the search ran or not
    assert akd(Detector.load(None)) < 10
    assert akd(Detector.load(None, pose_search=False)) < 10


def test_the_silhouettes_names_need_the_cameras_scale():
    """The outline's size is part of telling a flat garment from a folded one, so without the camera's
    intrinsics (no metric scale) the network's keypoints stand as found."""
    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.perception.detector import Detector
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.render import render_depth

    mesh = make_garment("tshirt", 4)
    vertices = mesh.vertices.copy()
    vertices[:, 2] = 0.003
    camera = Camera.top_down()
    depth = render_depth(camera, vertices, mesh.faces).astype(np.float32)
    detector = Detector.load(None)
    detector.detect(depth, "tshirt", camera)
    assert detector.last_silhouette is not None and detector.last_silhouette.iou >= 0.9
    detector.detect(depth, "tshirt")
    assert detector.last_silhouette is None
