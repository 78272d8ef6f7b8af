"""The physics engine behind ClothScene: the rigid parts, the cloth, the grippers and the stability guard,
in one engine (a backend: clasp_cli/sim/backends.py). It knows nothing of cameras, garments' semantics or
initial states.

ClothPhysics holds everything that is the same for every engine: stepping with the guard, playing gripper
samples, settling, choosing what a grasp holds, snapshots. A backend subclasses it with the four things
an engine does differently (`_advance`, `_read_nodes`, `_write_nodes`, `_close_engine`) and gives the
Grippers its Hands.

It runs either in the caller's process or in a worker process of its own (clasp_cli/sim/worker.py).
Every method that changes the world returns what it did and a Snapshot of the state afterwards, so a
remote caller needs one round trip per call. Inputs are plain data (PhysicsSetup), so a worker needs
nothing but numpy and its engine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from clasp_cli.sim import DEFAULT_BACKEND
from clasp_cli.sim.grippers import ARMS, GraspResult, Grippers, Hands, MoveResult
from clasp_cli.sim.guard import OK, SimStatus, SpeedWatch, check_state
from clasp_cli.sim.params import ClothParams, GuardLimits, MujocoParams, Workspace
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
    backend: str = DEFAULT_BACKEND  # a name in clasp_cli/sim/backends.py
    mujoco: MujocoParams = field(default_factory=MujocoParams)  # used by the mujoco backend only
    workspace: Workspace = field(default_factory=Workspace)
    limits: GuardLimits = field(default_factory=GuardLimits)
    faces: np.ndarray | None = None  # (F, 3) mesh triangles, for grasping every layer of a stack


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
    """The engine-independent half of a physics backend; subclasses build the world in __init__ and then
    call `_ready(hands)`."""

    # settle() stops once the cloth has been calm this long (at least one step)
    calm_hold: float = 0.0

    def __init__(self, setup: PhysicsSetup):
        self.setup = setup
        self.dt = setup.dt
        self.steps = 0
        self.status = OK
        self._speed_watch = SpeedWatch(setup.limits)

    def _ready(self, hands: Hands) -> None:
        self._grippers = Grippers(hands, self.setup.workspace, self.setup.edges, self.setup.faces)
        self._nodes = self._read_nodes()
        self._velocities = np.zeros_like(self._nodes)

    # ----- what each engine implements -------------------------------------------------------------
    def _advance(self) -> None:
        """One time step of the engine."""
        raise NotImplementedError

    def _read_nodes(self) -> np.ndarray:
        """(N, 3) cloth node positions in the mesh's vertex order."""
        raise NotImplementedError

    def _write_nodes(self, positions: np.ndarray) -> None:
        """Put every node at `positions`, at rest."""
        raise NotImplementedError

    def _close_engine(self) -> None:
        raise NotImplementedError

    def _engine_trouble(self) -> str:
        """Why the engine itself says its last step is not to be trusted ('' when it is fine)."""
        return ""

    def close(self) -> None:
        """Free the engine (idempotent)."""
        self._close_engine()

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
        self._advance()
        self.steps += 1
        trouble = self._engine_trouble()
        if trouble:  # the engine may already have reset its state: keep the last good nodes
            self.status = SimStatus(False, f"{trouble} at step {self.steps}")
            return
        nodes = self._read_nodes()
        self._velocities = (nodes - self._nodes) / self.dt
        self._nodes = nodes
        self.status = check_state(nodes, self._velocities, self.setup.limits, self.steps, self._speed_watch)
        if self.status.ok:
            arm, lag = self._grippers.worst_lag(nodes)
            if lag > self.setup.limits.max_grasp_lag:
                self.status = SimStatus(
                    False,
                    f"the cloth slipped out of the {arm} gripper: a held node is {lag * 100:.1f} cm from "
                    f"where it was held at step {self.steps}",
                )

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

    def settle(self, max_seconds: float, calm_speed: float, calm_hold: float = 0.0) -> tuple[float, Snapshot]:
        """Step until the mean node speed has been under calm_speed for calm_hold seconds (at least the
        engine's own `calm_hold`, at least one step), at most max_seconds; returns seconds spent."""
        start, calm_since = self.steps, None
        hold = max(1, int(math.ceil(max(self.calm_hold, calm_hold) / self.dt)))
        for _ in range(int(math.ceil(max_seconds / self.dt))):
            if not self.status.ok:
                break
            self._step_once()
            speed = float(np.sqrt(np.einsum("ij,ij->i", self._velocities, self._velocities)).mean())
            calm_since = (calm_since or self.steps) if speed < calm_speed else None
            if self.steps - start >= 3 and calm_since is not None and self.steps - calm_since + 1 >= hold:
                break
        return (self.steps - start) * self.dt, self.snapshot()

    # ----- grippers and nodes ---------------------------------------------------------------------
    def grasp(
        self, arm: str, point: np.ndarray, radius: float, stack_radius: float = 0.0
    ) -> tuple[GraspResult, Snapshot]:
        if not self.status.ok:
            return GraspResult(False, f"the simulation has failed: {self.status.reason}"), self.snapshot()
        return self._grippers.grasp(arm, point, radius, self._nodes, stack_radius), self.snapshot()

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
        positions = np.asarray(positions, dtype=float)
        if not np.isfinite(positions).all():  # no engine is handed NaN: the state is already lost
            self._nodes = positions.copy()
            self.status = check_state(self._nodes, np.zeros_like(positions), self.setup.limits, self.steps)
            return None, self.snapshot()
        self._write_nodes(positions)
        self._nodes = self._read_nodes()
        self._velocities = np.zeros_like(self._nodes)
        self._speed_watch.reset()
        return None, self.snapshot()


def make_physics(setup: PhysicsSetup) -> ClothPhysics:
    """The backend's ClothPhysics for `setup` (its engine is imported here, on first use)."""
    from clasp_cli.sim.backends import physics_class

    return physics_class(setup.backend)(setup)


class LocalEngine:
    """ClothPhysics in this process: no start-up cost, but see docs/sim.md on determinism."""

    def __init__(self, setup: PhysicsSetup):
        self._physics: ClothPhysics | None = make_physics(setup)
        self.first = self._physics.snapshot()

    def call(self, method: str, *args, steps: int = 0):
        return getattr(self._physics, method)(*args)

    def close(self) -> None:
        if self._physics is not None:
            self._physics.close()
            self._physics = None
