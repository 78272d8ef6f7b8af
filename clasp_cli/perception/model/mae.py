"""Spatiotemporal masked auto-encoder (MAE-ST / VideoMAE style) over depth clips.

Random masking of spacetime patches; the encoder sees only the kept patches; a light decoder fills
mask tokens in and reconstructs every patch; the loss counts the masked patches only.
"""

from __future__ import annotations

import torch
from torch import nn

from clasp_cli.perception.model.config import ModelConfig
from clasp_cli.perception.model.vit import Block, ViTEncoder, _init_weights, spacetime_pos_embed


def random_masking(
    batch: int,
    tokens: int,
    ratio: float,
    generator: torch.Generator | None = None,
    shard: tuple[int, int] = (0, 1),
) -> tuple[torch.Tensor, torch.Tensor]:
    """Uniform random masking: kept indices (B, n_keep), sorted, and the mask (B, tokens), True = masked.

    n_keep = round(tokens x (1 - ratio)), at least one, so every sample keeps the same number of
    tokens and the batch stays rectangular. ``shard`` = (rank, world) of distributed training: the
    noise of the whole global batch is drawn and this rank's rows kept, so every rank's generator
    stays in the same state (one saved state resumes them all) and no two ranks share a mask.
    """
    if not 0.0 <= ratio < 1.0:
        raise ValueError(f"masking ratio must be in [0, 1), got {ratio}")
    keep_count = max(1, int(round(tokens * (1.0 - ratio))))
    rank, world = shard
    noise = torch.rand(batch * world, tokens, generator=generator)[rank * batch : (rank + 1) * batch]
    keep = torch.argsort(noise, dim=1)[:, :keep_count].sort(dim=1).values
    mask = torch.ones(batch, tokens, dtype=torch.bool)
    mask.scatter_(1, keep, False)
    return keep, mask


class MaskedAutoencoder(nn.Module):
    def __init__(self, config: ModelConfig):
        super().__init__()
        self.config = config
        self.encoder = ViTEncoder(config)
        d = config.decoder_dim
        self.decoder_embed = nn.Linear(config.dim, d)
        self.mask_token = nn.Parameter(torch.zeros(1, 1, d))
        self.decoder_blocks = nn.ModuleList(
            Block(d, config.decoder_heads, config.mlp_ratio) for _ in range(config.decoder_depth)
        )
        self.decoder_norm = nn.LayerNorm(d)
        self.decoder_pred = nn.Linear(d, config.patch_size**2)
        pos = spacetime_pos_embed(d, config.max_frames, config.grid)
        self.register_buffer("decoder_pos_embed", pos, persistent=False)
        for module in (self.decoder_embed, self.decoder_blocks, self.decoder_norm, self.decoder_pred):
            module.apply(_init_weights)
        nn.init.normal_(self.mask_token, std=0.02)

    def forward(
        self,
        clip: torch.Tensor,
        ratio: float = 0.75,
        generator: torch.Generator | None = None,
        shard: tuple[int, int] = (0, 1),
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Returns (loss, reconstruction (B, N, p*p) in target units, mask (B, N)). ``shard``: see
        `random_masking`."""
        target = self.encoder.patchify(clip)
        batch, tokens, _ = target.shape
        # drawn on the CPU: device-independent
        keep, mask = random_masking(batch, tokens, ratio, generator, shard)
        keep, mask = keep.to(clip.device), mask.to(clip.device)
        latent = self.encoder(clip, keep)
        x = self.decoder_embed(latent)
        full = self.mask_token.expand(batch, tokens, -1).clone()
        full.scatter_(1, keep[..., None].expand(-1, -1, x.shape[-1]), x)
        full = full + self.decoder_pos_embed[:tokens]
        for block in self.decoder_blocks:
            full = block(full)
        pred = self.decoder_pred(self.decoder_norm(full))
        if self.config.norm_pix_loss:
            # Per-patch normalised targets (MAE): the decoder must recover shape, not absolute height.
            mean = target.mean(dim=-1, keepdim=True)
            var = target.var(dim=-1, keepdim=True)
            target = (target - mean) / (var + 1e-6).sqrt()
        per_patch = ((pred - target) ** 2).mean(dim=-1)
        loss = (per_patch * mask).sum() / mask.sum().clamp_min(1)
        return loss, pred, mask
