"""Calibrated keypoint scores: the probability that a detected keypoint lies within a radius of the
truth, from the detector's own signals (issue 14: a detector that says when it does not know).

The network's heatmap peak is not that probability: on the shipped checkpoint's validation frames,
keypoints with a peak of 0.9-1.0 were right (within 8 px at 224 x 224) 77% of the time, those at
0.4-0.5 19%. The pose search's layout residual (how far the named keypoints are from the garment's
canonical layout, after the best rotation, scale and shift) says more about a frame than any peak:
AUROC 0.84 against 0.72 for the peak (docs/perception.md, "Calibrated scores"). A logistic model over
both, the visibility probability and an indicator for garments named without the search (the towel),
fitted on a validation split, turns them into one probability: the `score` of every detected keypoint.

The model is data beside its checkpoint (`NAME.calibration.json`), fitted by
`python benchmarks/detector_confidence.py --fit FILE` and read by `Detector.load`.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

FEATURES = ("bias", "peak", "prob", "residual", "no_residual")


class ScoreCalibration(BaseModel):
    """A logistic model: P(error <= radius_px) = sigmoid(sum of weight x feature)."""

    model_config = ConfigDict(extra="forbid", defer_build=True)

    radius_px: float = Field(gt=0, description="A keypoint within this many pixels (at 224 x 224) is right.")
    weights: dict[str, float] = Field(description=f"One weight per feature: {', '.join(FEATURES)}.")
    fitted_on: str = Field(description="The checkpoint, data and split it was fitted on.")
    keypoints: int = Field(ge=1, description="How many keypoints it was fitted on.")

    @field_validator("weights")
    @classmethod
    def _one_weight_per_feature(cls, weights: dict[str, float]) -> dict[str, float]:
        # checked here, not at the first detection: a missing weight would otherwise fail mid-episode
        if set(weights) != set(FEATURES):
            missing, extra = sorted(set(FEATURES) - set(weights)), sorted(set(weights) - set(FEATURES))
            raise ValueError(
                f"weights must name exactly {', '.join(FEATURES)} (missing {missing}, extra {extra})"
            )
        return weights

    def probability(self, peak: np.ndarray, prob: np.ndarray, residual: float | np.ndarray) -> np.ndarray:
        """Calibrated scores for keypoints with these signals (a NaN residual: no pose search ran)."""
        x = features(peak, prob, residual)
        w = np.array([self.weights[name] for name in FEATURES])
        return 1.0 / (1.0 + np.exp(-(x @ w)))

    def write(self, path: Path) -> None:
        from clasp_cli.io_utils import write_text_atomic

        write_text_atomic(path, json.dumps(self.model_dump(), indent=1) + "\n")


def features(peak: np.ndarray, prob: np.ndarray, residual: float | np.ndarray) -> np.ndarray:
    """(N, len(FEATURES)) design matrix; the residual is clipped at 1 (a wrong pose is wrong)."""
    peak = np.asarray(peak, dtype=float).ravel()
    prob = np.asarray(prob, dtype=float).ravel()
    residual = np.broadcast_to(np.asarray(residual, dtype=float), peak.shape)
    missing = ~np.isfinite(residual)
    return np.stack(
        [np.ones_like(peak), peak, prob, np.where(missing, 0.0, np.minimum(residual, 1.0)), missing * 1.0],
        axis=1,
    )


def fit(
    peak: np.ndarray,
    prob: np.ndarray,
    residual: np.ndarray,
    right: np.ndarray,
    radius_px: float,
    fitted_on: str,
    ridge: float = 1e-3,
) -> ScoreCalibration:
    """Maximum-likelihood logistic regression (Newton's method, a small ridge for stability)."""
    x = features(peak, prob, residual)
    y = np.asarray(right, dtype=float).ravel()
    w = np.zeros(x.shape[1])
    for _ in range(50):
        p = 1.0 / (1.0 + np.exp(-(x @ w)))
        gradient = x.T @ (p - y) + ridge * w
        hessian = (x * (p * (1 - p))[:, None]).T @ x + ridge * np.eye(len(w))
        step = np.linalg.solve(hessian, gradient)
        w -= step
        if np.abs(step).max() < 1e-8:
            break
    return ScoreCalibration(
        radius_px=radius_px,
        weights={name: round(float(v), 6) for name, v in zip(FEATURES, w, strict=True)},
        fitted_on=fitted_on,
        keypoints=len(y),
    )


def load_calibration(checkpoint: Path) -> ScoreCalibration | None:
    """The calibration beside a checkpoint (`NAME.calibration.json`), or None where there is none."""
    path = checkpoint.with_name(checkpoint.stem + ".calibration.json")
    if not path.is_file():
        return None
    from pydantic import ValidationError

    from clasp_cli.perception.errors import CheckpointError

    try:
        return ScoreCalibration.model_validate_json(path.read_text(encoding="utf-8"))
    except (ValidationError, ValueError) as exc:
        raise CheckpointError(f"{path}: not a score calibration: {exc}; delete it or fit it again") from None


def expected_calibration_error(score: np.ndarray, right: np.ndarray, bins: int = 10) -> float:
    """Mean |share right - mean score| over equal-width score bins, weighted by their keypoints."""
    score, right = np.asarray(score, float), np.asarray(right, float)
    index = np.minimum((score * bins).astype(int), bins - 1)
    total = 0.0
    for b in range(bins):
        inside = index == b
        if inside.any():
            total += inside.sum() * abs(right[inside].mean() - score[inside].mean())
    return float(total / max(len(score), 1))
