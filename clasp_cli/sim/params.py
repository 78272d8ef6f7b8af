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
from dataclasses import dataclass, replace

import numpy as np


@dataclass(frozen=True)
class ClothParams:
    """PyBullet mass-spring cloth parameters (loadSoftBody arguments) and the guard's limits."""

    density: float = 8.0  # kg/m^2; a node of the 25 mm mesh weighs 4.3 g (see module docstring)
    stiffness: float = 100.0  # springElasticStiffness; 400 explodes on contact, 40 stretches too much
    damping: float = 0.1  # springDampingStiffness, all directions; 0.01 was unstable
    bending: float = 2.0  # springBendingStiffness
    friction: float = 2.0  # cloth frictionCoeff; 0.5 let a grasp drag a towel 24 cm
    # lateralFriction of the table and the other rigid parts. PyBullet's soft-body contact does not read
    # it: 20 hanging trials with the bar at 0.5 and at 2 were identical to the bit (docs/sim.md); the
    # cloth's own frictionCoeff decides. The bar has a friction of its own on MuJoCo (MujocoParams).
    table_friction: float = 2.0
    margin: float = 0.003  # collisionMargin; the cloth rests this high; 0.006 explodes after 4.5 s
    self_collision: bool = True
    # Task families whose scenes run without PyBullet's self-collision. Its deformable self-collision is
    # experimental upstream (bullet3 issue 3005: "still experimental/unsupported"), and in flattening it
    # is what exploded: on the 11 bench trials that failed in their first cycle (seed 0, 10 trials a
    # task) a calm cloth (fastest node 0.4 m/s) had one node thrown 1.2 m through the table in a single
    # step while a laid edge was dragged or laid back; with it off 9 of the 11 flattened, with it on and
    # half the time step 5 (at 3x the cost), and face contact off changed nothing (docs/sim.md,
    # "Self-collision in flattening"). Folding keeps it: its layers must lie on each other, and
    # MuJoCo's flex collides with itself in every family.
    family_self_collision: tuple[tuple[str, bool], ...] = (("flatten", False),)
    face_contact: bool = True
    gravity: float = -9.81
    # Garment node spacing (m) by task family where this engine keeps the family's successes on a coarser
    # mesh than the garments' default (2.5 cm); families not listed keep the default. An episode's
    # resolution overrides it. Measured (docs/sim.md, "Mesh resolution by family"; 10 bench trials a
    # task): at 4 cm (and so 1/120 s, stability number 0.82-0.91) hanging kept 60 of 60 at a fifth of
    # the cost; folding lost 2 of 222 and placing 1 of 57 (nodes through the table in a carry at
    # 1/120 s; at 1/240 s as many, to the coarser material), so they keep 2.5 cm, as does flattening
    # (3 cm: 24 of 29). At 3.5 cm the number is 0.96-0.99 and folds exploded.
    family_spacing: tuple[tuple[str, float], ...] = (("hang", 0.04),)

    def spacing_for(self, family: str | None) -> float | None:
        """The garment node spacing for a task family (`family_spacing`); None: the garments' default."""
        return dict(self.family_spacing).get(family or "")

    def node_mass(self, area: float, nodes: int) -> float:
        return self.density * area / max(nodes, 1)

    def for_family(self, family: str | None) -> ClothParams:
        """These parameters with a task family's self-collision (`family_self_collision`)."""
        value = dict(self.family_self_collision).get(family or "", self.self_collision)
        return replace(self, self_collision=value)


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

    # m/s. Cloth moved by grippers stays under 3 m/s; an exploding cloth passes 100 within a step or two
    # (docs/sim.md), and fails at once. Between the two, a stretched edge let go on the hanger bar snaps
    # back at 20-31 m/s on one or two nodes for one or two steps and then calms: harmless. So a speed over
    # max_speed fails only when it lasts sustain_steps steps in a row or takes fast_share of the nodes.
    explosion_speed: float = 100.0
    max_speed: float = 25.0
    sustain_steps: int = 3
    fast_share: float = 0.05
    min_z: float = -0.02  # below the table top: a node tunnelled through the table
    max_distance: float = 2.5  # from the origin: far outside any workspace
    # A held node this far from where its gripper holds it has slipped out of the grasp (PyBullet's
    # anchors are rigid; MuJoCo's connect equalities can be outrun by a jerk the robot could not make).
    max_grasp_lag: float = 0.05


@dataclass(frozen=True)
class MujocoParams:
    """MuJoCo flex cloth parameters (clasp_cli/sim/mujoco_physics.py); shared ones (density, friction,
    margin, gravity) come from ClothParams. Measured choices are in docs/sim.md, "Backends"."""

    young: float = 5e4  # Pa, membrane Young's modulus of the 2-D elastic flex
    poisson: float = 0.3
    thickness: float = 2e-3  # m; elastic2d's shell thickness (defaults to -1: must be set)
    damping: float = 0.005  # elasticity damping
    # 1/s: every node feels -drag * its mass * its velocity, like air. Undamped, a garment carried and
    # stopped swung on (0.15 m after 1 s, PyBullet 0.03-0.10) and landed in a pile when laid down
    # (flattening 2 of 8 bench trials, PyBullet 4); 4/s: 0.006-0.018 m, 5 of 8 (2/s: 3, 8/s: 6)
    drag: float = 4.0
    self_collide: str = "auto"  # "none" is 2x faster but lets half a folded layer fall through
    solver: str = "CG"  # Newton was 0.46-0.67x slower on folds
    cone: str = "elliptic"  # friction cone: 3 constraint rows a contact, not 4; a folded towel 13% faster
    iterations: int = 30
    # Solver iterations by task family, where fewer kept the successes (docs/sim.md, "Fewer MuJoCo solver
    # iterations"): 15 made folding, hanging and placing 10-14% cheaper on the bench's 290 trials of those
    # families with the same successes; flattening's closed loop needed more cycles at 15 (34 -> 29 of 40
    # flattened), so it keeps `iterations`.
    family_iterations: tuple[tuple[str, int], ...] = (("fold", 15), ("hang", 15), ("place", 15))
    # Garment node spacing (m) by task family where this engine keeps the family's successes on a coarser
    # mesh than the garments' default (2.5 cm). Flex elasticity is a continuum model (Young's modulus and
    # thickness, not per-spring constants), so a coarser mesh keeps the cloth's material; a step costs
    # about the node count (a T-shirt: 476 nodes at 2.5 cm, 333 at 3 cm, 248 at 3.5 cm). Families not
    # listed use the default. docs/sim.md, "Mesh resolution by family": 10 trials a task on the bench
    # seeds, flattening 52/50 of 60 at 3/3.5 cm (52 at 2.5 cm), placing 59/59 (59); folding lost 5 of 115
    # and hanging 2 of 30 at 3 cm, so they keep 2.5 cm.
    family_spacing: tuple[tuple[str, float], ...] = (("flatten", 0.03), ("place", 0.035))
    grasp_pool: int = 24  # connect equalities per arm: the most nodes one gripper holds at once
    # A grasp's connect equalities: the default impedance (0.9 0.95) let a held T-shirt sag 3.2 cm below
    # its grasp offsets, this one 0.6 mm
    grasp_solimp: str = "0.999 0.9999 0.0001"
    # stiffness and damping given directly: as a time constant MuJoCo allows no less than two steps
    # (0.034 s), and a held node then trailed a 1.2 m/s lift by 6.4 cm; this way by 2.9 mm
    grasp_solref: str = "-1e5 -300"
    # 1/60 s. 1/30 s kept the bench's successes (235 of 310 against 239) at 1.74x the speed, but folded
    # layers pass through each other there: a T-shirt fold's layers 1.5 mm apart (5.9 at 1/60), a towel's
    # folded corner under the layer it was laid on (docs/bench.md, "Backends")
    dt: float = 1.0 / 60.0
    # With a hanger. 1/120 s while garments were dragged over the bar and often slid off it (falling 0.5 m,
    # a node passed 5.5 cm into the table in one 1/60 s step): 1/60 s hung 19 of 40 bench trials against 25.
    # Since the garment drapes without being dragged (issue 12) nothing falls: 1/60 s hung 19 of 20 scratch
    # trials against 18 of 20 at 1/120 s, with half the steps (docs/sim.md).
    hanger_dt: float = 1.0 / 60.0
    # MuJoCo collides a flex's node spheres with geoms: a 25 mm mesh dropped on a 2 cm bar slipped
    # between its nodes (at 1/60 and at 1/240). A contact margin on the bar of about half the node
    # spacing catches it; the cloth then rests this much above the drawn bar.
    bar_margin: float = 0.012
    # Friction coefficients (MuJoCo takes the larger of the two surfaces'): None = ClothParams' values.
    # The cloth's own 0.5: cloth on cloth; cloth on the table keeps the table's 2.
    cloth_friction: float | None = 0.5  # the cloth's own: cloth on cloth, and its floor on the others
    # The bar's: the table's 2, since the garment is carried over the bar high enough to drape without
    # being dragged (primitives/moveto.yaml, hang_cross_margin): of 20 scratch hanging trials 18 hung at
    # 2, 15 at 0.5, where draped garments slid off the bar (docs/sim.md). 0.5 had been chosen while the
    # bar was crossed low: at 2 the garments dragged over it slid on with the grippers to the table.
    bar_friction: float | None = None
    # A node falling at 2+ m/s moves 4 cm in a 1/60 s step and is up to 3.1 cm inside the (10 cm thick)
    # table for one step before the contact pushes it out (measured: a towel dropped from 28 cm); the
    # guard allows that dip, not more.
    min_z: float = -0.045

    def spacing_for(self, family: str | None) -> float | None:
        """The garment node spacing for a task family (`family_spacing`); None: the garments' default."""
        return dict(self.family_spacing).get(family or "")

    def for_family(self, family: str | None) -> MujocoParams:
        """These parameters with the solver iterations of a task family (`family_iterations`)."""
        return replace(self, iterations=dict(self.family_iterations).get(family or "", self.iterations))
