"""A kinematic towel for closed-loop tests: keypoints only, moved exactly by the grippers.

The depth image is the polygon through the outline keypoints, 3 mm above the table, so the mask's area
tracks how far the corners are spread. `slip` offsets where a released point lands (a cycle that misses
its target). With `lay_out` set, a two-handed flattening cycle (stretch and lay) leaves the towel's shape
as it was and scales it about its centre by 1 + lay_out: progress when positive, none at 0; a point
carried by one hand still lands where it is let go.
Every read of particle state is logged, so a test can show when it happened.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np

from clasp_cli.garments import make_garment
from clasp_cli.garments.derived import outline_order
from clasp_cli.primitives import HOME
from clasp_cli.sim.camera import Camera
from clasp_cli.sim.drape import DrapeState

REST = 0.003


@dataclass
class Status:
    ok: bool = True
    reason: str = ""


@dataclass
class KinematicTowel:
    keypoints: dict[str, np.ndarray]
    slip: np.ndarray = field(default_factory=lambda: np.zeros(3))  # added where released points land
    lay_out: float | None = None  # flattening: growth per cycle (None: released points stay where let go)
    failing_grasps: int = 0  # the first N grasps find no cloth
    # what the drape sensor reads over the hanger bar, one reading per check (then a draped one)
    drapes: list[DrapeState] = field(default_factory=list)
    dt: float = 1 / 60
    camera: Camera = field(default_factory=Camera)
    status: Status = field(default_factory=Status)
    log: list = field(default_factory=list)

    def __post_init__(self):
        self.garment = make_garment("towel", 0, 0.04)
        self.pos = {a: p.copy() for a, p in HOME.items()}
        self.held: dict[str, list[str]] = {"left": [], "right": []}
        self.offsets: dict[str, np.ndarray] = {}
        self.grasped_at: dict[str, np.ndarray] = {}

    def built(self, task, mesh, state, seed) -> KinematicTowel:
        """run_episode's make_scene: this scene, carrying the episode's garment mesh."""
        self.garment = mesh
        return self

    # ----- the backend interface the executor and the episode use ------------------------------
    def gripper_positions(self):
        return {a: p.copy() for a, p in self.pos.items()}

    def gripper_state(self):
        return {a: SimpleNamespace(position=p.copy(), nodes=tuple(self.held[a])) for a, p in self.pos.items()}

    def set_gripper_positions(self, positions):
        for arm, p in positions.items():
            self._move(arm, np.asarray(p, float))
        return Status()

    def follow(self, samples):
        for arm, s in samples.items():
            self._move(arm, np.asarray(s[-1], float))
        return self.status

    def _move(self, arm, p):
        self.pos[arm] = p.copy()
        for name in self.held[arm]:
            self.keypoints[name] = p + self.offsets[name]

    def grasp(self, arm, point, radius=0.02, stack_radius=0.0):
        self.log.append(("grasp", arm))
        if self.failing_grasps > 0:
            self.failing_grasps -= 1
            return Status(False, "no cloth within reach")
        taken = {n for names in self.held.values() for n in names}
        near = [
            n
            for n, p in self.keypoints.items()
            if n not in taken and np.linalg.norm(p[:2] - point[:2]) <= 0.05
        ]
        if not near:
            return Status(False, "no cloth within reach")
        name = min(near, key=lambda n: np.linalg.norm(self.keypoints[n][:2] - point[:2]))
        self.held[arm] = [name]
        self.pos[arm] = np.asarray(point, float).copy()
        self.offsets[name] = self.keypoints[name] - self.pos[arm]
        self.grasped_at[name] = self.keypoints[name].copy()
        return Status(True, "")

    def release(self, arm):
        self.log.append(("release", arm))
        laying_out = self.lay_out is not None and all(self.held.values())
        self._laying_out = laying_out or getattr(self, "_laying_out", False)
        for name in self.held[arm]:
            p = self.grasped_at[name] if self._laying_out else self.keypoints[name] + self.slip
            self.keypoints[name] = np.array([p[0], p[1], REST])
        released, self.held[arm] = self.held[arm], []
        if self._laying_out and not any(self.held.values()):
            self._laying_out = False
            centre = np.mean([p for p in self.keypoints.values()], axis=0)
            for name, p in self.keypoints.items():
                q = centre + (p - centre) * (1 + self.lay_out)
                self.keypoints[name] = np.array([q[0], q[1], REST])
        return released

    def drape_state(self, bar_centre, far, bar_radius) -> DrapeState:
        self.log.append(("drape check",))
        return self.drapes.pop(0) if self.drapes else DrapeState(1.2, 0.5, 2)

    def settle(self, seconds=None, **calm):
        self.log.append(("settle", seconds, calm))
        return 0.0

    def step(self, n=1):
        return self.status

    def close(self):
        pass

    # ----- observation -----------------------------------------------------------------------------
    def observe(self):
        import cv2

        depth = np.full(self.camera.shape, self.camera.camera_height, dtype=np.float32)
        outline = np.array([self.keypoints[n] for n in outline_order("towel")])
        pixels = np.round(self.camera.project(outline)).astype(np.int32)
        cv2.fillPoly(depth, [pixels], float(self.camera.camera_height - REST))
        return depth

    def keypoints_3d(self):
        return {n: p.copy() for n, p in self.keypoints.items()}

    def keypoint_names(self):
        return {n: n for n in self.keypoints}

    # ----- particle state: the success criterion's input only -------------------------------------
    def node_positions(self):
        self.log.append(("particles",))
        nodes = self.garment.vertices.copy()
        nodes[:, 2] = REST
        return nodes

    @property
    def rest_height(self):
        return REST

    @property
    def box_floor_z(self):
        return 0.0


def towel(scale: float = 1.0, **kwargs) -> KinematicTowel:
    from scenes import TOWEL

    points = {n: np.array(p, float) * [scale, scale, 1.0] for n, p in TOWEL.items()}
    return KinematicTowel(points, **kwargs)
