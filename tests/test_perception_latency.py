"""The detector's sped-up parts against straightforward reference computations: the keypoint model's
forward without the orientation read-out, `Detector.detect` with and without the pose search, and the
table-plane RANSAC (benchmarks/detector_latency.py times them; docs/perception.md, "Latency")."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from tiny_models import tiny_config

from clasp_cli.perception.channels import channel_layout
from clasp_cli.perception.inference import predict
from clasp_cli.perception.model import KeypointModel, ModelConfig
from clasp_cli.perception.preprocess import DepthError, fit_table_plane, prepare_depth, table_depth


def rendered(garment: str, variant: int, seed: int, turn_deg: float = 0.0) -> np.ndarray:
    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.perception.dataset.noise import sensor_noise
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.render import render_depth

    mesh = make_garment(garment, variant)
    vertices = mesh.vertices.copy()
    a = np.radians(turn_deg)
    vertices[:, :2] = vertices[:, :2] @ np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]).T
    vertices[:, 2] += 0.003
    depth = render_depth(Camera.top_down(), vertices, mesh.faces)
    return sensor_noise(depth, np.random.default_rng(seed)).astype(np.float32)


@pytest.mark.parametrize("orientation_head", [False, True])
def test_forward_is_forward_all_without_the_orientation(orientation_head: bool) -> None:
    torch.manual_seed(0)
    config = ModelConfig(**{**tiny_config(max_frames=2).to_dict(), "orientation_head": orientation_head})
    model = KeypointModel(config).eval()
    clip = torch.rand(3, 2, 64, 64)
    with torch.inference_mode():
        heat, vis = model(clip)
        want_heat, want_vis, _ = model.forward_all(clip)
    assert torch.equal(heat, want_heat) and torch.equal(vis, want_vis)


def reference_detect(
    model, depth: np.ndarray, category: str, search: bool, calibration=None
) -> dict[str, tuple]:
    """What `detect` computes, spelled out: a guard for faster ways of computing it (pose search and the
    score calibration included)."""
    from clasp_cli.garments.ontology import DESCRIPTORS
    from clasp_cli.perception.orientation import canonical_layout
    from clasp_cli.perception.pose_search import (
        apply_affine,
        layout_residual,
        principal_angle_deg,
        turn_clip,
        turn_matrices,
    )

    prepared = prepare_depth(depth, model.config.image_size)
    clip = prepared.input[None]
    sl = channel_layout()[category]
    residual = float("nan")
    if not search:
        uv, peak, prob = (a[0, sl] for a in predict(model, torch.from_numpy(clip)[None]))
    else:
        identity = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        turns = [(identity, identity), *turn_matrices(principal_angle_deg(clip[-1] > 0), clip.shape[-1])]
        # One batch, as detect runs it: another batch size rounds differently, and 1e-6 can tip the choice
        # between two near-equal turns (the frame as it lies and a turn by ~360 degrees) by 0.03-0.3 px.
        batch = torch.from_numpy(np.stack([turn_clip(clip, forward) for forward, _ in turns]))
        uvs, peaks, probs = predict(model, batch)
        candidates = []
        for k, (_, inverse) in enumerate(turns):
            uvs[k] = apply_affine(uvs[k], inverse)  # back into float32, as detect keeps them
            uv = uvs[k][sl]
            candidates.append((layout_residual(canonical_layout()[sl], uv), uv, peaks[k, sl], probs[k, sl]))
        residual, uv, peak, prob = min(candidates, key=lambda c: c[0])
    source = prepared.transform.to_source(uv)
    score = np.clip(peak, 0, 1).astype(float)
    if calibration is not None:  # sigmoid(w . (1, peak, prob, min(residual, 1) or 0, residual missing))
        w, peak64, prob64 = calibration.weights, peak.astype(float), prob.astype(float)
        logit = w["bias"] + w["peak"] * peak64 + w["prob"] * prob64
        logit += w["residual"] * min(residual, 1.0) if np.isfinite(residual) else w["no_residual"]
        score = 1.0 / (1.0 + np.exp(-logit))
    return {
        name: (source[i, 0], source[i, 1], bool(prob[i] >= 0.5), float(score[i]))
        for i, name in enumerate(DESCRIPTORS[category])
    }


@pytest.mark.parametrize("garment, turn_deg", [("tshirt", 0.0), ("trousers", 120.0), ("towel", 30.0)])
def test_detect_gives_the_reference_keypoints(garment: str, turn_deg: float) -> None:
    from clasp_cli.perception.detector import Detector
    from clasp_cli.perception.pose_search import IMAGE_NAMED

    depth = rendered(garment, 1, 2, turn_deg)
    threads = torch.get_num_threads()
    try:
        torch.set_num_threads(1)  # as benchmarks/detector_latency.py runs
        for search in (False, True):
            # the network and its pose search against the reference (the silhouette's names: their own tests)
            detector = Detector.load(None, pose_search=search, silhouette_names=False)
            found = detector.detect(depth, garment)
            searched = search and garment not in IMAGE_NAMED
            want = reference_detect(detector.model, depth, garment, searched, detector.calibration)
            assert detector.calibration is not None, "the shipped checkpoint's scores are calibrated"
            assert list(found.keypoints) == list(want)
            for name, (u, v, visible, score) in want.items():
                kp = found.keypoints[name]
                assert (kp.u, kp.v, kp.visible) == (u, v, visible), (search, name)
                assert kp.score == pytest.approx(score, rel=1e-9, abs=1e-12)
    finally:
        torch.set_num_threads(threads)


def reference_table_plane(depth: np.ndarray, iterations: int = 64, samples: int = 2000, seed: int = 0):
    """fit_table_plane as first written (copies and np.clip everywhere): the speed-ups must keep it."""
    rng = np.random.default_rng(seed)
    vs, us = np.nonzero(depth > 0)
    if us.size < 50:
        raise DepthError("too few valid depth pixels to find the table")
    pick = rng.choice(us.size, size=min(samples, us.size), replace=False)
    u, v = us[pick].astype(float), vs[pick].astype(float)
    z = depth[vs[pick], us[pick]]
    design = np.stack([u, v, np.ones_like(u)], axis=1)
    inverse = 1.0 / z
    tolerance = 0.0015
    centre = np.array([depth.shape[1] / 2, depth.shape[0] / 2, 1.0])

    def hypotheses(among):
        triples = among[rng.integers(0, among.size, size=(iterations, 3))]
        matrices = design[triples]
        good = np.abs(np.linalg.det(matrices)) > 1e-9
        return np.linalg.solve(matrices[good], inverse[triples[good]][..., None])[..., 0]

    def support(planes, among=None):
        among = np.arange(z.size) if among is None else among
        z_planes = 1.0 / np.clip(design[among] @ planes.T, 1e-6, None)
        return (np.abs(z_planes - z[among, None]) < tolerance).sum(axis=0)

    def centre_depth(plane):
        return float(1.0 / max(plane @ centre, 1e-6))

    def mode_seek(plane):
        for _ in range(12):
            inliers = np.abs(1.0 / np.clip(design @ plane, 1e-6, None) - z) < tolerance / 2
            if inliers.sum() < 3:
                break
            refit = np.linalg.lstsq(design[inliers], inverse[inliers], rcond=None)[0]
            if np.allclose(refit, plane, rtol=0, atol=1e-9):
                break
            plane = refit
        return plane

    planes = hypotheses(np.arange(z.size))
    counts = support(planes)
    best = int(counts.max())
    plane = mode_seek(planes[np.argmax(counts)])
    for _ in range(3):
        deeper = np.nonzero(z > 1.0 / np.clip(design @ plane, 1e-6, None) + tolerance)[0]
        if deeper.size < 0.1 * z.size:
            break
        planes = hypotheses(deeper)
        if len(planes) == 0:
            break
        candidate = mode_seek(planes[np.argmax(support(planes, deeper))])
        if (
            centre_depth(candidate) < centre_depth(plane) + tolerance
            or support(candidate[None])[0] < 0.15 * best
        ):
            break
        plane = candidate
    return plane


def test_table_plane_is_the_reference_ransacs() -> None:
    rng = np.random.default_rng(0)
    frames = [rendered(g, v, s, 40.0 * s) for g, v, s in (("tshirt", 0, 0), ("skirt", 2, 1), ("towel", 3, 2))]
    for lift, noise in ((0.005, 0.0), (0.003, 0.0005)):  # a flat garment covering most of the view
        depth = np.full((100, 100), 1.2)
        depth[5:95, 5:95] -= lift
        frames.append(depth + rng.normal(0.0, noise, depth.shape))
    for depth in frames:
        depth = depth.astype(np.float64)
        plane = fit_table_plane(depth)
        want = reference_table_plane(depth)
        assert np.abs(table_depth(plane, depth.shape) - table_depth(want, depth.shape)).max() < 1e-9
