"""Observing the scene: one `Observation` (depth, keypoints, their 3-D points, the camera) per look.

`oracle` reads the simulator's ground truth (the garment's keypoint vertices, projected with the camera
and checked for occlusion), to isolate planning and execution from perception; `model` runs the
keypoint detector on the depth image and back-projects its keypoints with the camera model.

The observation is all the closed loop may decide from (clasp_cli/loop/): what a real robot's top-down
depth camera and detector give. Its garment mask and the area it covers on the table are derived here,
from the depth image and the camera alone.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.garments.ontology import DESCRIPTORS

# Depth closer than the bare table by more than this is cloth (or a receptacle): the cloth rests 3 mm up,
# the depth renderer is exact to well under a millimetre, a real camera's noise is a few mm (set it wider).
MASK_CLEARANCE_M = 0.0015


def cloth_mask(depth: np.ndarray, camera, clearance: float = MASK_CLEARANCE_M) -> np.ndarray:
    """(H, W) bool: pixels where something stands more than `clearance` above the table."""
    return np.asarray(depth) < float(camera.camera_height) - clearance


@dataclass
class Observation:
    """One look at the scene: what every stage after perception reads, handed on as one object."""

    depth: np.ndarray  # (H, W) metres along the optical axis
    keypoints: KeypointSet
    points: dict[str, np.ndarray]  # descriptor -> world point (m), for grounding a plan
    camera: object  # clasp_cli.sim.camera.Camera (or a real camera with the same projection methods)
    clearance: float = MASK_CLEARANCE_M
    # descriptor -> metres a detected keypoint was moved to land on the garment (ground_detections)
    snapped: dict[str, float] = field(default_factory=dict)
    _mask: np.ndarray | None = field(default=None, repr=False)

    @property
    def mask(self) -> np.ndarray:
        """(H, W) bool: pixels where something stands above the table (the garment, on a bare table)."""
        if self._mask is None:
            self._mask = cloth_mask(self.depth, self.camera, self.clearance)
        return self._mask

    @property
    def table_width_m(self) -> float:
        """Metres of table the image width covers (the real scale a planner should use)."""
        return float(self.camera.width) * float(self.camera.camera_height) / float(self.camera.fx)

    @property
    def metres_per_px(self) -> float:
        """Metres of table one pixel spans (across the image's columns)."""
        return float(self.camera.camera_height) / float(self.camera.fx)

    def pixel_area_m2(self) -> float:
        """Table area one pixel covers at the table plane."""
        h = float(self.camera.camera_height)
        return (h / float(self.camera.fx)) * (h / float(self.camera.fy))

    def covered_area(self) -> float:
        """Table area (m^2) the mask covers, as a top-down footprint (pixels x pixel area)."""
        return float(self.mask.sum()) * self.pixel_area_m2()

    def visible(self) -> list[str]:
        return list(self.keypoints.visible_names())

    def mask_points(self) -> np.ndarray:
        """(N, 3) world points (m) of the mask's pixels, back-projected through the camera: the garment's
        surface as the camera sees it, for primitives that pick points from its shape (grasp_extremes)."""
        rows, cols = np.nonzero(self.mask)
        depth = np.asarray(self.depth, dtype=float)[rows, cols]
        return np.asarray(self.camera.backproject(cols, rows, depth), dtype=float).reshape(-1, 3)


def ground_detections(
    keypoints: KeypointSet, depth: np.ndarray, camera, garment_mask: np.ndarray
) -> tuple[dict[str, np.ndarray], dict[str, float]]:
    """World points of detected keypoints, and how far (m, on the table) each one had to move.

    A keypoint is back-projected at its pixel's depth. A detector's peak on a garment's outline often
    lands a pixel or two off the cloth, on bare table: back-projected there it is a point on the table
    up to a few centimetres from the nearest cloth, and a grasp there closes on nothing (measured: 5 of
    the 16 failed flattening trials with the detector at `8a18f1b` ended so, 2.9-4.9 cm off). Such a
    keypoint is grounded at the nearest pixel of `garment_mask` (the garment as the depth camera sees
    it) instead, where there is cloth to hold. The name is kept; only where it is grasped moves.
    """
    height, width = depth.shape[:2]
    rows, cols = np.nonzero(garment_mask)
    metres_per_px = float(camera.camera_height) / float(camera.fx)
    points: dict[str, np.ndarray] = {}
    snapped: dict[str, float] = {}
    for name, kp in keypoints.keypoints.items():
        v = int(np.clip(round(kp.v), 0, height - 1))
        u = int(np.clip(round(kp.u), 0, width - 1))
        if kp.visible and len(rows) and not garment_mask[v, u]:
            nearest = int(np.argmin((rows - v) ** 2 + (cols - u) ** 2))
            snapped[name] = round(float(np.hypot(rows[nearest] - v, cols[nearest] - u)) * metres_per_px, 4)
            v, u = int(rows[nearest]), int(cols[nearest])
            points[name] = np.asarray(camera.backproject(u, v, float(depth[v, u])), dtype=float)
            continue
        points[name] = np.asarray(camera.backproject(kp.u, kp.v, float(depth[v, u])), dtype=float)
    return points, snapped


class Observer(Protocol):
    def observe(self, scene) -> Observation: ...


class OracleObserver:
    def observe(self, scene) -> Observation:
        from clasp_cli.sim.render import project_keypoints

        depth = scene.observe()
        points = scene.keypoints_3d()
        keypoints = project_keypoints(scene.camera, depth, points, scene.garment.category)
        return Observation(
            depth, keypoints, {k: np.asarray(v, dtype=float) for k, v in points.items()}, scene.camera
        )


# A pixel whose depth is within this of the bare receptacle's shows the receptacle, not cloth lying on it
# (a cloth layer adds 3 mm or more, its collision margin).
RECEPTACLE_TOL_M = 0.002


def without_receptacles(depth: np.ndarray, camera, scene_spec) -> np.ndarray:
    """`depth` with the scene's known rigid parts (the box, the hanger) shown as bare table wherever
    nothing lies on them: the detector learnt garments on a bare table, and a box in view drew its
    keypoints onto the box's walls (issue 14, rotated starts). The parts' poses are the scene's (a real
    robot's workspace file declares them too); cloth on or in a part stays, being nearer the camera."""
    if scene_spec is None or (scene_spec.box is None and scene_spec.hanger is None):
        return depth
    from clasp_cli.sim.render import rigid_depth

    rigid = np.asarray(rigid_depth(camera, scene_spec), dtype=float)
    table = float(camera.camera_height)
    bare = (rigid < table - 1e-6) & (np.asarray(depth, dtype=float) >= rigid - RECEPTACLE_TOL_M)
    if not bare.any():
        return depth
    out = np.array(depth, copy=True)
    out[bare] = table
    return out


class SpreadMemory:
    """The most table the garment has covered in this episode, as the detector measured it: what tells a
    folded towel from a spread one, whose rectangles look alike (perception/silhouette_names.py). One per
    episode (an observer's); a detector without the `spread_m2` keyword (a user's) is called as it is."""

    def __init__(self) -> None:
        self.largest_m2 = 0.0  # nothing seen yet: the episode's first look is its own reference

    def detect(self, detector: Any, depth: np.ndarray, category: str, camera: Any) -> KeypointSet:
        from clasp_cli.perception.detector import Detector

        if not isinstance(detector, Detector):
            return detector.detect(depth, category, camera)
        keypoints = detector.detect(depth, category, camera, spread_m2=self.largest_m2)
        if detector.last_area_m2 is not None:
            self.largest_m2 = max(self.largest_m2, detector.last_area_m2)
        return keypoints


class CarriedNames:
    """A garment's names carried through its folds, from the last look whose names were sure
    (perception/fold_names.py). One per episode (an observer's): the loop reports each played cycle's
    moves (`after_cycle`) or that nothing moved (`held_still`), and each look of the folded garment is
    named by where the folds took them. A look with no report since the one before (a gym step, the open
    loop's end, a snag) ends the chain: what moved the cloth is not known."""

    def __init__(self) -> None:
        self.points: dict[str, np.ndarray] | None = None  # None: no chain (nothing sure, or broken)
        self._reported = False  # a cycle was reported since the last look
        self.limbs: dict[str, int] = {}  # keypoint -> the limb it lies on (the garment's card)

    def after_cycle(self, moves) -> None:
        """A played cycle's (grasped label, grasped at, carried to) triples; none (not a fold) ends the
        chain."""
        from clasp_cli.perception.fold_names import fold_across

        if self.points is not None:
            self.points = fold_across(self.points, moves, self.limbs) if moves else None
        self._reported = True

    def held_still(self) -> None:
        """A cycle that moved nothing (its grasp found no cloth): the points stay."""
        self._reported = True

    def name(self, observation: Observation, spread: bool, mask: np.ndarray) -> Observation:
        """`observation` renamed by the carried names where the look is of a folded garment (`spread`
        false: no flat outline named it) and a chain runs; a look of the garment lying flat starts one."""
        from clasp_cli.perception.fold_names import PREDICTED_SCORE, SNAPPED_SCORE, agrees_with, snap_to_seen

        reported, self._reported = self._reported, False
        if not (spread or reported):
            self.points = None
        seen = {n: observation.points[n] for n in observation.visible() if n in observation.points}
        # A flat look starts the chain again, unless a running chain disagrees with its outline's names:
        # a T-shirt with both sleeves tucked fits the outline too, but its body alone is nearly a
        # rectangle, which the outline may fit end for end (its hems named shoulders)
        if spread and reported and self.points and not agrees_with(self.points, observation.points):
            spread = False
        if spread:
            from clasp_cli.perception.silhouette import templates

            self.limbs = templates(observation.keypoints.garment)[0].on_limb
            self.points = {n: p.copy() for n, p in seen.items()}
            return observation
        if not self.points:
            return observation
        carried, snapped = snap_to_seen(self.points, seen)
        names = list(carried)
        uv = np.asarray(observation.camera.project(np.array([carried[n] for n in names])), dtype=float)
        named = {
            n: Keypoint(
                u=float(uv[i, 0]),
                v=float(uv[i, 1]),
                visible=True,
                score=SNAPPED_SCORE if n in snapped else PREDICTED_SCORE,
            )
            for i, n in enumerate(names)
        }
        # a keypoint the chain does not hold (unseen on the flat look) stays as the network found it
        others = {n: kp for n, kp in observation.keypoints.keypoints.items() if n not in named}
        keypoints = KeypointSet(
            garment=observation.keypoints.garment,
            image_size=observation.keypoints.image_size,
            keypoints={n: named.get(n) or others[n] for n in observation.keypoints.keypoints},
        )
        points, moved = ground_detections(keypoints, observation.depth, observation.camera, mask)
        self.points = {n: points[n].copy() for n in names}
        return Observation(observation.depth, keypoints, points, observation.camera,
                           clearance=observation.clearance, snapped=moved)  # fmt: skip


class ModelObserver:
    """The shipped (or a given) keypoint detector on the scene's depth image; one per episode (it
    remembers how spread out the garment has been: SpreadMemory)."""

    def __init__(self, checkpoint: str | None = None):
        from clasp_cli.perception.detector import Detector

        self.detector = Detector.load(checkpoint)
        self.spread = SpreadMemory()
        self.carried = CarriedNames()

    def after_cycle(self, moves) -> None:
        """The closed loop's report of a played cycle (see CarriedNames)."""
        self.carried.after_cycle(moves)

    def held_still(self) -> None:
        """The closed loop's report of a cycle that moved nothing (see CarriedNames)."""
        self.carried.held_still()

    def observe(self, scene) -> Observation:
        from clasp_cli.perception.preprocess import DepthError

        depth = scene.observe()
        seen = without_receptacles(depth, scene.camera, getattr(scene, "spec", None))
        try:
            keypoints = self.spread.detect(self.detector, seen, scene.garment.category, scene.camera)
        except DepthError as exc:
            # Nothing lies on the table where the detector looks (the garment hangs on the bar, or is in
            # the box): an observation with no keypoint seen, which the loop reads as "nothing to grasp",
            # not a crash of the episode.
            names = DESCRIPTORS[scene.garment.category]
            unseen = {n: Keypoint(u=0.0, v=0.0, visible=False, score=0.0) for n in names}
            size = (int(depth.shape[1]), int(depth.shape[0]))
            keypoints = KeypointSet(garment=scene.garment.category, image_size=size, keypoints=unseen)
            self.last_error = str(exc)
            return Observation(depth, keypoints, {}, scene.camera)
        # the garment alone (the receptacles shown as bare table), so no keypoint is moved onto the box
        mask = cloth_mask(seen, scene.camera)
        points, snapped = ground_detections(keypoints, depth, scene.camera, mask)
        observation = Observation(depth, keypoints, points, scene.camera, snapped=snapped)
        return carry_names(self.carried, self.detector, observation, mask)


def carry_names(
    carried: CarriedNames, detector: Any, observation: Observation, mask: np.ndarray
) -> Observation:
    """`observation` renamed by `carried` where `detector` is ours (it says whether the garment's
    outline named the look, i.e. it lay flat: then the look starts the chain)."""
    from clasp_cli.perception.detector import Detector

    if not isinstance(detector, Detector):
        return observation
    return carried.name(observation, detector.last_silhouette is not None, mask)


def make_observer(kind: str, checkpoint: str | None = None) -> Observer:
    if kind == "oracle":
        return OracleObserver()
    if kind == "model":
        return ModelObserver(checkpoint)
    raise ValueError(f"unknown keypoint source {kind!r}: use oracle or model")
