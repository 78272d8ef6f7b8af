"""The top-down pinhole camera: conventions, projection round trips, resizing and cropping."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from clasp_cli.sim.camera import Camera


def test_default_camera_sees_about_0_9_m_of_table_centred_at_the_origin():
    cam = Camera()
    assert (cam.width, cam.height) == (224, 224)
    lo, hi = cam.view_footprint()
    assert np.allclose(lo, [-0.45, -0.45]) and np.allclose(hi, [0.45, 0.45])
    assert np.allclose(cam.project(np.array([[0.0, 0.0, 0.0]])), [[111.5, 111.5]])


def test_image_axes_follow_the_world_convention():
    cam = Camera()
    uv = cam.project(np.array([[0.1, 0.0, 0.0], [0.0, 0.1, 0.0]]))
    assert uv[0, 0] > 111.5 and np.isclose(uv[0, 1], 111.5), "u grows along +x"
    assert uv[1, 1] < 111.5 and np.isclose(uv[1, 0], 111.5), "v grows along -y: +y is the image top"


def test_higher_points_project_farther_from_the_centre():
    cam = Camera()
    low, high = cam.project(np.array([[0.2, 0.2, 0.0], [0.2, 0.2, 0.4]]))
    assert high[0] > low[0] and high[1] < low[1]


@settings(max_examples=200, deadline=None)
@given(
    st.floats(-0.6, 0.6), st.floats(-0.6, 0.6), st.floats(0.0, 0.9), st.integers(32, 512), st.floats(0.8, 2.0)
)
def test_project_backproject_round_trip(x, y, z, size, height):
    cam = Camera.top_down(size=size, camera_height=height)
    point = np.array([[x, y, min(z, height - 0.1)]])
    (u, v), depth = cam.project(point)[0], cam.depth_of(point)[0]
    assert np.allclose(cam.backproject(u, v, depth), point[0], atol=1e-9)


def test_backproject_is_vectorised_and_pixel_to_table_lands_on_z0():
    cam = Camera()
    u, v = np.meshgrid(np.arange(0, 224, 37.0), np.arange(0, 224, 41.0))
    points = cam.backproject(u, v, np.full(u.shape, 1.0))
    assert points.shape == (*u.shape, 3) and np.allclose(points[..., 2], cam.camera_height - 1.0)
    table = cam.pixel_to_table(u, v)
    assert np.allclose(table[..., 2], 0.0)
    assert np.allclose(cam.project(table.reshape(-1, 3)), np.stack([u.ravel(), v.ravel()], axis=1))


def test_resized_and_cropped_cameras_see_the_same_points():
    cam = Camera()
    points = np.array([[0.1, -0.2, 0.0], [-0.3, 0.25, 0.2]])
    uv = cam.project(points)
    half = cam.resized(112, 112)
    assert np.allclose(half.project(points), (uv + 0.5) / 2 - 0.5)
    assert np.allclose(half.view_footprint(), cam.view_footprint())
    crop = cam.cropped(20, 30, 100, 120)
    assert (crop.width, crop.height) == (100, 120)
    assert np.allclose(crop.project(points), uv - [20, 30])


def test_in_image():
    cam = Camera()
    inside = cam.in_image(np.array([[0, 0], [223.4, 223.4], [-0.6, 10], [10, 223.6]]))
    assert inside.tolist() == [True, True, False, False]
