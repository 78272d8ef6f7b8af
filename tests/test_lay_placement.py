"""lay(): where the laid-out garment ends up. Its hanging end touches the table first and friction keeps
it there while the rest is laid back, so the touch point and the laid edge straddle the table's centre
(the camera's view): a laid garment the camera cannot see whole makes the loop's coverage estimate read
low (trousers 30-38% outside the image before, the estimate 0.62 at a true 0.95; issue 11)."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.dsl.models import Step
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.primitives import ArmState, ExpandContext, Grounding, expand_step
from clasp_cli.primitives.base import Motion


def _lay(hang: float) -> dict[str, Motion]:
    """The lay() motions of a garment held at its top edge (0.4 m long), `hang` metres deep when flat."""
    flat = {
        "left waist": np.array([0.0, 0.0]),
        "right waist": np.array([0.4, 0.0]),
        "crotch": np.array([0.2, hang]),
    }
    state = ArmState()
    state.positions = {"left": np.array([-0.2, 0.0, 0.8]), "right": np.array([0.2, 0.0, 0.8])}
    state.held = {"left": "left waist", "right": "right waist"}
    grounding = Grounding({}, SceneSpec(), flat=flat)
    phases = expand_step(
        Step(primitive="lay", args=[]), ExpandContext(default_primitives()["lay"], grounding, state)
    )
    return {p.label: p for p in phases if isinstance(p, Motion)}


@pytest.mark.parametrize("hang", [0.35, 0.6, 0.75])
def test_the_touch_point_and_the_laid_edge_straddle_the_table_centre(hang):
    motions = _lay(hang)
    touch_y = float(motions["lower"].waypoints["left"][-1][1])
    laid_y = float(motions["lay back"].waypoints["left"][-1][1])
    assert touch_y > 0 > laid_y
    assert touch_y == pytest.approx(-laid_y, abs=1e-9)


@pytest.mark.parametrize("hang", [0.35, 0.6, 0.75])
def test_the_garment_is_laid_inside_the_cameras_view(hang):
    """The default camera sees 0.9 m of table: the touch point lies well inside it, with the laid length
    (about the hanging length, 1.2 x the flat extent) on this side."""
    touch_y = float(_lay(hang)["lower"].waypoints["left"][-1][1])
    assert touch_y < 0.45
