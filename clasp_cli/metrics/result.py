"""The shape every success criterion returns, so an episode records them all the same way."""

from __future__ import annotations

from dataclasses import dataclass, fields


@dataclass(frozen=True, kw_only=True)
class MetricResult:
    """success, a one-line human reason, and the criterion's numbers (fields of the subclass).

    `values` gathers every field except success and reason as floats (booleans as 0.0 / 1.0), ready
    for a JSON record or a results table.
    """

    success: bool
    reason: str

    @property
    def values(self) -> dict[str, float]:
        """The criterion's measured numbers by name."""
        return {
            f.name: float(getattr(self, f.name)) for f in fields(self) if f.name not in ("success", "reason")
        }
