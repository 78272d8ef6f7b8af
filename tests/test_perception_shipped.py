"""The checkpoint shipped in the package: it loads with Detector.load(None), answers for every category
on simulator frames of unseen (test-variant) garments lying flat, finds a towel's keypoints far
better than a trivial guess under any yaw, and every category's on the canonical pose."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.garments.ontology import DESCRIPTORS


@pytest.fixture(scope="module")
def detector():
    import torch

    from clasp_cli.perception.detector import Detector, default_checkpoint

    torch.set_num_threads(1)
    assert default_checkpoint().is_file(), "the default checkpoint must ship inside the package"
    return Detector.load(None)


def _frame(category: str, variant: int, seed: int | None):
    """A frame of the garment under a random pose drawn with ``seed``, or in the canonical pose (None)."""
    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.perception.dataset.labels import apply_permutation, towel_permutation
    from clasp_cli.sim import initial
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.render import project_keypoints, render_depth

    camera = Camera.top_down()
    mesh = make_garment(category, variant)
    if seed is None:
        vertices = initial.flat_pose(mesh.vertices, 0.003)
    else:
        vertices = initial.random_placement(mesh.vertices, np.random.default_rng(seed), camera, 0.003)
    depth = render_depth(camera, vertices, mesh.faces)
    truth = project_keypoints(camera, depth, mesh.keypoint_positions(vertices), category)
    names = DESCRIPTORS[category]
    uv = np.array([[truth.keypoints[n].u, truth.keypoints[n].v] for n in names])
    visible = np.array([truth.keypoints[n].visible for n in names])
    if category == "towel":  # towel corners are named by image position (see dataset/labels.py)
        perm = towel_permutation(np.array([vertices[mesh.keypoint_vertices[n], :2] for n in names]))
        uv, visible = apply_permutation(uv, perm), apply_permutation(visible, perm)
    return camera, depth, uv, visible


def _errors(detector, category: str) -> tuple[np.ndarray, np.ndarray]:
    """Pixel errors of the detector and of the garment-centroid guess over visible keypoints."""
    ours, guess = [], []
    for variant in (4, 9, 14):  # test variants: shapes never trained on
        camera, depth, uv, visible = _frame(category, variant, seed=variant)
        found = detector.detect(depth, category, camera)
        assert list(found.keypoints) == list(DESCRIPTORS[category])
        assert found.image_size == (224, 224)
        pred = np.array([[found.keypoints[n].u, found.keypoints[n].v] for n in DESCRIPTORS[category]])
        assert np.all((pred >= -0.5) & (pred <= 223.5))
        centroid = np.argwhere(depth < camera.camera_height - 1e-4).mean(axis=0)[::-1]
        ours += list(np.linalg.norm(pred - uv, axis=1)[visible])
        guess += list(np.linalg.norm(centroid - uv, axis=1)[visible])
    return np.array(ours), np.array(guess)


def test_shipped_checkpoint_finds_towel_keypoints(detector) -> None:
    ours, guess = _errors(detector, "towel")
    assert np.median(ours) < 0.5 * np.median(guess), (np.median(ours), np.median(guess))


@pytest.mark.parametrize("category", ["tshirt", "trousers", "skirt"])
def test_shipped_checkpoint_runs_on_every_category(detector, category: str) -> None:
    # Under a random yaw the CPU-trained checkpoint often misnames these garments' sides
    # (docs/perception.md: AKD 62-71 px); this checks the outputs' form under any yaw, the towel test
    # above and the canonical-pose test below their accuracy.
    ours, _ = _errors(detector, category)
    assert ours.size > 0 and np.isfinite(ours).all()


def _flat_errors(detector, category: str) -> np.ndarray:
    """Pixel errors over visible keypoints on the canonical flat pose (the folding tasks' start)."""
    errors = []
    for variant in (4, 9, 14):
        camera, depth, uv, visible = _frame(category, variant, seed=None)
        found = detector.detect(depth, category, camera)
        pred = np.array([[found.keypoints[n].u, found.keypoints[n].v] for n in DESCRIPTORS[category]])
        errors += list(np.linalg.norm(pred - uv, axis=1)[visible])
    return np.array(errors)


@pytest.mark.parametrize("category", list(DESCRIPTORS))
def test_shipped_checkpoint_finds_keypoints_on_the_canonical_pose(detector, category: str) -> None:
    errors = _flat_errors(detector, category)
    assert np.median(errors) < 4.0 and np.mean(errors <= 8.0) >= 0.6, (np.median(errors), errors.max())


def test_a_towel_under_any_yaw_is_named_by_its_rectangles_image_directions(detector) -> None:
    """A spread towel's keypoints come from its fitted rectangle, named by their image directions as the
    labels and the oracle name them; where the episode saw it cover twice the table (folded in half
    since), the rectangle does not name it and the network's keypoints stand."""
    errors, plain = [], []
    for variant in (4, 9, 14):
        camera, depth, uv, visible = _frame("towel", variant, seed=100 + variant)
        found = detector.detect(depth, "towel", camera)
        assert detector.last_silhouette is not None
        pred = np.array([[found.keypoints[n].u, found.keypoints[n].v] for n in DESCRIPTORS["towel"]])
        errors += list(np.linalg.norm(pred - uv, axis=1)[visible])
        area = detector.last_area_m2
        network = detector.detect(depth, "towel", camera, spread_m2=2 * area)
        assert detector.last_silhouette is None
        pred = np.array([[network.keypoints[n].u, network.keypoints[n].v] for n in DESCRIPTORS["towel"]])
        plain += list(np.linalg.norm(pred - uv, axis=1)[visible])
    errors, plain = np.array(errors), np.array(plain)
    assert np.mean(errors <= 8.0) >= 0.9 and np.median(errors) < 3.0, errors.round(1)
    assert np.mean(errors) <= np.mean(plain), (np.mean(errors), np.mean(plain))
