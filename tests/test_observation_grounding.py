"""Detected keypoints become world points on the cloth, where a gripper can hold them."""

from __future__ import annotations

import numpy as np


def _scene():
    """A 20 x 20 cm cloth square, 4 mm thick, centred on the table under the default camera."""
    from clasp_cli.sim.camera import Camera

    camera = Camera.top_down()
    depth = np.full(camera.shape, camera.camera_height)
    corners = camera.project(np.array([[-0.1, 0.1, 0.0], [0.1, -0.1, 0.0]]))
    (u0, v0), (u1, v1) = np.round(corners).astype(int)
    depth[v0 : v1 + 1, u0 : u1 + 1] = camera.camera_height - 0.004
    mask = depth < camera.camera_height - 0.0015
    return camera, depth, mask, (u0, v0, u1, v1)


def _keypoints(**pixels):
    from clasp_cli.dsl.keypoints import Keypoint, KeypointSet

    kps = {name: Keypoint(u=float(u), v=float(v), visible=True, score=0.9) for name, (u, v) in pixels.items()}
    return KeypointSet(garment="towel", image_size=(256, 256), keypoints=kps)


def test_a_keypoint_on_the_cloth_is_back_projected_where_it_was_detected():
    from clasp_cli.observation import ground_detections

    camera, depth, mask, (u0, v0, u1, v1) = _scene()
    inside = ((u0 + u1) // 2, (v0 + v1) // 2)
    points, snapped = ground_detections(_keypoints(center=inside), depth, camera, mask)
    assert snapped == {}
    expected = camera.backproject(inside[0], inside[1], camera.camera_height - 0.004)
    assert np.allclose(points["center"], expected)
    assert points["center"][2] > 0.003  # on the cloth's top, not the table


def test_a_keypoint_just_off_the_cloth_is_grounded_on_the_nearest_cloth():
    from clasp_cli.observation import ground_detections

    camera, depth, mask, (u0, v0, u1, v1) = _scene()
    off = (u1 + 5, (v0 + v1) // 2)  # five pixels right of the cloth's right edge, on bare table
    points, snapped = ground_detections(_keypoints(**{"top right": off}), depth, camera, mask)
    metres_per_px = camera.camera_height / camera.fx
    assert np.isclose(snapped["top right"], 5 * metres_per_px, atol=1e-4)
    expected = camera.backproject(u1, off[1], camera.camera_height - 0.004)
    assert np.allclose(points["top right"], expected)  # the edge pixel, at the cloth's height


def test_a_hidden_keypoint_keeps_its_pixel_and_an_empty_mask_moves_nothing():
    from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
    from clasp_cli.observation import ground_detections

    camera, depth, mask, (u0, v0, u1, v1) = _scene()
    hidden = KeypointSet(
        garment="towel",
        image_size=(256, 256),
        keypoints={"top left": Keypoint(u=float(u1 + 5), v=float(v0), visible=False, score=0.1)},
    )
    _, snapped = ground_detections(hidden, depth, camera, mask)
    assert snapped == {}
    _, snapped = ground_detections(_keypoints(center=(u1 + 5, v0)), depth, camera, np.zeros_like(mask))
    assert snapped == {}
