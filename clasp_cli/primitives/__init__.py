"""The action primitives library: each validated Step + grounded 3-D points -> phases of arm motion.

Code here pairs with the specs in the top-level primitives/ folder (their parameters and defaults).
Waypoints are computed from keypoints, so one plan adapts to any garment size and pose.
"""

from clasp_cli.primitives.base import (
    ARMS_ORDER,
    HOME,
    ArmState,
    DrapeCheck,
    ExpandContext,
    GripperOp,
    Motion,
    Phase,
    PrimitiveError,
    Settle,
)
from clasp_cli.primitives.locate import Grounding
from clasp_cli.primitives.registry import IMPLEMENTATIONS, expand_step

__all__ = [
    "ARMS_ORDER",
    "HOME",
    "IMPLEMENTATIONS",
    "ArmState",
    "DrapeCheck",
    "ExpandContext",
    "GripperOp",
    "Grounding",
    "Motion",
    "Phase",
    "PrimitiveError",
    "Settle",
    "expand_step",
]
