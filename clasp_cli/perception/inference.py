"""The network at run time: model-input clips to keypoint positions, peaks and visibility.

Detection (detector.py) and the training loop's evaluation both call `predict`; it lives here so that
detecting imports nothing of training.
"""

from __future__ import annotations

import numpy as np
import torch

from clasp_cli.perception.heatmaps import decode_heatmaps, heatmap_to_image
from clasp_cli.perception.model import KeypointModel


@torch.inference_mode()
def predict(model: KeypointModel, inputs: torch.Tensor) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Model-input clips (B, T, S, S) -> uv (B, C, 2) pixels, peak (B, C), visibility prob (B, C)."""
    heat, vis = model(inputs.to(next(model.parameters()).device))
    heat, vis = heat.float().cpu(), vis.float().cpu()
    xy, peak = decode_heatmaps(heat)
    size = heat.shape[-1]
    cell = xy.round().long().clamp(0, size - 1)
    index = (cell[..., 1] * size + cell[..., 0]).unsqueeze(-1)
    prob = torch.sigmoid(vis.flatten(2).gather(-1, index).squeeze(-1))
    uv = heatmap_to_image(xy, model.config.stride)
    return uv.numpy(), peak.numpy(), prob.numpy()
