"""The PyBullet backend: one DIRECT client with the rigid parts, a mass-spring cloth and two gripper bodies.

The parameters and their measurements are in clasp_cli/sim/params.py and docs/sim.md; the plumbing
(client, rigid bodies, soft body, node read-out) in clasp_cli/sim/world.py.
"""

from __future__ import annotations

import numpy as np

from clasp_cli.sim import world
from clasp_cli.sim.grippers import ARMS, HOME
from clasp_cli.sim.physics import ClothPhysics, PhysicsSetup


class PyBulletHands:
    """Massless bodies without collision shape (so they never push the cloth), moved by
    resetBasePositionAndOrientation, which they track exactly; soft-body anchors hold the nodes."""

    def __init__(self, p, client: int, cloth: int):
        self._p, self._client, self._cloth = p, client, cloth
        self._anchors: dict[str, list[int]] = {arm: [] for arm in ARMS}
        self._bodies = {
            arm: p.createMultiBody(
                baseMass=0.0,
                baseCollisionShapeIndex=-1,
                baseVisualShapeIndex=-1,
                basePosition=list(HOME[arm]),
                physicsClientId=client,
            )
            for arm in ARMS
        }

    def place(self, arm: str, point: np.ndarray) -> None:
        self._p.resetBasePositionAndOrientation(
            self._bodies[arm], (float(point[0]), float(point[1]), float(point[2])), (0.0, 0.0, 0.0, 1.0),
            physicsClientId=self._client,
        )  # fmt: skip

    def attach(self, arm: str, nodes: list[int]) -> list[int]:
        for node in nodes:  # an anchor keeps the node at its current offset from the gripper body
            anchor = self._p.createSoftBodyAnchor(
                self._cloth, node, self._bodies[arm], -1, physicsClientId=self._client
            )
            self._anchors[arm].append(anchor)
        return list(nodes)

    def detach(self, arm: str) -> None:
        for anchor in self._anchors[arm]:
            self._p.removeConstraint(anchor, physicsClientId=self._client)
        self._anchors[arm] = []


class PyBulletPhysics(ClothPhysics):
    def __init__(self, setup: PhysicsSetup):
        import pybullet as p  # here, not at module level: importing clasp_cli.sim must stay light

        super().__init__(setup)
        self._p = p
        self._client: int | None = world.connect(p, setup.dt, setup.params.gravity)
        try:
            world.add_rigid(p, self._client, setup.parts, setup.params.table_friction)
            self._cloth = world.load_cloth(p, self._client, setup.obj_text, setup.mass, setup.params)
            self._ready(PyBulletHands(p, self._client, self._cloth))
        except BaseException:
            self.close()
            raise

    def _advance(self) -> None:
        self._p.stepSimulation(physicsClientId=self._client)

    def _read_nodes(self) -> np.ndarray:
        assert self._client is not None  # None only once closed
        return world.read_nodes(self._p, self._client, self._cloth)

    def _write_nodes(self, positions: np.ndarray) -> None:
        assert self._client is not None
        world.write_nodes(self._p, self._client, self._cloth, positions)

    def _close_engine(self) -> None:
        if self._client is not None:
            self._p.disconnect(physicsClientId=self._client)
            self._client = None
