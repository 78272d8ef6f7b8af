"""The MuJoCo backend: the same garment mesh as a 2-D elastic flex (`mujoco`, the `[mujoco]` extra).

Why: PyBullet's mass-spring cloth is stable only at small steps (1/240 s for the 25 mm meshes), and the
cloth contact solve is most of an episode. MuJoCo's flex with a membrane elasticity, the discrete
integrator and the CG solver stayed stable at 1/60 s in every scene measured (docs/sim.md, "Backends").

How: the mesh becomes `<flexcomp type="direct" dim="2">`: one body per node with three slide joints, so a
node's position is its body's rest position plus its three joint coordinates, read straight from qpos
(d.flexvert_xpos is one step stale after mj_step). Rigid parts are static geoms. A gripper is a mocap
body; MuJoCo cannot weld an elastic flex's nodes to a mocap parent, so each arm owns a pool of inactive
`connect` equalities whose second body and anchors are rewritten at a grasp and switched on, and off at
a release. Pitfalls measured: `<elasticity>` needs integrator="discrete"; elastic2d defaults to none and
thickness to -1, so both are set.
"""

from __future__ import annotations

import math

import numpy as np

from clasp_cli.sim.grippers import ARMS, HOME
from clasp_cli.sim.physics import ClothPhysics, PhysicsSetup
from clasp_cli.sim.rigid import BoxPart, CylinderPart, Part

FLEX = "cloth"
# Parts standing on the table reach this far into it: the 1 cm box floor let a towel dropped from 12 cm
# pass through it at 1/60 s (a node moves 2.5 cm a step) and come to rest under it, on the table.
SINK = 0.05


def parse_obj(text: str) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (N, 3) and triangles (F, 3), 0-based, of the OBJ text ClothScene writes."""
    vertices, faces = [], []
    for line in text.splitlines():
        fields = line.split()
        if fields and fields[0] == "v":
            vertices.append([float(c) for c in fields[1:4]])
        elif fields and fields[0] == "f":
            faces.append([int(c.split("/")[0]) - 1 for c in fields[1:4]])
    return np.asarray(vertices, dtype=float), np.asarray(faces, dtype=np.int64)


def _geom(part: Part, friction: float, bar_margin: float, bar_friction: float) -> str:
    if isinstance(part, BoxPart) and part.name == "table":
        # a plane is a half-space: nothing passes through it however fast, and it is cheaper to collide
        top = part.centre[2] + part.half[2]
        return (
            f'<geom name="table" type="plane" size="0 0 1" pos="0 0 {top:.6f}" '
            f'friction="{friction} 0.005 0.0001"/>'
        )
    if isinstance(part, BoxPart):
        cx, cy, cz = part.centre
        hx, hy, hz = part.half
        if abs(cz - hz) < 1e-9:  # standing on the table: reach into it, so a fast node cannot pass under
            cz, hz = cz - SINK / 2, hz + SINK / 2
        half = f"{hx:.6f} {hy:.6f} {hz:.6f}"
        centre = f"{cx:.6f} {cy:.6f} {cz:.6f}"
        return (
            f'<geom name="{part.name}" type="box" size="{half}" pos="{centre}" '
            f'euler="0 0 {part.yaw:.9f}" friction="{friction} 0.005 0.0001"/>'
        )
    assert isinstance(part, CylinderPart)
    d = np.array([math.cos(part.yaw), math.sin(part.yaw), 0.0]) * part.length / 2.0
    a, b = np.asarray(part.centre) - d, np.asarray(part.centre) + d
    ends = " ".join(f"{c:.6f}" for c in (*a, *b))
    return (
        f'<geom name="{part.name}" type="cylinder" size="{part.radius:.6f}" fromto="{ends}" '
        f'friction="{bar_friction} 0.005 0.0001" margin="{bar_margin:g}"/>'
    )


def _or(value: float | None, default: float) -> float:
    return default if value is None else value


def model_xml(setup: PhysicsSetup) -> str:
    """The MJCF document of the world: options, rigid parts, grippers, the flex and the grasp pool."""
    vertices, faces = parse_obj(setup.obj_text)
    mj, cloth = setup.mujoco, setup.params
    points = " ".join(f"{c:.9f}" for c in vertices.ravel())
    elements = " ".join(str(int(i)) for i in faces.ravel())
    geoms = "\n    ".join(
        _geom(part, cloth.table_friction, mj.bar_margin, _or(mj.bar_friction, cloth.table_friction))
        for part in setup.parts
    )
    grippers = "\n    ".join(
        f'<body name="grip_{arm}" mocap="true" pos="{" ".join(map(str, HOME[arm]))}"/>' for arm in ARMS
    )
    pool = "\n    ".join(
        f'<connect name="{arm}_{k}" body1="grip_{arm}" body2="{FLEX}_0" anchor="0 0 0" active="false" '
        f'solref="{mj.grasp_solref}" solimp="{mj.grasp_solimp}"/>'
        for arm in ARMS
        for k in range(mj.grasp_pool)
    )
    return f"""<mujoco model="clasp cloth">
  <option timestep="{setup.dt:.12g}" gravity="0 0 {cloth.gravity}" integrator="discrete"
          solver="{mj.solver}" iterations="{mj.iterations}" cone="{mj.cone}"/>
  <worldbody>
    {geoms}
    {grippers}
    <flexcomp name="{FLEX}" type="direct" dim="2" point="{points}" element="{elements}"
              mass="{setup.mass:.9g}" radius="{cloth.margin:.6g}">
      <contact condim="3" friction="{_or(mj.cloth_friction, cloth.friction)} 0.005 0.0001"
               selfcollide="{mj.self_collide}"/>
      <elasticity young="{mj.young:g}" poisson="{mj.poisson:g}" thickness="{mj.thickness:g}"
                  elastic2d="both" damping="{mj.damping:g}"/>
      <edge equality="false"/>
    </flexcomp>
  </worldbody>
  <equality>
    {pool}
  </equality>
</mujoco>
"""


class MujocoHands:
    """Mocap bodies and pools of connect equalities (body1 = the gripper, body2 = a node's body).

    MuJoCo cannot weld an elastic flex's nodes to a mocap parent, and writing a held node's qpos each
    step (kinematic nodes) tore the cloth: under integrator="discrete" its neighbours never felt the
    pull (a towel held by two corners left the corners' edges 18x stretched, whatever Young's modulus).
    So each arm owns a pool of inactive connect equalities whose second body and anchors are rewritten
    at a grasp and switched on, and off at a release.
    """

    def __init__(self, mujoco, model, data, node_bodies: np.ndarray, nodes_now):
        self._m, self._d = model, data
        self._node_bodies = node_bodies
        self._nodes_now = nodes_now  # callable: current (N, 3) node positions
        body, equality = mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_EQUALITY
        self._mocap = {
            arm: int(model.body_mocapid[mujoco.mj_name2id(model, body, f"grip_{arm}")]) for arm in ARMS
        }
        pool = int(model.neq) // len(ARMS)
        self._pool = {
            arm: [mujoco.mj_name2id(model, equality, f"{arm}_{k}") for k in range(pool)] for arm in ARMS
        }
        self._used: dict[str, list[int]] = {arm: [] for arm in ARMS}

    def place(self, arm: str, point: np.ndarray) -> None:
        self._d.mocap_pos[self._mocap[arm]] = point

    def attach(self, arm: str, nodes: list[int]) -> list[int]:
        grip = self._d.mocap_pos[self._mocap[arm]]
        positions = self._nodes_now()
        # the pool bounds how many nodes one gripper holds: the nearest (nodes come nearest first)
        for eq, node in zip(self._pool[arm], nodes, strict=False):
            self._m.eq_obj2id[eq] = self._node_bodies[node]
            self._m.eq_data[eq, 0:3] = positions[node] - grip  # anchor in the gripper's frame
            self._m.eq_data[eq, 3:6] = 0.0  # ... held at the node body's origin, which is the node
            self._d.eq_active[eq] = 1
            self._used[arm].append(eq)
        return list(nodes[: len(self._used[arm])])

    def detach(self, arm: str) -> None:
        for eq in self._used[arm]:
            self._d.eq_active[eq] = 0
        self._used[arm] = []


class MujocoPhysics(ClothPhysics):
    # A towel dropped 5 cm bounces off the table and is still for one 1/60 s step at the bottom of the
    # bounce, 2.3 mm inside it; calm for 0.05 s on end it rests at its 2.6 mm. (PyBullet's heavily
    # damped cloth does not bounce: it keeps the first calm step.)
    calm_hold = 0.05

    def __init__(self, setup: PhysicsSetup):
        import mujoco  # here: the [mujoco] extra is optional and importing clasp_cli.sim must stay light

        super().__init__(setup)
        self._mj = mujoco
        self._m = mujoco.MjModel.from_xml_string(model_xml(setup))
        self._d = mujoco.MjData(self._m)
        count = int(self._m.flex_vertnum[0])
        adr = int(self._m.flex_vertadr[0])
        bodies = np.asarray(self._m.flex_vertbodyid[adr : adr + count], dtype=np.int64)
        joints = np.asarray(self._m.body_jntadr[bodies], dtype=np.int64)
        if (np.asarray(self._m.body_jntnum[bodies]) != 3).any():
            raise RuntimeError("MuJoCo flex nodes were expected to have three slide joints each")
        self._qadr = np.asarray(self._m.jnt_qposadr[joints], dtype=np.int64)[:, None] + np.arange(3)
        self._vadr = np.asarray(self._m.jnt_dofadr[joints], dtype=np.int64)[:, None] + np.arange(3)
        self._rest = np.asarray(self._m.body_pos[bodies], dtype=float).copy()
        self._drag = setup.mujoco.drag * setup.mass / count  # N s/m a node
        w = mujoco.mjtWarning
        self._bad_warnings = (int(w.mjWARN_BADQPOS), int(w.mjWARN_BADQVEL), int(w.mjWARN_BADQACC))
        self._warned = 0
        self._ready(MujocoHands(mujoco, self._m, self._d, bodies, self.nodes_now))

    def nodes_now(self) -> np.ndarray:
        return self._rest + self._d.qpos[self._qadr]

    def _advance(self) -> None:
        if self._drag:  # MuJoCo refuses joint damping on flex nodes: apply it as a force
            self._d.qfrc_applied[self._vadr] = -self._drag * self._d.qvel[self._vadr]
        self._mj.mj_step(self._m, self._d)

    def _read_nodes(self) -> np.ndarray:
        return self.nodes_now()

    def _write_nodes(self, positions: np.ndarray) -> None:
        self._d.qpos[self._qadr] = positions - self._rest
        self._d.qvel[self._vadr] = 0.0
        self._mj.mj_forward(self._m, self._d)

    def _engine_trouble(self) -> str:
        # MuJoCo resets the state by itself on a bad qpos/qvel/qacc and only counts a warning
        count = sum(int(self._d.warning[w].number) for w in self._bad_warnings)
        if count > self._warned:
            self._warned = count
            return "MuJoCo found the simulation unstable (a non-finite or huge value) and reset it"
        return ""

    def _close_engine(self) -> None:
        self._m = self._d = None
