"""PyBullet plumbing: one DIRECT client per scene, the rigid parts, the cloth soft body, node read-out.

Every call names its physicsClientId, so scenes in one process never share state. The pybullet module
is passed in by the caller (imported inside ClothScene), keeping `import clasp_cli.sim` free of it.
"""

from __future__ import annotations

import itertools
import math
import tempfile
from pathlib import Path

import numpy as np

from clasp_cli.sim.params import ClothParams
from clasp_cli.sim.rigid import BoxPart, CylinderPart, Part


def connect(p, dt: float, gravity: float) -> int:
    """A fresh deformable world (the default world ignores every cloth parameter)."""
    client = p.connect(p.DIRECT)
    p.resetSimulation(p.RESET_USE_DEFORMABLE_WORLD, physicsClientId=client)
    p.setGravity(0.0, 0.0, gravity, physicsClientId=client)  # before loadSoftBody: captured at load
    p.setTimeStep(dt, physicsClientId=client)
    return client


def _quaternion(p, part: Part) -> list[float]:
    if isinstance(part, CylinderPart):  # PyBullet cylinders run along local z: lay it along x, then yaw
        return list(p.getQuaternionFromEuler([0.0, math.pi / 2, part.yaw]))
    return list(p.getQuaternionFromEuler([0.0, 0.0, part.yaw]))


def add_rigid(p, client: int, parts: list[Part], friction: float) -> list[int]:
    """Static collision bodies for the parts. The table is a thick box: a GEOM_PLANE table exploded."""
    bodies = []
    for part in parts:
        if isinstance(part, BoxPart):
            shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=list(part.half), physicsClientId=client)
        else:
            shape = p.createCollisionShape(
                p.GEOM_CYLINDER, radius=part.radius, height=part.length, physicsClientId=client
            )
        body = p.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=shape,
            basePosition=list(part.centre),
            baseOrientation=_quaternion(p, part),
            physicsClientId=client,
        )
        p.changeDynamics(body, -1, lateralFriction=friction, physicsClientId=client)
        bodies.append(body)
    return bodies


def load_cloth(p, client: int, obj_text: str, mass: float, params: ClothParams) -> int:
    """The garment as a mass-spring soft body; the .obj's vertices are its rest shape and node order."""
    with tempfile.TemporaryDirectory(prefix="clasp-cloth-") as tmp:
        path = Path(tmp) / "garment.obj"
        path.write_text(obj_text)
        body = p.loadSoftBody(
            str(path),
            basePosition=[0.0, 0.0, 0.0],
            scale=1.0,
            mass=mass,
            useNeoHookean=0,  # FEM needs a tetrahedral mesh; on triangles it has no internal forces
            useMassSpring=1,
            useBendingSprings=1,
            springElasticStiffness=params.stiffness,
            springDampingStiffness=params.damping,
            springDampingAllDirections=1,
            springBendingStiffness=params.bending,
            frictionCoeff=params.friction,
            useFaceContact=int(params.face_contact),
            useSelfCollision=int(params.self_collision),
            collisionMargin=params.margin,
            physicsClientId=client,
        )
    if body < 0:
        raise RuntimeError("PyBullet could not load the garment mesh as a soft body")
    # A sleeping cloth later lets a grasp drag a single node (stretch 17x): never let it sleep.
    p.changeDynamics(body, -1, activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=client)
    return body


def read_nodes(p, client: int, body: int) -> np.ndarray:
    """Simulation node positions (N, 3), in the .obj's vertex order."""
    count, positions = p.getMeshData(body, -1, flags=p.MESH_DATA_SIMULATION_MESH, physicsClientId=client)
    # fromiter over the flattened tuples: half the time of np.array on a tuple of tuples (150 vs 320 us)
    flat = np.fromiter(itertools.chain.from_iterable(positions), dtype=np.float64, count=3 * count)
    return flat.reshape(count, 3)


def write_nodes(p, client: int, body: int, positions: np.ndarray) -> None:
    """Set every node position exactly (how crumpled and injected states are made)."""
    p.resetMeshData(body, vertices=np.asarray(positions, dtype=float).tolist(), physicsClientId=client)
