"""A gripper closing on a folded garment takes the whole stack under it, not only one layer."""

from __future__ import annotations

import numpy as np

from clasp_cli.sim.grippers import Grippers
from clasp_cli.sim.params import Workspace


class Hands:
    def place(self, arm, point):
        pass

    def attach(self, arm, nodes):
        return list(nodes)

    def detach(self, arm):
        pass


def folded_strip() -> tuple[np.ndarray, np.ndarray]:
    """Two layers of a strip folded over at x = 0: nodes 0-4 on the table, 5-9 on top, 6 mm up; the
    layers are joined only at the fold (node 4 - node 5), so near the free end they share no edge."""
    bottom = np.array([[x, 0.0, 0.003] for x in (0.16, 0.12, 0.08, 0.04, 0.0)])
    top = np.array([[x, 0.0, 0.009] for x in (0.0, 0.04, 0.08, 0.12, 0.16)])
    nodes = np.vstack([bottom, top])
    edges = np.array([[i, i + 1] for i in range(9)])
    return nodes, edges


def test_the_stack_grasp_holds_every_layer_under_the_fingers():
    nodes, edges = folded_strip()
    grippers = Grippers(Hands(), Workspace(), edges)
    held = grippers.grasp("left", np.array([0.16, 0.0, 0.005]), 0.025, nodes, stack_radius=0.015)
    assert held.ok and set(held.nodes) == {0, 9}  # the bottom layer's end and the layer folded onto it


def test_without_a_stack_radius_only_the_nearest_layer_is_held():
    nodes, edges = folded_strip()
    grippers = Grippers(Hands(), Workspace(), edges)
    held = grippers.grasp("left", np.array([0.16, 0.0, 0.005]), 0.025, nodes)
    assert held.ok and set(held.nodes) == {0}


def test_the_stack_grasp_leaves_what_the_other_gripper_holds():
    nodes, edges = folded_strip()
    grippers = Grippers(Hands(), Workspace(), edges)
    assert grippers.grasp("right", np.array([0.16, 0.0, 0.009]), 0.004, nodes).nodes == [9]
    held = grippers.grasp("left", np.array([0.16, 0.0, 0.005]), 0.025, nodes, stack_radius=0.015)
    assert set(held.nodes) == {0}


def test_the_grasp_primitive_asks_for_the_stack_in_folds():
    from clasp_cli.dsl.primitive_spec import default_primitives

    assert default_primitives()["grasp"].param("stack_radius", "fold") > 0


def test_folds_take_the_stack_and_the_other_families_one_layer():
    from clasp_cli.dsl.models import KeypointArg, Step
    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.dsl.scene import SceneSpec
    from clasp_cli.primitives import ArmState, ExpandContext, GripperOp, Grounding, expand_step

    grounding = Grounding({"top left": np.array([-0.2, 0.15, 0.003])}, SceneSpec())
    step = Step(primitive="grasp", args=[KeypointArg(name="top left")])
    spec = default_primitives()["grasp"]
    radii = {}
    for family in ("fold", "flatten", "hang", "place"):
        phases = expand_step(step, ExpandContext(spec, grounding, ArmState(), family))
        radii[family] = next(p.stack_radius for p in phases if isinstance(p, GripperOp))
    assert radii == {"fold": 0.015, "flatten": 0.0, "hang": 0.0, "place": 0.0}
