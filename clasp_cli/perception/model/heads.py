"""ViTPose-like keypoint head on the ViT encoder: tokens -> grid -> upsampling -> heatmaps.

Two maps per keypoint channel: the heatmap, and a visibility logit read at the heatmap's peak (is the
keypoint seen, or covered by another layer of cloth).
"""

from __future__ import annotations

import math

import torch
from torch import nn
from torch.nn import functional as F

from clasp_cli.perception.model.config import ModelConfig
from clasp_cli.perception.model.vit import ViTEncoder


def _conv_block(cin: int, cout: int) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(cin, cout, 3, padding=1), nn.GroupNorm(8, cout), nn.GELU())


class KeypointHead(nn.Module):
    def __init__(self, config: ModelConfig):
        super().__init__()
        self.config = config
        c = config.head_channels
        self.norm = nn.LayerNorm(config.dim)
        self.proj = nn.Conv2d(config.dim, 2 * c, 1)
        steps = int(math.log2(config.heatmap_size // config.grid))
        widths = [2 * c] + [c] * steps
        self.ups = nn.ModuleList(_conv_block(widths[i], widths[i + 1]) for i in range(steps))
        # A shallow stem on the depth frame at heatmap resolution: patch tokens are 16 pixels wide,
        # the stem brings back the edges and corners that pin a keypoint below a patch.
        s = config.stem_channels
        stride = config.image_size // config.heatmap_size
        self.stem = nn.Sequential(
            nn.Conv2d(1, s, stride, stride=stride), nn.GELU(), nn.Conv2d(s, s, 3, padding=1), nn.GELU()
        )
        self.fuse = _conv_block(c + s, c)
        self.out = nn.Conv2d(c, 2 * config.num_keypoints, 1)
        nn.init.zeros_(self.out.bias)

    def forward(self, tokens: torch.Tensor, frame: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """tokens (B, g*g, dim) of one frame, frame (B, H, W) -> heatmaps, visibility logits (B, K, h, w)."""
        g = self.config.grid
        x = self.norm(tokens).transpose(1, 2).reshape(tokens.shape[0], -1, g, g)
        x = self.proj(x)
        for up in self.ups:
            x = up(F.interpolate(x, scale_factor=2, mode="bilinear", align_corners=False))
        x = self.fuse(torch.cat([x, self.stem(frame[:, None])], dim=1))
        out = self.out(x)
        k = self.config.num_keypoints
        return out[:, :k], out[:, k:]


class KeypointModel(nn.Module):
    """Encoder + keypoint head. Input (B, T, H, W) clip; keypoints are those of the last frame."""

    def __init__(self, config: ModelConfig):
        super().__init__()
        self.config = config
        self.encoder = ViTEncoder(config)
        self.head = KeypointHead(config)
        self.orientation = (
            nn.Sequential(nn.LayerNorm(config.dim), nn.Linear(config.dim, 2))
            if config.orientation_head
            else None
        )

    def forward(self, clip: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Heatmaps and visibility logits (B, K, h, w) (forward_all without the orientation read-out)."""
        tokens = self.encoder(clip)
        return self.head(tokens[:, -(self.config.grid**2) :], clip[:, -1])

    def forward_all(self, clip: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor | None]:
        """Heatmaps, visibility logits and, with the orientation head, (B, 2) (cos, sin) estimates."""
        tokens = self.encoder(clip)
        per_frame = self.config.grid**2
        last = tokens[:, -per_frame:]
        heat, vis = self.head(last, clip[:, -1])
        orientation = self.orientation(last.mean(dim=1)) if self.orientation is not None else None
        return heat, vis, orientation
