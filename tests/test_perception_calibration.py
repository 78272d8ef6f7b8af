"""Calibrated keypoint scores: a keypoint's score is the probability that it lies within the radius
of the truth, from the peak, the visibility probability and the pose search's layout residual
(clasp_cli/perception/calibration.py)."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from clasp_cli.perception.calibration import (
    FEATURES,
    ScoreCalibration,
    expected_calibration_error,
    features,
    fit,
    load_calibration,
)


def _synthetic(n: int, seed: int):
    """Keypoints whose rightness follows a known logistic model of the detector's signals."""
    rng = np.random.default_rng(seed)
    peak, prob = rng.uniform(0.3, 1.0, n), rng.uniform(0.5, 1.0, n)
    residual = np.where(rng.random(n) < 0.2, np.nan, rng.uniform(0.0, 0.8, n))
    truth = {"bias": -1.0, "peak": 4.0, "prob": 1.0, "residual": -6.0, "no_residual": -2.0}
    x = features(peak, prob, residual)
    p = 1 / (1 + np.exp(-(x @ np.array([truth[f] for f in FEATURES]))))
    return peak, prob, residual, rng.random(n) < p, truth


def test_the_fit_recovers_the_model_behind_the_data_and_its_scores_are_calibrated_on_new_data():
    peak, prob, residual, right, truth = _synthetic(20000, seed=0)
    model = fit(peak, prob, residual, right, 8.0, "synthetic")
    for name in FEATURES:
        assert model.weights[name] == pytest.approx(truth[name], abs=0.4), name
    peak2, prob2, residual2, right2, _ = _synthetic(20000, seed=1)  # held out
    calibrated = model.probability(peak2, prob2, residual2)
    assert expected_calibration_error(calibrated, right2) < 0.02
    assert expected_calibration_error(peak2, right2) > 0.1, "the raw peak is not a probability here"


def test_a_wrong_pose_lowers_the_score_and_a_missing_residual_is_its_own_case():
    model = ScoreCalibration(
        radius_px=8, weights=dict.fromkeys(FEATURES, 0.0) | {"residual": -5.0}, fitted_on="x", keypoints=1
    )
    good, bad = (
        model.probability(np.array([0.9]), np.array([0.9]), 0.05),
        model.probability(np.array([0.9]), np.array([0.9]), 0.6),
    )
    assert bad[0] < good[0] < 0.5 + 1e-9
    assert model.probability(np.array([0.9, 0.8]), np.array([0.9, 0.9]), float("nan")).tolist() == [0.5, 0.5]


@pytest.fixture()
def checkpoint_copy(tmp_path):
    from clasp_cli.perception.detector import default_checkpoint

    path = tmp_path / "mine.pt"
    shutil.copy(default_checkpoint(), path)
    return path


def _tshirt_frame():
    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.sim import initial
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.render import render_depth

    camera = Camera.top_down()
    mesh = make_garment("tshirt", 4)
    vertices = initial.flat_pose(mesh.vertices, 0.003)
    return camera, render_depth(camera, vertices, mesh.faces)


def test_the_detector_scores_with_the_calibration_beside_its_checkpoint(checkpoint_copy):
    from clasp_cli.perception.detector import Detector

    camera, depth = _tshirt_frame()
    raw = Detector.load(checkpoint_copy, silhouette_names=False)  # no flat look's measured scores
    assert raw.calibration is None
    plain = raw.detect(depth, "tshirt", camera)
    always_half = ScoreCalibration(
        radius_px=8, weights=dict.fromkeys(FEATURES, 0.0), fitted_on="test", keypoints=1
    )
    always_half.write(checkpoint_copy.with_name("mine.calibration.json"))
    calibrated = Detector.load(checkpoint_copy, silhouette_names=False)
    assert calibrated.calibration == always_half
    found = calibrated.detect(depth, "tshirt", camera)
    assert {kp.score for kp in found.keypoints.values()} == {0.5}
    assert [(kp.u, kp.v, kp.visible) for kp in found.keypoints.values()] == [
        (kp.u, kp.v, kp.visible) for kp in plain.keypoints.values()
    ], "the calibration changes scores only"


def test_a_broken_calibration_file_is_refused_with_its_name(checkpoint_copy):
    from clasp_cli.perception.errors import CheckpointError

    bad = checkpoint_copy.with_name("mine.calibration.json")
    bad.write_text(json.dumps({"radius_px": 8, "weights": {}}))
    with pytest.raises(CheckpointError, match="mine.calibration.json"):
        load_calibration(checkpoint_copy)
    one_short = {"radius_px": 8, "weights": {"bias": 0.0}, "fitted_on": "x", "keypoints": 1}
    bad.write_text(json.dumps(one_short))
    with pytest.raises(CheckpointError, match="missing"):  # refused on loading, not at a detection
        load_calibration(checkpoint_copy)


def test_the_shipped_checkpoint_ships_its_calibration():
    from clasp_cli.perception.detector import default_checkpoint

    calibration = load_calibration(default_checkpoint())
    assert calibration is not None and set(calibration.weights) == set(FEATURES)
    assert default_checkpoint().name in calibration.fitted_on and calibration.keypoints >= 1000
    assert calibration.weights["residual"] < 0, "a pose far from the layout means a less likely keypoint"
