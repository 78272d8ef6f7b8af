"""The numpy depth renderer, keypoint projection with occlusion, and the colour-mapped picture."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.dsl.scene import BoxSpec, HangerSpec, SceneSpec
from clasp_cli.garments import make_garment
from clasp_cli.sim.camera import Camera
from clasp_cli.sim.render import depth_to_png, png_bytes, project_keypoints, rasterize, render_depth

CAM = Camera()
MARGIN = 0.003


def _flat(category: str, variant: int = 3):
    mesh = make_garment(category, variant)
    vertices = mesh.vertices.copy()
    vertices[:, 2] = MARGIN
    return mesh, vertices


def test_flat_towel_reads_camera_height_minus_margin_inside_its_footprint_and_table_outside():
    mesh, v = _flat("towel")
    depth = render_depth(CAM, v, mesh.faces)
    assert depth.dtype == np.float32 and depth.shape == (224, 224)
    lo, hi = v[:, :2].min(axis=0), v[:, :2].max(axis=0)
    table = CAM.pixel_to_table(*np.meshgrid(np.arange(224.0), np.arange(224.0)))
    inside = np.all((table[..., :2] > lo + 0.01) & (table[..., :2] < hi - 0.01), axis=-1)
    outside = np.any((table[..., :2] < lo - 0.01) | (table[..., :2] > hi + 0.01), axis=-1)
    assert np.allclose(depth[inside], CAM.camera_height - MARGIN, atol=1e-6)
    assert np.allclose(depth[outside], CAM.camera_height)
    covered_area = (depth < CAM.camera_height - 1e-4).sum() * (0.9 / 224) ** 2
    assert covered_area == pytest.approx(mesh.area, rel=0.03)


def test_perspective_correct_depth_on_a_tilted_triangle():
    tri = np.array([[[-0.2, -0.2, 0.0], [0.2, -0.2, 0.0], [0.0, 0.2, 0.4]]])
    depth = rasterize(CAM, tri)
    rows, cols = np.nonzero(np.isfinite(depth))
    points = CAM.backproject(cols.astype(float), rows.astype(float), depth[rows, cols])
    # Every back-projected pixel lies on the triangle's plane: z = (y + 0.2) (slope 1 in y).
    assert np.allclose(points[:, 2], points[:, 1] + 0.2, atol=1e-9)


def test_a_second_layer_hides_the_keypoints_under_it():
    mesh, v = _flat("towel")
    folded = v.copy()
    right = folded[:, 0] > 0  # fold the right half over the left, one layer spacing higher
    folded[right, 0] *= -1
    folded[right, 2] = 3 * MARGIN
    depth = render_depth(CAM, folded, mesh.faces)
    kps = project_keypoints(CAM, depth, mesh.keypoint_positions(folded), mesh)
    assert kps.keypoints["top right"].visible and kps.keypoints["bottom right"].visible  # on top now
    assert not kps.keypoints["top left"].visible and not kps.keypoints["left middle"].visible  # underneath
    assert kps.keypoints["top right"].u == pytest.approx(kps.keypoints["top left"].u, abs=0.5)


def test_flat_tshirt_keypoints_are_in_the_image_where_the_names_say():
    mesh, v = _flat("tshirt")
    kps = project_keypoints(CAM, render_depth(CAM, v, mesh.faces), mesh.keypoint_positions(v), "tshirt")
    k = kps.keypoints
    assert all(p.visible for p in k.values()) and tuple(k) == tuple(mesh.keypoint_vertices)
    assert (
        k["left sleeve"].u
        < k["left shoulder"].u
        < k["collar"].u
        < k["right shoulder"].u
        < k["right sleeve"].u
    )
    assert k["collar"].v < k["center"].v < k["left hem"].v, "collar toward the image top"
    assert min(p.v for p in k.values()) >= k["left shoulder"].v - 1e-9


def test_keypoints_outside_the_image_are_not_visible():
    mesh, v = _flat("towel")
    shifted = v + [0.5, 0.0, 0.0]
    depth = render_depth(CAM, shifted, mesh.faces)
    k = project_keypoints(CAM, depth, mesh.keypoint_positions(shifted), mesh).keypoints
    assert not k["top right"].visible and k["top right"].u > 224
    assert k["top left"].visible


def test_rigid_scene_is_drawn_under_the_cloth():
    spec = SceneSpec(hanger=HangerSpec(position=(0.0, 0.15, 0.45)), box=BoxSpec(position=(0.0, -0.15)))
    empty = render_depth(CAM, np.zeros((0, 3)), np.zeros((0, 3), dtype=int), spec)
    u, v = CAM.project(np.array([[0.0, 0.15, 0.45], [0.0, -0.15, 0.0]])).round().astype(int)
    assert empty[u[1], u[0]] == pytest.approx(CAM.camera_height - 0.46, abs=0.003), "top of the bar"
    assert empty[v[1], v[0]] == pytest.approx(CAM.camera_height - 0.01, abs=1e-6), "box floor"
    wall = CAM.project(np.array([[0.245, -0.15, 0.12]])).round().astype(int)[0]
    assert empty[wall[1], wall[0]] == pytest.approx(CAM.camera_height - 0.12, abs=1e-6), "wall top"
    mesh, cloth = _flat("towel")
    cloth[:, 2] = 0.6  # above everything: the cloth wins
    assert np.all(render_depth(CAM, cloth, mesh.faces, spec) <= empty)


def test_depth_to_png_is_deterministic_and_shows_the_cloth():
    mesh, v = _flat("skirt")
    depth = render_depth(CAM, v, mesh.faces)
    kps = project_keypoints(CAM, depth, mesh.keypoint_positions(v), mesh)
    image = depth_to_png(depth, kps)
    assert image.shape == (448, 448, 3) and image.dtype == np.uint8
    assert png_bytes(image) == png_bytes(depth_to_png(depth, kps))
    plain = depth_to_png(depth, scale=1)
    assert plain.shape == (224, 224, 3)
    assert np.all(plain[0, 0] == 40) and not np.all(plain[112, 112] == 40), "table grey, cloth coloured"
