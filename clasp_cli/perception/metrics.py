"""Keypoint metrics of the paper's Table I: AKD and AP@t over visible keypoints.

AKD: mean pixel distance between predicted and ground-truth keypoints, over the keypoints that are
visible in the ground truth. AP@t: the percentage of those within t pixels. Pixels at 224 x 224.

Beside them, a diagnostic the paper does not report: the same AKD and AP@8 with each prediction
matched to the nearest visible keypoint of *any* name ("any-name"). A small any-name error under a large
AKD means the detector finds the places but names them wrongly (left for right, top for bottom).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

THRESHOLDS: tuple[int, ...] = (8, 4, 2)


@dataclass
class KeypointErrors:
    """Accumulates per-keypoint pixel errors, by category, for the summary table."""

    errors: dict[str, list[np.ndarray]] = field(default_factory=dict)
    any_name: dict[str, list[np.ndarray]] = field(default_factory=dict)

    def add(self, category: str, pred_uv: np.ndarray, true_uv: np.ndarray, visible: np.ndarray) -> None:
        """pred_uv, true_uv (K, 2) or (N, K, 2) in pixels; visible (K,) or (N, K) bool."""
        pred_uv, true_uv = np.asarray(pred_uv, float), np.asarray(true_uv, float)
        visible = np.asarray(visible, bool)
        distances = np.linalg.norm(pred_uv - true_uv, axis=-1)[visible]
        self.errors.setdefault(category, []).append(distances.ravel())
        # pairwise[..., i, j]: prediction i to ground truth j, over visible ground truth only
        pairwise = np.linalg.norm(pred_uv[..., :, None, :] - true_uv[..., None, :, :], axis=-1)
        pairwise = np.where(visible[..., None, :], pairwise, np.inf)
        self.any_name.setdefault(category, []).append(pairwise.min(axis=-1)[visible].ravel())

    def distances(self, category: str | None = None, any_name: bool = False) -> np.ndarray:
        source = self.any_name if any_name else self.errors
        keys = [category] if category is not None else sorted(source)
        parts = [d for key in keys for d in source.get(key, [])]
        return np.concatenate(parts) if parts else np.zeros(0)

    def summary(self) -> dict[str, dict[str, float]]:
        """{category or "overall": {"akd", "median", "ap8", "ap4", "ap2", "count", "akd_any_name",
        "ap8_any_name"}}."""
        rows = {}
        for key in [*sorted(self.errors), None]:
            row = summarise(self.distances(key))
            loose = summarise(self.distances(key, any_name=True))
            row |= {"akd_any_name": loose["akd"], "ap8_any_name": loose["ap8"]}
            rows[key or "overall"] = row
        return rows


def summarise(distances: np.ndarray) -> dict[str, float]:
    distances = np.asarray(distances, float)
    if distances.size == 0:
        return {"akd": float("nan"), "median": float("nan"), "count": 0} | {
            f"ap{t}": float("nan") for t in THRESHOLDS
        }
    result = {"akd": float(distances.mean()), "median": float(np.median(distances))}
    for t in THRESHOLDS:
        result[f"ap{t}"] = float(100.0 * np.mean(distances <= t))
    result["count"] = int(distances.size)
    return result
