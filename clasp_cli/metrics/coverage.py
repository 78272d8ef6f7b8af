"""Top-down coverage: how much table area the garment shades, the flattening criterion.

The footprint is rasterised on a fixed lattice of square cells (side `cell`, aligned with the frame's
axes and anchored at the frame's origin, not at the garment's bounding box): a cell counts as
covered when its centre lies within `particle_radius` of some particle's (x, y). Area = covered cells
x cell^2. SoftGym measures coverage the same way with squares around each particle on a 100 x 100 grid
over the garment's bounding box; discs on a fixed cell size make the value independent of the
garment's extent and of its rotation (to within a cell).

Only the set of covered cells is kept (no dense image), so far-flung particles of an exploded
simulation cost memory in proportion to the particle count, not to their spread.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from clasp_cli.metrics._geometry import as_points, median_spacing
from clasp_cli.metrics.result import MetricResult

DEFAULT_CELL = 0.005  # m: a quarter of the simulated cloth's 17 mm node spacing
FLATTEN_THRESHOLD = 0.9  # flattened: spread to within 10% of the flat footprint
Bounds = tuple[float, float, float, float]  # x_min, x_max, y_min, y_max

# Particles processed at once when marking discs: bounds the temporary arrays to a few MB.
_CHUNK_ENTRIES = 2_000_000


def covered_cells(
    points: ArrayLike, particle_radius: float, cell: float = DEFAULT_CELL, bounds: Bounds | None = None
) -> np.ndarray:
    """Integer (i, j) indices (M, 2) of the cells covered by the particles' discs, each once.

    Cell (i, j) spans [i cell, (i+1) cell) x [j cell, (j+1) cell). With `bounds`, only cells whose
    centre lies inside the rectangle count.
    """
    xy = as_points(points)[:, :2]
    if not particle_radius > 0:
        raise ValueError(f"particle_radius must be positive, got {particle_radius!r}")
    if not cell > 0:
        raise ValueError(f"cell must be positive, got {cell!r}")
    k = int(np.ceil(particle_radius / cell)) + 1
    di, dj = np.meshgrid(np.arange(-k, k + 1), np.arange(-k, k + 1), indexing="ij")
    stencil = np.stack([di.ravel(), dj.ravel()], axis=1)  # (S, 2) cell offsets around a particle
    home = np.floor(xy / cell).astype(np.int64)  # (N, 2) cell holding each particle
    chunk = max(1, _CHUNK_ENTRIES // len(stencil))
    found = []
    for start in range(0, len(xy), chunk):
        cells = home[start : start + chunk, None, :] + stencil[None]  # (n, S, 2)
        centres = (cells + 0.5) * cell
        inside = ((centres - xy[start : start + chunk, None, :]) ** 2).sum(axis=2) <= particle_radius**2
        found.append(cells[inside])
    cells = np.concatenate(found)
    # Deduplicate through one int64 key per cell (much faster than np.unique over rows).
    lo = cells.min(axis=0)
    span = cells[:, 1].max() - lo[1] + 1
    keys = np.unique((cells[:, 0] - lo[0]) * span + (cells[:, 1] - lo[1]))
    cells = np.stack([keys // span + lo[0], keys % span + lo[1]], axis=1)
    if bounds is not None:
        x0, x1, y0, y1 = bounds
        c = (cells + 0.5) * cell
        cells = cells[(c[:, 0] >= x0) & (c[:, 0] <= x1) & (c[:, 1] >= y0) & (c[:, 1] <= y1)]
    return cells


def coverage_area(
    points: ArrayLike, particle_radius: float, cell: float = DEFAULT_CELL, bounds: Bounds | None = None
) -> float:
    """Top-down covered area in m^2 of particles (N, 3) or (N, 2), each a disc of `particle_radius`.

    A = |{cells c : min_i ||centre(c) - (x_i, y_i)|| <= r}| * cell^2, optionally only cells within `bounds`.
    """
    return float(len(covered_cells(points, particle_radius, cell, bounds))) * cell * cell


def normalized_coverage(
    points: ArrayLike, flat_points: ArrayLike, particle_radius: float, cell: float = DEFAULT_CELL
) -> float:
    """coverage_area(points) / coverage_area(flat_points): 1 when flat, about 0.5 folded in half."""
    return coverage_area(points, particle_radius, cell) / coverage_area(flat_points, particle_radius, cell)


def particle_radius_for(flat_points: ArrayLike) -> float:
    """A disc radius that leaves no holes in the flat garment: 0.75 x the median neighbour spacing.

    On a square lattice of spacing h the point farthest from every node is a cell's centre, h / sqrt(2)
    = 0.707 h away; 0.75 h covers it with a little slack for stretch. Irregular meshes may need more.
    """
    xy = as_points(flat_points, "flat_points")[:, :2]
    return 0.75 * median_spacing(xy)


@dataclass(frozen=True, kw_only=True)
class CoverageResult(MetricResult):
    """Flattening: normalized_coverage = coverage / flat_coverage, success when >= the threshold."""

    normalized_coverage: float
    coverage: float
    flat_coverage: float


def flatten_success(
    points: ArrayLike,
    flat_points: ArrayLike,
    particle_radius: float,
    threshold: float = FLATTEN_THRESHOLD,
    cell: float = DEFAULT_CELL,
) -> CoverageResult:
    """Flattening succeeds when the garment covers at least `threshold` of its flat footprint."""
    covered = coverage_area(points, particle_radius, cell)
    flat = coverage_area(flat_points, particle_radius, cell)
    ratio = covered / flat
    ok = ratio >= threshold
    verdict = "flat enough" if ok else "not flat enough"
    return CoverageResult(
        success=bool(ok),
        reason=f"{verdict}: covers {ratio:.1%} of the flat footprint (threshold {threshold:.0%})",
        normalized_coverage=ratio,
        coverage=covered,
        flat_coverage=flat,
    )
