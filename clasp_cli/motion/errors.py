"""The one error the motion layer raises for motions it cannot time."""

from __future__ import annotations


class InfeasibleMotion(ValueError):
    """No trajectory meets the request: invalid limits, a degenerate path, or TOPP-RA found no solution.

    A ValueError, so callers that validate inputs generically still catch it.
    """
