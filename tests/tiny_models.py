"""The smallest model sizes the perception tests train and save: seconds, not hours."""

from __future__ import annotations

from clasp_cli.perception.model import ModelConfig


def tiny_config(image_size: int = 64, patch_size: int = 16, max_frames: int = 1) -> ModelConfig:
    return ModelConfig(
        image_size=image_size,
        patch_size=patch_size,
        max_frames=max_frames,
        dim=16,
        depth=1,
        heads=2,
        decoder_dim=16,
        decoder_depth=1,
        decoder_heads=2,
        heatmap_size=16,
        head_channels=8,
        stem_channels=8,
    )
