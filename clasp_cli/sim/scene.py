"""ClothScene: one garment in a cloth world (PyBullet by default, or MuJoCo) with a table, maybe a hanger
and a box, two grippers, a stability guard and a top-down depth camera.

The episode's whole contact with physics goes through this class: build it from a SceneSpec and a
GarmentMesh, move grippers (`follow` plays timed samples at the sim rate), grasp and release, read node
positions and keypoints, render depth. The same inputs, seed and actions give bit-identical node
positions. Once the guard has failed, steps do nothing and `status.reason` says why; every loop is
bounded, and the physics runs in a worker process (clasp_cli/sim/worker.py says why) that is killed if
it ever stalls, so nothing here can hang.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.garments.mesh import GarmentMesh
from clasp_cli.garments.naming import CORNERS, flat_diagonal, named_by_position, towel_renaming
from clasp_cli.garments.topology import edge_list
from clasp_cli.sim import DEFAULT_BACKEND, initial
from clasp_cli.sim.backends import BACKENDS, check_backend
from clasp_cli.sim.camera import Camera
from clasp_cli.sim.drape import DrapeState, drape_state
from clasp_cli.sim.grippers import ARMS, HOME, GraspResult, GripperState, MoveResult
from clasp_cli.sim.guard import SimStatus
from clasp_cli.sim.params import ClothParams, GuardLimits, MujocoParams, Workspace
from clasp_cli.sim.physics import LocalEngine, PhysicsSetup, Snapshot
from clasp_cli.sim.render import render_depth, visible_points
from clasp_cli.sim.rigid import box_floor_z, scene_parts, table_part

if TYPE_CHECKING:
    from clasp_cli.sim.worker import RemoteEngine

CALM_SPEED = 0.03  # m/s: settled when the mean node speed is below this (resting jitter: 0.004-0.016)
CRUMPLE_GRASP_RADIUS = 0.03


class ClothScene:
    """A garment on the table of a scene, ready to be manipulated. Use as a context manager or close().

    isolated=True runs the physics in a fresh worker process; False runs it in this process, which starts
    faster but, with PyBullet, is only bit-reproducible for the first scene with cloth-cloth contact in a
    process (see clasp_cli/sim/worker.py). The default is the backend's (`Backend.isolate`: PyBullet
    isolated on POSIX, MuJoCo in this process). `backend` names the engine
    (clasp_cli/sim/backends.py); its time-step rule picks dt unless one is given.
    """

    def __init__(
        self,
        scene: SceneSpec | None,
        garment: GarmentMesh,
        state: str = "flat",
        seed: int | np.random.Generator = 0,
        params: ClothParams | None = None,
        *,
        camera: Camera | None = None,
        dt: float | None = None,
        workspace: Workspace | None = None,
        limits: GuardLimits | None = None,
        isolated: bool | None = None,
        backend: str = DEFAULT_BACKEND,
        mujoco_params: MujocoParams | None = None,
        family: str | None = None,
    ):
        self.spec = scene if scene is not None else SceneSpec()
        self.garment = garment
        self.params = params or ClothParams().for_family(family)  # an explicit one is used as given
        self.camera = camera or Camera()
        self.workspace = workspace or Workspace()
        self.backend = check_backend(backend).name
        self.limits = limits or BACKENDS[self.backend].limits
        rule = BACKENDS[self.backend].dt
        self.dt = (
            float(dt) if dt is not None else rule(self.params, garment.area, garment.num_nodes, self.spec)
        )
        self.state_name = initial.check_state(state)
        default = BACKENDS[self.backend].isolate and os.name == "posix"
        self.isolated = default if isolated is None else bool(isolated)
        rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        rest = initial.flat_pose(garment.vertices, self.params.margin)
        setup = PhysicsSetup(
            obj_text=garment.to_obj(rest),
            mass=self.params.density * garment.area,
            edges=edge_list(garment.faces),
            faces=np.asarray(garment.faces),
            parts=[table_part(), *scene_parts(self.spec)],
            params=self.params,
            dt=self.dt,
            workspace=self.workspace,
            limits=self.limits,
            backend=self.backend,
            mujoco=mujoco_params or MujocoParams().for_family(family),
        )
        self._towel_names: dict[str, str] | None = None  # the towel's current renaming (keypoints_3d)
        self._towel_diagonal: float | None = None
        self._engine: LocalEngine | RemoteEngine | None = None
        if self.isolated:
            from clasp_cli.sim.worker import RemoteEngine

            self._engine = RemoteEngine(setup)
        else:
            self._engine = LocalEngine(setup)
        self._take(self._engine.first)
        try:
            keep_out = initial.keep_out_parts(scene_parts(self.spec))
            if state == "flat":
                placed = initial.flat_placement(rest, rng, self.camera, self.params.margin, keep_out)
                self.set_node_positions(placed)
            if state in ("rotated", "crumpled"):
                placed = initial.random_placement(rest, rng, self.camera, self.params.margin, keep_out)
                self.set_node_positions(placed)
            if state == "crumpled":
                self._crumple(rng)
        except BaseException:
            self.close()
            raise

    # ----- plumbing -------------------------------------------------------------------------------
    def _take(self, snap: Snapshot) -> None:
        self._snap = snap

    def _call(self, method: str, *args, steps: int = 0):
        """Run an engine method; a dead or stalled worker becomes a failed status, not an exception."""
        from clasp_cli.sim.worker import EngineDied

        if self._engine is None:
            raise RuntimeError(f"{method} on a closed scene")
        try:
            value, snap = self._engine.call(method, *args, steps=steps)
        except EngineDied as exc:
            s = self._snap
            held: dict[str, tuple[int, ...]] = {arm: () for arm in ARMS}  # the anchors went with the worker
            status = SimStatus(False, str(exc))
            self._snap = Snapshot(s.nodes, s.velocities, status, s.steps, s.gripper_positions, held)
            return None
        self._snap = snap
        return value

    # ----- lifetime -------------------------------------------------------------------------------
    def close(self) -> None:
        """Stop the physics (idempotent)."""
        engine, self._engine = getattr(self, "_engine", None), None
        if engine is not None:
            engine.close()

    def __enter__(self) -> ClothScene:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:  # a forgotten scene must not leak its worker or physics client
        try:
            self.close()
        except Exception:  # noqa: BLE001 - interpreter shutdown may have torn things down already
            pass

    # ----- stepping -------------------------------------------------------------------------------
    @property
    def status(self) -> SimStatus:
        return self._snap.status

    @property
    def steps(self) -> int:
        """Time steps simulated since the scene was built (initial-state preparation included)."""
        return self._snap.steps

    @property
    def time(self) -> float:
        return self.steps * self.dt

    def _alive(self) -> bool:
        return self._engine is not None and self.status.ok

    def step(self, n: int = 1) -> SimStatus:
        """Advance n time steps with the grippers where they are; stops at the first failed guard check."""
        if self._alive() and n > 0:
            self._call("step", int(n), steps=int(n))
        return self.status

    def follow(self, samples: dict[str, np.ndarray]) -> SimStatus:
        """Play per-arm gripper positions (T, 3), one sample per time step, all arms in lockstep.

        Arms not named stay where they are. A sample outside the workspace box fails the status (the
        robot cannot go there) before that step is taken.
        """
        arrays = {}
        for arm, s in samples.items():
            _check_arm(arm)
            arrays[arm] = np.ascontiguousarray(np.asarray(s, dtype=float).reshape(-1, 3))
        lengths = {len(a) for a in arrays.values()}
        if len(lengths) > 1:
            raise ValueError(
                f"sample arrays of different lengths: { {a: len(s) for a, s in arrays.items()} }"
            )
        total = lengths.pop() if lengths else 0
        if self._alive() and total:
            self._call("follow", arrays, steps=total)
        return self.status

    def settle(
        self,
        seconds: float | None = None,
        *,
        max_seconds: float = 3.0,
        calm_speed: float = CALM_SPEED,
        calm_hold: float = 0.0,
    ) -> float:
        """Let the cloth come to rest with the grippers still; returns the simulated seconds spent.

        With `seconds`, step exactly that long. Without, step until the mean node speed has been under
        `calm_speed` for `calm_hold` seconds (at least a step), at most `max_seconds`.
        """
        start = self.steps
        if seconds is not None:
            self.step(int(round(float(seconds) / self.dt)))
        elif self._alive():
            steps = int(max_seconds / self.dt) + 1
            self._call("settle", float(max_seconds), float(calm_speed), float(calm_hold), steps=steps)
        return (self.steps - start) * self.dt

    # ----- grippers -------------------------------------------------------------------------------
    def grasp(self, arm: str, point, radius: float = 0.02, stack_radius: float = 0.0) -> GraspResult:
        """Close `arm` at `point`: anchor the nodes within `radius` (m) of the nearest node's patch, or
        (`stack_radius` > 0) every layer of the stack under the point (sim/grippers.py)."""
        _check_arm(arm)
        if not self._alive():
            return GraspResult(False, f"the simulation has failed: {self.status.reason}")
        point = np.asarray(point, dtype=float).reshape(3)
        result = self._call("grasp", arm, point, float(radius), float(stack_radius))
        return result if result is not None else GraspResult(False, self.status.reason)

    def release(self, arm: str) -> list[int]:
        """Open `arm`; returns the nodes it let go."""
        _check_arm(arm)
        if self._engine is None:
            return []
        released = self._call("release", arm)
        return released or []

    def set_gripper_positions(self, positions: dict[str, np.ndarray]) -> MoveResult:
        """Move grippers at once (no time passes). A target outside the workspace is rejected: that
        arm stays where it is and the result says why; the other arms still move."""
        targets = {}
        for arm, point in positions.items():
            _check_arm(arm)
            targets[arm] = np.asarray(point, dtype=float).reshape(3).copy()
        if self._engine is None:
            return MoveResult(False, "the scene is closed")
        result = self._call("set_grippers", targets)
        return result if result is not None else MoveResult(False, self.status.reason)

    def gripper_positions(self) -> dict[str, np.ndarray]:
        return {arm: p.copy() for arm, p in self._snap.gripper_positions.items()}

    def gripper_state(self) -> dict[str, GripperState]:
        """Per arm: position and the nodes it holds."""
        return {
            arm: GripperState(self._snap.gripper_positions[arm].copy(), self._snap.held[arm]) for arm in ARMS
        }

    # ----- state read-out -------------------------------------------------------------------------
    def drape_state(self, bar_centre: np.ndarray, far: np.ndarray, bar_radius: float) -> DrapeState:
        """How the held garment lies over a bar now (clasp_cli/sim/drape.py): the drape sensor."""
        held = sorted({int(i) for nodes in self._snap.held.values() for i in nodes})
        edges = edge_list(self.garment.faces)
        return drape_state(self._snap.nodes, self.garment.vertices, edges, held, bar_centre, far, bar_radius)

    def node_positions(self) -> np.ndarray:
        """(N, 3) node positions, metres (a copy)."""
        return self._snap.nodes.copy()

    def node_velocities(self) -> np.ndarray:
        """(N, 3) node velocities over the last step, m/s."""
        return self._snap.velocities.copy()

    def mean_speed(self) -> float:
        return float(np.linalg.norm(self._snap.velocities, axis=1).mean())

    def keypoints_3d(self) -> dict[str, np.ndarray]:
        """Every descriptor's current 3-D position, under the name its position gives it.

        That is the mesh vertex bound to the descriptor, except for the towel, whose corner and edge
        names follow the image (clasp_cli/garments/naming.py): a towel turned by 90 degrees has its
        "top left" where the canonical "top right" vertex now lies. The fixed mesh binding is
        `garment.keypoint_positions(scene.node_positions())`.
        """
        points = self.garment.keypoint_positions(self._snap.nodes)
        if self.garment.category == "towel" and all(c in points for c in CORNERS):
            # names stay as they were while the towel is folded (garments/naming.py)
            if self._towel_diagonal is None:  # the flat towel's, from the mesh's rest shape
                self._towel_diagonal = flat_diagonal(self.garment.keypoint_positions(self.garment.vertices))
            self._towel_names = towel_renaming(points, self._towel_names, self._towel_diagonal)
            return named_by_position("towel", points, self._towel_names)
        return named_by_position(self.garment.category, points)

    def keypoint_names(self) -> dict[str, str]:
        """Mesh-bound descriptor -> the name keypoints_3d gives it now: the towel's renaming as of its last
        read (kept while the towel is folded), the identity for every other garment."""
        names = {name: name for name in self.garment.keypoint_vertices}
        if self.garment.category == "towel":
            if self._towel_names is None:
                self.keypoints_3d()
            names.update(self._towel_names or {})
        return names

    def observe(self) -> np.ndarray:
        """Depth image (H, W) float32, metres, from the scene's camera."""
        return render_depth(self.camera, self._snap.nodes, self.garment.faces, self.spec)

    def set_node_positions(self, positions: np.ndarray) -> None:
        """Teleport every node (the guard's velocity estimate restarts from zero)."""
        positions = np.asarray(positions, dtype=float).reshape(self._snap.nodes.shape)
        if self._engine is not None:
            self._call("set_nodes", positions)

    @property
    def rest_height(self) -> float:
        """Height of a cloth lying flat on the table (the collision margin)."""
        return self.params.margin

    @property
    def box_floor_z(self) -> float:
        """Height of the box floor's top (0.0 without a box)."""
        return box_floor_z(self.spec)

    # ----- initial states -------------------------------------------------------------------------
    def _crumple(self, rng: np.random.Generator) -> None:
        arm = "left"
        for action in initial.crumple_actions(rng):
            seen = np.flatnonzero(visible_points(self.camera, self.observe(), self._snap.nodes))
            if not len(seen) or not self.status.ok:
                break
            start = self._snap.nodes[seen[int(action.pick * len(seen))]].copy()
            if not self.grasp(arm, start, CRUMPLE_GRASP_RADIUS).ok:
                continue
            lift = initial.smooth_path(
                start, np.array(action.target), max(1, round(action.lift_seconds / self.dt))
            )
            hold = np.repeat(lift[-1:], max(1, round(action.hold_seconds / self.dt)), axis=0)
            self.follow({arm: np.concatenate([lift, hold])})
            self.release(arm)
            self.step(round(action.fall_seconds / self.dt))
        self.set_gripper_positions({arm: np.array(HOME[arm])})
        self.settle(max_seconds=2.0)


def _check_arm(arm: str) -> None:
    if arm not in ARMS:
        raise ValueError(f"unknown arm {arm!r}; expected one of {', '.join(ARMS)}")
