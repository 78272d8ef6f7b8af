"""Physical and numerical parameters of the cloth world, with the measurements that chose them.

All values were measured on the project's 2-core CPU machines with pybullet 3.2.7 (docs/sim.md has the
tables). The mass-spring cloth is conditionally stable: what decides it is the stability number
dt * sqrt(stiffness / node_mass). A 25 mm T-shirt (4.1 g a node) at 1/120 s with stiffness 100 (number
1.3) rests on the floor but explodes when it falls onto the box or the hanger; at 1/240 s (0.65) it is
stable everywhere. The time step is therefore chosen per mesh (`choose_dt`), so finer meshes, whose
nodes are lighter, get a smaller step instead of exploding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ClothParams:
    """PyBullet mass-spring cloth parameters (loadSoftBody arguments) and the guard's limits."""

    density: float = 8.0  # kg/m^2; a node of the 25 mm mesh weighs 4.3 g (see module docstring)
    stiffness: float = 100.0  # springElasticStiffness; 400 explodes on contact, 40 stretches too much
    damping: float = 0.1  # springDampingStiffness, all directions; 0.01 was unstable
    bending: float = 2.0  # springBendingStiffness
    friction: float = 2.0  # cloth frictionCoeff; 0.5 let a grasp drag a towel 24 cm
    table_friction: float = 2.0  # lateralFriction of the table and the other rigid parts
    margin: float = 0.003  # collisionMargin; the cloth rests this high; 0.006 explodes after 4.5 s
    self_collision: bool = True
    face_contact: bool = True
    gravity: float = -9.81

    def node_mass(self, area: float, nodes: int) -> float:
        return self.density * area / max(nodes, 1)


# Largest dt * sqrt(stiffness / node mass) accepted. Measured: 0.65-0.88 stable in every scene (floor,
# box, hanger, grasp-lift); 1.24-1.3 rests on the floor but explodes on hitting the box or the hanger.
MAX_STABILITY_NUMBER = 1.0
BASE_DT = 1.0 / 120.0  # coarse meshes (40 mm) run at 1/120; the default 25 mm mesh gets 1/240
MAX_SUBDIVISIONS = 8  # dt never below BASE_DT / 8


def choose_dt(params: ClothParams, area: float, nodes: int) -> float:
    """The largest of 1/120, 1/240, 1/480, ... s that keeps the mesh under the stability limit."""
    omega = math.sqrt(params.stiffness / params.node_mass(area, nodes))
    dt = BASE_DT
    for _ in range(int(math.log2(MAX_SUBDIVISIONS))):
        if dt * omega <= MAX_STABILITY_NUMBER:
            break
        dt /= 2.0
    return dt


@dataclass(frozen=True)
class Workspace:
    """The box the grippers may move in (metres, world frame); the robot's reach on the table.

    The floor is 1 cm under the table top: cloth resting on the table reads z = -1..3 mm, and a grasp
    at a resting node must be reachable."""

    lo: tuple[float, float, float] = (-1.3, -1.3, -0.01)
    hi: tuple[float, float, float] = (1.3, 1.3, 1.0)

    def contains(self, point: np.ndarray, tol: float = 1e-6) -> bool:
        p = np.asarray(point, dtype=float)
        return bool(np.all(p >= np.asarray(self.lo) - tol) and np.all(p <= np.asarray(self.hi) + tol))


@dataclass(frozen=True)
class GuardLimits:
    """When the stability guard ends an episode."""

    max_speed: float = 25.0  # m/s; cloth moved by grippers stays under 3 m/s, explosions exceed 100
    min_z: float = -0.02  # below the table top: a node tunnelled through the table
    max_distance: float = 2.5  # from the origin: far outside any workspace
