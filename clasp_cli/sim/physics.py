"""The physics engine behind ClothScene: one PyBullet client with the rigid parts, the cloth, the grippers
and the stability guard. It knows nothing of cameras, garments' semantics or initial states.

It runs either in the caller's process or in a worker process of its own (clasp_cli/sim/worker.py).
Every method that changes the world returns what it did and a Snapshot of the state afterwards, so a
remote caller needs one round trip per call. Inputs are plain data (PhysicsSetup), so a worker needs
nothing but numpy and pybullet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from clasp_cli.sim import world
from clasp_cli.sim.grippers import ARMS, GraspResult, Grippers, MoveResult
from clasp_cli.sim.guard import OK, SimStatus, check_state
from clasp_cli.sim.params import ClothParams, GuardLimits, Workspace
from clasp_cli.sim.rigid import Part


@dataclass(frozen=True)
class PhysicsSetup:
    """Everything needed to build the world."""

    obj_text: str  # the cloth mesh, flat at rest, as Wavefront OBJ
    mass: float
    edges: np.ndarray  # (E, 2) mesh edges, for grasping connected patches
    parts: list[Part]  # rigid parts, the table included
    params: ClothParams = field(default_factory=ClothParams)
    dt: float = 1.0 / 240.0
    workspace: Workspace = field(default_factory=Workspace)
    limits: GuardLimits = field(default_factory=GuardLimits)


@dataclass(frozen=True)
class Snapshot:
    """The state after a call: nodes, their velocities, the guard's verdict, grippers."""

    nodes: np.ndarray
    velocities: np.ndarray
    status: SimStatus
    steps: int
    gripper_positions: dict[str, np.ndarray]
    held: dict[str, tuple[int, ...]]


class ClothPhysics:
    def __init__(self, setup: PhysicsSetup):
        import pybullet as p  # here, not at module level: importing clasp_cli.sim must stay light

        self._p = p
        self.setup = setup
        self.dt = setup.dt
        self.steps = 0
        self.status = OK
        self._client: int | None = world.connect(p, setup.dt, setup.params.gravity)
        try:
            world.add_rigid(p, self._client, setup.parts, setup.params.table_friction)
            self._cloth = world.load_cloth(p, self._client, setup.obj_text, setup.mass, setup.params)
            self._grippers = Grippers(p, self._client, self._cloth, setup.workspace, setup.edges)
            self._nodes = world.read_nodes(p, self._client, self._cloth)
            self._velocities = np.zeros_like(self._nodes)
        except BaseException:
            self.close()
            raise

    def close(self) -> None:
        if self._client is not None:
            self._p.disconnect(physicsClientId=self._client)
            self._client = None

    def snapshot(self) -> Snapshot:
        return Snapshot(
            self._nodes,
            self._velocities,
            self.status,
            self.steps,
            {arm: self._grippers.positions[arm].copy() for arm in ARMS},
            {arm: tuple(self._grippers.held[arm]) for arm in ARMS},
        )

    # ----- stepping -------------------------------------------------------------------------------
    def _step_once(self) -> None:
        self._p.stepSimulation(physicsClientId=self._client)
        self.steps += 1
        nodes = world.read_nodes(self._p, self._client, self._cloth)
        self._velocities = (nodes - self._nodes) / self.dt
        self._nodes = nodes
        self.status = check_state(nodes, self._velocities, self.setup.limits, self.steps)

    def step(self, n: int) -> tuple[None, Snapshot]:
        for _ in range(max(0, int(n))):
            if not self.status.ok:
                break
            self._step_once()
        return None, self.snapshot()

    def follow(self, samples: dict[str, np.ndarray]) -> tuple[None, Snapshot]:
        """One step per sample with the grippers moved there first; stops before an unreachable sample."""
        total = len(next(iter(samples.values()))) if samples else 0
        lo = np.asarray(self.setup.workspace.lo) - 1e-6
        hi = np.asarray(self.setup.workspace.hi) + 1e-6
        limit, why = total, ""
        for arm, a in samples.items():  # the first sample the robot cannot reach, if any
            bad = np.flatnonzero(
                ~(np.isfinite(a).all(axis=1) & (a >= lo).all(axis=1) & (a <= hi).all(axis=1))
            )
            if len(bad) and bad[0] < limit:
                limit, why = int(bad[0]), self._grippers.outside(arm, a[bad[0]])
        move, items = self._grippers.move, list(samples.items())
        for t in range(limit):
            if not self.status.ok:
                break
            for arm, a in items:
                move(arm, a[t])
            self._step_once()
        if limit < total and self.status.ok:
            self.status = SimStatus(False, f"{why} (sample {limit} of {total})")
        return None, self.snapshot()

    def settle(self, max_seconds: float, calm_speed: float) -> tuple[float, Snapshot]:
        """Step until the mean node speed is under calm_speed, at most max_seconds; returns seconds spent."""
        start = self.steps
        for _ in range(int(math.ceil(max_seconds / self.dt))):
            if not self.status.ok:
                break
            self._step_once()
            speed = float(np.sqrt(np.einsum("ij,ij->i", self._velocities, self._velocities)).mean())
            if self.steps - start >= 3 and speed < calm_speed:
                break
        return (self.steps - start) * self.dt, self.snapshot()

    # ----- grippers and nodes ---------------------------------------------------------------------
    def grasp(self, arm: str, point: np.ndarray, radius: float) -> tuple[GraspResult, Snapshot]:
        if not self.status.ok:
            return GraspResult(False, f"the simulation has failed: {self.status.reason}"), self.snapshot()
        return self._grippers.grasp(arm, point, radius, self._nodes), self.snapshot()

    def release(self, arm: str) -> tuple[list[int], Snapshot]:
        return self._grippers.release(arm), self.snapshot()

    def set_grippers(self, positions: dict[str, np.ndarray]) -> tuple[MoveResult, Snapshot]:
        """Move grippers now; unreachable targets are rejected (that arm stays) with the reason."""
        reasons = []
        for arm, point in positions.items():
            why = self._grippers.outside(arm, point)
            if why:
                reasons.append(why)
            else:
                self._grippers.move(arm, point.copy())
        return MoveResult(not reasons, "; ".join(reasons)), self.snapshot()

    def set_nodes(self, positions: np.ndarray) -> tuple[None, Snapshot]:
        world.write_nodes(self._p, self._client, self._cloth, positions)
        self._nodes = world.read_nodes(self._p, self._client, self._cloth)
        self._velocities = np.zeros_like(self._nodes)
        return None, self.snapshot()


class LocalEngine:
    """ClothPhysics in this process: no start-up cost, but see docs/sim.md on determinism."""

    def __init__(self, setup: PhysicsSetup):
        self._physics: ClothPhysics | None = ClothPhysics(setup)
        self.first = self._physics.snapshot()

    def call(self, method: str, *args, steps: int = 0):
        return getattr(self._physics, method)(*args)

    def close(self) -> None:
        if self._physics is not None:
            self._physics.close()
            self._physics = None
