"""The keypoint detector as used by `clasp detect` and `clasp run --keypoints model`.

    detector = Detector.load(None)            # the checkpoint shipped in the package
    keypoints = detector.detect(depth, "tshirt", camera)   # KeypointSet in pixels of `depth`

Detection runs on a single frame, as in the paper (the encoder was pre-trained on clips); a clip can
be given as (T, H, W) where the model was fine-tuned on clips, and its last frame is detected.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.garments.ontology import CATEGORIES, DESCRIPTORS, canonical_garment

if TYPE_CHECKING:
    from clasp_cli.perception.calibration import ScoreCalibration
    from clasp_cli.perception.silhouette_names import SilhouetteNaming

DEFAULT_CHECKPOINT = Path(__file__).resolve().parent / "checkpoints" / "keypoints-default.pt"
VISIBLE_THRESHOLD = 0.5


def default_checkpoint() -> Path:
    return DEFAULT_CHECKPOINT


@dataclass
class Detection:
    keypoints: KeypointSet
    prepared: Any  # preprocess.Prepared of the (last) frame
    category_scores: dict[str, float]


@dataclass
class ClipDetection:
    """Every channel of one network-input clip: uv (C, 2) pixels, peak (C,), visibility prob (C,), and
    the chosen pose's layout residual (one number for the clip)."""

    uv: np.ndarray
    peak: np.ndarray
    prob: np.ndarray
    residual: float


class Detector:
    def __init__(
        self,
        model,
        meta: dict[str, Any],
        path: Path,
        threads: int | None = None,
        pose_search: bool = True,
        silhouette_names: bool = True,
    ):
        self.model = model
        self.meta = meta
        self.path = path
        self.threads = threads
        # try the garment's four axis-aligned turns and keep the one that fits its canonical layout
        # (pose_search.py): names right under any in-plane pose, at one batch of four network passes
        self.pose_search = pose_search
        # on a look whose mask a flat outline of the category fits, keypoints the network misnamed or
        # misplaced are taken from the fitted outline (silhouette_names.py); `last_silhouette` says how
        self.silhouette_names = silhouette_names
        self.last_silhouette: SilhouetteNaming | None = None
        self.last_area_m2: float | None = None  # the last look's garment area (None: no camera scale)
        # The categories its heatmap channels were trained for: a checkpoint older than a garment card
        # lacks that card's channels (clasp_cli/perception/checkpoint.py).
        self.categories: tuple[str, ...] = tuple(meta.get("categories") or CATEGORIES)
        # Turns peaks into P(within its radius of the truth) as every keypoint's score (calibration.py);
        # None: the score is the raw heatmap peak. `load` reads the one beside the checkpoint.
        self.calibration: ScoreCalibration | None = None

    @classmethod
    def load(
        cls,
        checkpoint: str | Path | None = None,
        threads: int | None = None,
        pose_search: bool = True,
        silhouette_names: bool = True,
    ) -> Detector:
        """Load a keypoint checkpoint (None = the shipped default). Raises CheckpointError."""
        from clasp_cli.perception.checkpoint import CheckpointError, load_checkpoint, load_into
        from clasp_cli.perception.model import KeypointModel

        path = Path(checkpoint) if checkpoint is not None else DEFAULT_CHECKPOINT
        if checkpoint is None and not path.is_file():
            raise CheckpointError(f"the shipped checkpoint is missing ({path}); reinstall the package")
        payload = load_checkpoint(path, kind="keypoints")
        model = KeypointModel(payload["config"])
        load_into(model, payload["state_dict"], path)
        model.eval()
        meta = {**payload["meta"], "categories": list(payload["categories"])}
        detector = cls(model, meta, path, threads, pose_search, silhouette_names)
        from clasp_cli.perception.calibration import load_calibration

        detector.calibration = load_calibration(path)
        return detector

    @property
    def config(self):
        return self.model.config

    def detect(
        self, depth: np.ndarray, garment: str | None, camera: Any = None, spread_m2: float | None = None
    ) -> KeypointSet:
        return self.detect_full(depth, garment, camera, spread_m2).keypoints

    def detect_full(
        self, depth: np.ndarray, garment: str | None, camera: Any = None, spread_m2: float | None = None
    ) -> Detection:
        """``depth`` (H, W) metres (0 = missing) or a (T, H, W) clip; ``garment`` a category name or
        None to pick the category whose heatmaps peak highest; ``camera`` (optional, with ``fx``)
        lets the crop match the training images' metres per pixel. ``spread_m2``: the most table the
        garment has covered in this episode so far, where an episode knows it (observation.py's
        SpreadMemory): a towel covering much less is folded, and its rectangle does not name it
        (silhouette_names.py). `last_area_m2` is the area this look's garment covers (None unscaled)."""
        import torch

        from clasp_cli.perception.channels import channel_layout
        from clasp_cli.perception.inference import predict
        from clasp_cli.perception.preprocess import prepare_depth, validate_depth

        category = None
        if garment is not None:
            category = canonical_garment(garment)
            if category is None:
                raise ValueError(f"unknown garment {garment!r}; expected one of {', '.join(CATEGORIES)}")
            if category not in self.categories:
                from clasp_cli.perception.errors import CheckpointError

                raise CheckpointError(
                    f"the detector checkpoint {self.path.name} has no channels for {category!r}: it was "
                    f"trained for {', '.join(self.categories)}; fine-tune it with `clasp train keypoints "
                    f"--resume-from {self.path}` (new channels start from their neighbours'), or pass "
                    "keypoints yourself"
                )
        depth = np.asarray(depth)
        frames = depth[None] if depth.ndim == 2 else depth
        if frames.ndim != 3:
            raise ValueError(f"depth must be (H, W) or (T, H, W), got shape {depth.shape}")
        frames = frames[-self.config.max_frames :]
        fx = getattr(camera, "fx", None)
        mpp = self.meta.get("metres_per_pixel")
        prepared = [
            prepare_depth(
                validate_depth(f), self.config.image_size, metres_per_pixel=mpp, fx=fx, checked=True
            )
            for f in frames
        ]
        clip = torch.from_numpy(np.stack([p.input for p in prepared]))[None]
        if self.threads:
            torch.set_num_threads(self.threads)
        from clasp_cli.perception.pose_search import IMAGE_NAMED

        layout = channel_layout()
        scores: dict[str, float] = {}
        search = self.pose_search and category not in IMAGE_NAMED
        if category is None or not search:
            uv, peak, prob = predict(self.model, clip)
            scores = {c: float(np.clip(peak[0, layout[c]], 0, 1).mean()) for c in self.categories}
            if category is None:
                category = max(scores, key=scores.get)
        sl = layout[category]
        searched = self.pose_search and category not in IMAGE_NAMED  # the category is known by now
        if searched:
            uv, peak, prob = self._search_pose(clip[0].numpy(), sl)
        # only where the input is at the training scale: the outline's size is part of the test
        scaled = fx is not None and mpp is not None
        named = self._name_by_silhouette(clip[0, -1].numpy(), uv[0, sl], category, scaled, spread_m2)
        last = prepared[-1]
        source_uv = last.transform.to_source(named.uv if named else uv[0, sl])
        height, width = frames.shape[-2:]
        score = np.clip(peak[0, sl], 0.0, 1.0)
        if self.calibration is not None:  # P(within radius_px of the truth), not the raw peak
            residual = self.last_pose_residual if searched else float("nan")
            score = np.clip(self.calibration.probability(peak[0, sl], prob[0, sl], residual), 0.0, 1.0)
        visible = prob[0, sl] >= VISIBLE_THRESHOLD
        if named is not None:  # a flat garment: its outline keypoints all show; scores as measured
            from clasp_cli.perception.silhouette_names import AGREED_SCORE, MOVED_SCORE

            moved = np.array([n in named.moved for n in DESCRIPTORS[category]])
            score = np.where(moved, MOVED_SCORE, np.maximum(score, AGREED_SCORE))
            visible = visible | moved
        keypoints = {
            name: Keypoint(
                u=float(source_uv[i, 0]),
                v=float(source_uv[i, 1]),
                visible=bool(visible[i]),
                score=float(score[i]),
            )
            for i, name in enumerate(DESCRIPTORS[category])
        }
        result = KeypointSet(garment=category, image_size=(int(width), int(height)), keypoints=keypoints)
        return Detection(result, last, scores)

    def clip_keypoints(self, clip: np.ndarray, category: str) -> np.ndarray:
        """(C, 2) keypoints of a (T, S, S) network-input clip of a known garment, in its pixels, as
        `detect` names them (with the pose search where it applies)."""
        return self.clip_detection(clip, category).uv

    def clip_detection(self, clip: np.ndarray, category: str) -> ClipDetection:
        """`clip_keypoints` with the network's peak scores and visibility probabilities of every channel
        and the chosen pose's layout residual (NaN without the pose search)."""
        import torch

        from clasp_cli.perception.channels import channel_layout
        from clasp_cli.perception.inference import predict
        from clasp_cli.perception.pose_search import IMAGE_NAMED

        sl = channel_layout()[category]
        if self.pose_search and category not in IMAGE_NAMED:
            uv, peak, prob = self._search_pose(clip, sl)
            residual = self.last_pose_residual
        else:
            uv, peak, prob = predict(self.model, torch.from_numpy(clip)[None])
            residual = float("nan")
        # a network-input clip (a dataset's) is at the checkpoint's scale where it records one
        scaled = self.meta.get("metres_per_pixel") is not None
        named = self._name_by_silhouette(clip[-1], uv[0, sl], category, scaled)
        if named is not None:
            uv = uv.copy()
            uv[0, sl] = named.uv
        return ClipDetection(uv[0], peak[0], prob[0], residual)

    def _name_by_silhouette(
        self, frame: np.ndarray, uv: np.ndarray, category: str, scaled: bool, spread_m2: float | None = None
    ) -> SilhouetteNaming | None:
        """`uv` (the category's keypoints on the network-input `frame`) checked against the outline
        fitted to the frame's mask, where it fits a flat garment of the category's size
        (silhouette_names.py); None otherwise, always where the frame is not at the checkpoint's metres
        per pixel (`scaled` false: no camera scale given). A towel's names follow the image: its
        rectangle's corners are named by their image directions, and only where the network's corners
        show it spread out (silhouette_names.py)."""
        from clasp_cli.perception.silhouette_names import name_by_silhouette

        self.last_silhouette = self.last_area_m2 = None
        if not scaled:
            return None
        mpp = float(self.meta["metres_per_pixel"])  # the input's scale (`scaled`: known to be)
        mask = frame > 0
        self.last_area_m2 = float(mask.sum()) * mpp**2
        if not self.silhouette_names:
            return None
        self.last_silhouette = name_by_silhouette(
            uv, DESCRIPTORS[category], mask, mpp, category, spread_m2=spread_m2
        )
        return self.last_silhouette

    def _search_pose(self, clip: np.ndarray, channels: slice):
        """The network on the clip's four axis-aligned turns (one batch); the turn whose keypoints of
        `channels` fit the canonical layout best, mapped back to the input's pixels (pose_search.py)."""
        import torch

        from clasp_cli.perception.inference import predict
        from clasp_cli.perception.orientation import canonical_layout
        from clasp_cli.perception.pose_search import (
            apply_affine,
            layout_residual,
            principal_angle_deg,
            turn_clip,
            turn_matrices,
        )

        size = clip.shape[-1]
        identity = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        # the frame as it lies competes too: on a crumpled pile the axis says little about the garment
        turns = [(identity, identity), *turn_matrices(principal_angle_deg(clip[-1] > 0), size)]
        batch = torch.from_numpy(np.stack([turn_clip(clip, forward) for forward, _ in turns]))
        uv, peak, prob = predict(self.model, batch)
        reference = canonical_layout()[channels]
        best, best_residual = 0, float("inf")
        for k, (_, inverse) in enumerate(turns):
            uv[k] = apply_affine(uv[k], inverse)
            residual = layout_residual(reference, uv[k][channels])
            if residual < best_residual:
                best, best_residual = k, residual
        self.last_pose_residual = best_residual
        return uv[best : best + 1], peak[best : best + 1], prob[best : best + 1]
