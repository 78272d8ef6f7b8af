"""A plain ViT encoder over spacetime patches that can encode a subset of its tokens (MAE).

Position embeddings are fixed sine-cosine tables (spatial 2-D plus temporal 1-D), as in MAE: nothing
to learn, and the same table serves clips of any length up to max_frames.
"""

from __future__ import annotations

import math

import torch
from torch import nn
from torch.nn import functional as F

from clasp_cli.perception.model.config import ModelConfig


def sincos_1d(dim: int, positions: torch.Tensor) -> torch.Tensor:
    """(N,) positions -> (N, dim) sine-cosine features."""
    half = dim // 2
    freq = torch.exp(-math.log(10000.0) * torch.arange(half, dtype=torch.float64) / half)
    angles = positions.to(torch.float64)[:, None] * freq[None, :]
    return torch.cat([torch.sin(angles), torch.cos(angles)], dim=1).float()


def spacetime_pos_embed(dim: int, frames: int, grid: int) -> torch.Tensor:
    """(frames * grid * grid, dim): frame-major token order, rows then columns within a frame."""
    ys, xs = torch.meshgrid(torch.arange(grid), torch.arange(grid), indexing="ij")
    spatial = torch.cat([sincos_1d(dim // 2, ys.flatten()), sincos_1d(dim // 2, xs.flatten())], dim=1)
    temporal = sincos_1d(dim, torch.arange(frames)) * 0.5
    return (temporal[:, None, :] + spatial[None, :, :]).reshape(frames * grid * grid, dim)


class Block(nn.Module):
    def __init__(self, dim: int, heads: int, mlp_ratio: float):
        super().__init__()
        self.heads = heads
        self.norm1 = nn.LayerNorm(dim)
        self.qkv = nn.Linear(dim, dim * 3)
        self.proj = nn.Linear(dim, dim)
        self.norm2 = nn.LayerNorm(dim)
        hidden = int(dim * mlp_ratio)
        self.mlp = nn.Sequential(nn.Linear(dim, hidden), nn.GELU(), nn.Linear(hidden, dim))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        batch, tokens, dim = x.shape
        qkv = self.qkv(self.norm1(x)).reshape(batch, tokens, 3, self.heads, dim // self.heads)
        q, k, v = qkv.permute(2, 0, 3, 1, 4)
        attended = F.scaled_dot_product_attention(q, k, v)
        x = x + self.proj(attended.transpose(1, 2).reshape(batch, tokens, dim))
        return x + self.mlp(self.norm2(x))


class ViTEncoder(nn.Module):
    def __init__(self, config: ModelConfig):
        super().__init__()
        config.validate()
        self.config = config
        p = config.patch_size
        self.patch_embed = nn.Linear(p * p, config.dim)
        self.blocks = nn.ModuleList(
            Block(config.dim, config.heads, config.mlp_ratio) for _ in range(config.depth)
        )
        self.norm = nn.LayerNorm(config.dim)
        pos = spacetime_pos_embed(config.dim, config.max_frames, config.grid)
        self.register_buffer("pos_embed", pos, persistent=False)
        self.apply(_init_weights)

    def patchify(self, clip: torch.Tensor) -> torch.Tensor:
        """(B, T, H, W) -> (B, T * g * g, p * p) in the token order of the position table."""
        batch, frames, height, width = clip.shape
        p, g = self.config.patch_size, self.config.grid
        if height != self.config.image_size or width != self.config.image_size:
            raise ValueError(f"expected {self.config.image_size}x{self.config.image_size} frames")
        if frames > self.config.max_frames:
            raise ValueError(f"clip of {frames} frames; the model takes at most {self.config.max_frames}")
        patches = clip.reshape(batch, frames, g, p, g, p).permute(0, 1, 2, 4, 3, 5)
        return patches.reshape(batch, frames * g * g, p * p)

    def forward(self, clip: torch.Tensor, keep: torch.Tensor | None = None) -> torch.Tensor:
        """Encode a clip; with ``keep`` (B, n) token indices, only those tokens are embedded and attended
        (the MAE encoder never sees masked patches, which is what makes pre-training cheap)."""
        patches = self.patchify(clip)
        tokens = patches.shape[1]
        x = self.patch_embed(patches) + self.pos_embed[:tokens]
        if keep is not None:
            x = torch.gather(x, 1, keep[..., None].expand(-1, -1, x.shape[-1]))
        for block in self.blocks:
            x = block(x)
        return self.norm(x)


def _init_weights(module: nn.Module) -> None:
    if isinstance(module, nn.Linear):
        nn.init.xavier_uniform_(module.weight)
        if module.bias is not None:
            nn.init.zeros_(module.bias)
    elif isinstance(module, nn.LayerNorm):
        nn.init.ones_(module.weight)
        nn.init.zeros_(module.bias)
