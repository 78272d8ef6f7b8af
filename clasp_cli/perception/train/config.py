"""Training settings, stored in the resumable state so a `--resume` continues the same run."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields


@dataclass(frozen=True)
class TrainConfig:
    stage: str  # "pretrain" (MAE reconstruction) or "keypoints" (heatmap fine-tuning)
    steps: int = 2000
    batch_size: int = 16
    lr: float = 1e-3
    weight_decay: float = 0.05
    warmup: float = 0.05  # share of steps with a linear learning-rate ramp, then cosine to 0
    seed: int = 0
    frames: int = 2  # clip length fed to the encoder (pretrain: a spacetime clip; keypoints: 1)
    mask_ratio: float = 0.75
    sigma: float = 1.5  # target Gaussian, in heatmap cells (1.5 cells = 6 pixels at 224 / 56)
    peak_weight: float = 20.0
    occluded_weight: float = 0.5  # occluded keypoints are still located from shape, less reliably
    visibility_weight: float = 0.1
    orientation_weight: float = 0.0  # > 0: also regress the garment's orientation (perception/orientation.py)
    save_every: int = 100
    eval_every: int = 500
    eval_frames: int = 256

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> TrainConfig:
        known = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in data.items() if k in known})

    def schedule_free_dict(self) -> dict:
        """The settings a resumed run must share with the original (steps may be extended)."""
        data = self.to_dict()
        for key in ("steps", "save_every", "eval_every", "eval_frames"):
            data.pop(key)
        return data
