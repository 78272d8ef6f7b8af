"""Gaussian target heatmaps and their decoding to sub-pixel keypoints.

Coordinates: image pixel u (column) and v (row) with pixel centres at integers, as in KeypointSet.
A heatmap of stride s (image 224, heatmap 56 -> s = 4) has cell centres at image coordinate
s * (x + 0.5) - 0.5, so the two conversions below are exact inverses.
"""

from __future__ import annotations

import torch


def image_to_heatmap(uv: torch.Tensor, stride: float) -> torch.Tensor:
    return (uv + 0.5) / stride - 0.5


def heatmap_to_image(xy: torch.Tensor, stride: float) -> torch.Tensor:
    return (xy + 0.5) * stride - 0.5


def gaussian_targets(xy: torch.Tensor, size: tuple[int, int], sigma: float) -> torch.Tensor:
    """Unit-peak Gaussians at heatmap coordinates ``xy`` (..., K, 2) -> (..., K, H, W).

    The peak sits at the exact (sub-cell) coordinate, so decoding can recover it below cell precision.
    """
    height, width = size
    xs = torch.arange(width, dtype=xy.dtype, device=xy.device)
    ys = torch.arange(height, dtype=xy.dtype, device=xy.device)
    dx = (xs - xy[..., 0:1]) ** 2  # (..., K, W)
    dy = (ys - xy[..., 1:2]) ** 2  # (..., K, H)
    return torch.exp(-(dy[..., :, None] + dx[..., None, :]) / (2.0 * sigma**2))


def decode_heatmaps(heatmaps: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(B, K, H, W) -> heatmap coordinates (B, K, 2) and peak values (B, K).

    Arg-max, then a quadratic fit of the log-heatmap through the peak and its two neighbours along
    each axis: exact for a Gaussian peak, and a parabola fit of the raw values where the peak is flat
    or non-positive (a network's heatmap is not always a clean Gaussian).
    """
    batch, channels, height, width = heatmaps.shape
    flat = heatmaps.reshape(batch, channels, -1)
    peak, index = flat.max(dim=-1)
    iy = torch.div(index, width, rounding_mode="floor")
    ix = index - iy * width

    def neighbour(dy: int, dx: int) -> torch.Tensor:
        y = (iy + dy).clamp(0, height - 1)
        x = (ix + dx).clamp(0, width - 1)
        return flat.gather(-1, (y * width + x).unsqueeze(-1)).squeeze(-1)

    def offset(minus: torch.Tensor, centre: torch.Tensor, plus: torch.Tensor) -> torch.Tensor:
        positive = (minus > 0) & (centre > 0) & (plus > 0)
        eps = 1e-12
        lm, lc, lp = (torch.log(t.clamp_min(eps)) for t in (minus, centre, plus))
        log_curv = lm - 2 * lc + lp
        raw_curv = minus - 2 * centre + plus
        use_log = positive & (log_curv < -eps)
        num = torch.where(use_log, lp - lm, plus - minus)
        den = torch.where(use_log, log_curv, raw_curv)
        result = torch.where(den < -eps, -0.5 * num / den.clamp(max=-eps), torch.zeros_like(num))
        return result.clamp(-1.0, 1.0)

    centre = peak
    ox = offset(neighbour(0, -1), centre, neighbour(0, 1))
    oy = offset(neighbour(-1, 0), centre, neighbour(1, 0))
    # At the border a neighbour is the peak itself; the fit is then meaningless, so keep the cell.
    ox = torch.where((ix == 0) | (ix == width - 1), torch.zeros_like(ox), ox)
    oy = torch.where((iy == 0) | (iy == height - 1), torch.zeros_like(oy), oy)
    xy = torch.stack([ix.to(heatmaps.dtype) + ox, iy.to(heatmaps.dtype) + oy], dim=-1)
    return xy, peak


def peak_weighted_mse(
    pred: torch.Tensor, target: torch.Tensor, weight: torch.Tensor, peak_weight: float = 20.0
) -> torch.Tensor:
    """Mean over supervised channels of (pred - target)^2 x (1 + peak_weight x target).

    Plain MSE is dominated by the empty background and stays near the all-zero answer for a long time
    on small budgets (shared/reference/cpu-training-facts.md); weighting the peak region fixes that.
    ``weight`` (B, K) is 0 for channels a sample does not supervise (other categories, keypoints
    outside the image) and scales the rest (occluded keypoints count less than visible ones).
    """
    per_pixel = (pred - target) ** 2 * (1.0 + peak_weight * target)
    per_channel = per_pixel.mean(dim=(-2, -1))
    return (per_channel * weight).sum() / weight.gt(0).sum().clamp_min(1)
