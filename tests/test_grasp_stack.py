"""A gripper closing on a folded garment takes the whole stack under it, not only one layer."""

from __future__ import annotations

import numpy as np

from clasp_cli.sim.grippers import Grippers, layers_under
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


def two_sheets() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two square sheets of two triangles each, one 6 mm above the other and shifted so that none of the
    top sheet's nodes lies within 1.5 cm of (0, 0): a layer under the fingers without a node there."""
    square = np.array([[-0.02, -0.02], [0.02, -0.02], [0.02, 0.02], [-0.02, 0.02]])
    bottom = np.c_[square, np.full(4, 0.003)]
    top = np.c_[square * 1.0 + [0.005, 0.0], np.full(4, 0.009)]
    nodes = np.vstack([bottom, top])
    faces = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
    edges = np.array([[0, 1], [1, 2], [2, 3], [3, 0], [0, 2], [4, 5], [5, 6], [6, 7], [7, 4], [4, 6]])
    return nodes, edges, faces


def test_the_stack_grasp_holds_a_layer_whose_cloth_not_node_lies_under_the_fingers():
    nodes, edges, faces = two_sheets()
    point = np.array([0.0, 0.0, 0.01])
    assert np.linalg.norm(nodes[:, :2] - point[:2], axis=1).min() > 0.015  # no node under the fingers
    with_faces = Grippers(Hands(), Workspace(), edges, faces)
    held = with_faces.grasp("left", point, 0.03, nodes, stack_radius=0.015)
    layers = {0 if i < 4 else 1 for i in held.nodes}
    assert held.ok and layers == {0, 1}
    assert layers_under(nodes, faces, point, 0.0).tolist() == [0, 4]  # per triangle, its nearest vertex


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


def test_a_fold_lifts_the_grasped_edge_only_a_little_before_carrying_it():
    """The moveto arc turns the edge about the fold line; lifting it 10 cm straight up first dragged the
    unmoved part of a small folded stack 4.3 cm toward the fold (the towel's third fold, issue 12)."""
    from clasp_cli.dsl.primitive_spec import default_primitives

    grasp = default_primitives()["grasp"]
    assert grasp.param("lift_height", "fold") <= 0.04 < grasp.param("lift_height", "flatten")
