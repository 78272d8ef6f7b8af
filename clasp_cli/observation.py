"""Observing the scene: a depth image, the keypoints in it, and their 3-D positions for grounding.

`oracle` reads the simulator's ground truth (the garment's keypoint vertices, projected with the camera
and checked for occlusion), to isolate planning and execution from perception; `model` runs the
keypoint detector on the depth image and back-projects its keypoints with the camera model.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from clasp_cli.dsl.keypoints import KeypointSet


class Observer(Protocol):
    def observe(self, scene) -> tuple[np.ndarray, KeypointSet, dict[str, np.ndarray]]: ...


class OracleObserver:
    def observe(self, scene) -> tuple[np.ndarray, KeypointSet, dict[str, np.ndarray]]:
        from clasp_cli.sim.render import project_keypoints

        depth = scene.observe()
        points = scene.keypoints_3d()
        keypoints = project_keypoints(scene.camera, depth, points, scene.garment.category)
        return depth, keypoints, {k: np.asarray(v, dtype=float) for k, v in points.items()}


class ModelObserver:
    """The shipped (or a given) keypoint detector on the scene's depth image."""

    def __init__(self, checkpoint: str | None = None):
        from clasp_cli.perception.detector import Detector

        self.detector = Detector.load(checkpoint)

    def observe(self, scene) -> tuple[np.ndarray, KeypointSet, dict[str, np.ndarray]]:
        depth = scene.observe()
        keypoints = self.detector.detect(depth, scene.garment.category, scene.camera)
        points = {}
        for name, kp in keypoints.keypoints.items():
            v = int(np.clip(round(kp.v), 0, depth.shape[0] - 1))
            u = int(np.clip(round(kp.u), 0, depth.shape[1] - 1))
            points[name] = np.asarray(scene.camera.backproject(kp.u, kp.v, float(depth[v, u])), dtype=float)
        return depth, keypoints, points


def make_observer(kind: str, checkpoint: str | None = None) -> Observer:
    if kind == "oracle":
        return OracleObserver()
    if kind == "model":
        return ModelObserver(checkpoint)
    raise ValueError(f"unknown keypoint source {kind!r}: use oracle or model")
