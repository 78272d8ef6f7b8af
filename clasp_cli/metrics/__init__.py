"""Success criteria as pure numpy functions of particle positions (N, 3), world frame, table at z = 0.

Every `*_success` returns a MetricResult subclass (success, reason, and `values` by name); the
underlying measures are exported too. No pybullet, no torch. See docs/metrics.md.
"""

from clasp_cli.metrics.coverage import (
    DEFAULT_CELL,
    FLATTEN_THRESHOLD,
    CoverageResult,
    coverage_area,
    covered_cells,
    flatten_success,
    normalized_coverage,
    particle_radius_for,
)
from clasp_cli.metrics.fold import (
    DEFAULT_THICKNESS,
    FOLD_THRESHOLD,
    FoldLine,
    FoldResult,
    fold_error,
    fold_error_symmetric,
    fold_success,
    fold_target,
    garment_size,
    mirror_permutation,
)
from clasp_cli.metrics.hang import Hanger, HangResult, hang_success
from clasp_cli.metrics.place import Box, PlaceResult, place_success
from clasp_cli.metrics.result import MetricResult

__all__ = [
    "DEFAULT_CELL",
    "DEFAULT_THICKNESS",
    "FLATTEN_THRESHOLD",
    "FOLD_THRESHOLD",
    "Box",
    "CoverageResult",
    "FoldLine",
    "FoldResult",
    "HangResult",
    "Hanger",
    "MetricResult",
    "PlaceResult",
    "coverage_area",
    "covered_cells",
    "flatten_success",
    "fold_error",
    "fold_error_symmetric",
    "fold_success",
    "fold_target",
    "garment_size",
    "hang_success",
    "mirror_permutation",
    "normalized_coverage",
    "particle_radius_for",
    "place_success",
]
