"""All sizes of the networks in one serialisable record (stored in every checkpoint)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields


def _ontology_channels() -> int:
    from clasp_cli.perception.channels import num_channels

    return num_channels()


@dataclass(frozen=True)
class ModelConfig:
    # Input and tokens: a (T, H, W) depth clip is cut into patch x patch squares per frame (tubelets of
    # one frame, so that a single frame is a valid input of a sequence-pretrained encoder).
    image_size: int = 224
    patch_size: int = 16
    max_frames: int = 4
    # Encoder (ViT-Tiny scale by default: sized for about an hour of training on 2 CPU cores).
    dim: int = 192
    depth: int = 6
    heads: int = 3
    mlp_ratio: float = 4.0
    # MAE reconstruction decoder (pre-training only, light as in MAE).
    decoder_dim: int = 128
    decoder_depth: int = 2
    decoder_heads: int = 4
    norm_pix_loss: bool = True
    # Keypoint head: token grid -> bilinear upsampling to heatmap_size, plus a shallow image stem at
    # heatmap resolution so peaks can be placed finer than a 16-pixel patch.
    heatmap_size: int = 56
    head_channels: int = 32
    stem_channels: int = 16
    # One heatmap per descriptor of every garment card (perception/channels.py).
    num_keypoints: int = field(default_factory=_ontology_channels)
    # An auxiliary linear read-out of the garment's orientation from the mean token (training signal
    # for the naming of sides, see perception/orientation.py); off in the first checkpoints.
    orientation_head: bool = False

    @property
    def grid(self) -> int:
        return self.image_size // self.patch_size

    @property
    def stride(self) -> float:
        return self.image_size / self.heatmap_size

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> ModelConfig:
        known = {f.name for f in fields(cls)}
        unknown = set(data) - known
        if unknown:
            raise ValueError(f"unknown model config keys: {', '.join(sorted(unknown))}")
        return cls(**data)

    def validate(self) -> None:
        if self.image_size % self.patch_size:
            raise ValueError("image_size must be a multiple of patch_size")
        if self.dim % self.heads or self.decoder_dim % self.decoder_heads:
            raise ValueError("dim must be a multiple of heads (and decoder_dim of decoder_heads)")
        ratio = self.heatmap_size / self.grid
        if ratio < 1 or ratio != int(ratio) or int(ratio) & (int(ratio) - 1):
            raise ValueError("heatmap_size must be the token grid times a power of two")
        if self.image_size % self.heatmap_size:
            raise ValueError("image_size must be a multiple of heatmap_size")
