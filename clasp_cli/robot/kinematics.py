"""Two real arms: their robot description, inverse and forward kinematics, and the arms' clearance.

The description is the Franka Emika Panda that ships inside the `pybullet` wheel (pybullet_data), so
nothing is downloaded. PyBullet runs here only as a kinematics library (a private DIRECT client, no
cloth, no stepping): its damped-least-squares IK, refined from the previous solution and checked by
forward kinematics, and its closest-point query between the two arms.

The tool frame is `panda_grasptarget` (between the fingertips): z along the fingers, the fingers
closing along y. CLASP's tool poses (robot/formats.py) point z down and x along the held edge, so the
fingers close across the edge.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.robot.transforms import matrix_quaternion, quaternion_matrix


@dataclass(frozen=True)
class ArmDescription:
    """What the planner needs of an arm model: where its URDF is, its joints, limits and tool link."""

    name: str
    urdf: str  # relative to pybullet_data
    joints: tuple[int, ...]  # the arm's revolute joint indices, base to tip
    tool_link: int
    v_max: tuple[float, ...]  # rad/s
    a_max: tuple[float, ...]  # rad/s^2
    rest: tuple[float, ...]  # the null-space posture IK leans toward (elbow up, wrist down)
    finger_joints: tuple[int, ...] = ()
    finger_open: float = 0.04  # m per finger
    # The reach model the tool's lean is chosen with (DualArm.lean): the shoulder (the second joint's
    # axis) this high above the base, the wrist this far behind the tool point along the tool's z, and
    # the wrist comfortably this far from the shoulder (short of the arm stretched straight) and no nearer
    # than closest_comfortable
    shoulder_height: float = 0.333
    wrist_to_tool: float = 0.212
    comfortable_reach: float = 0.62
    closest_comfortable: float = 0.3  # nearer, the elbow folds toward its limit

    @property
    def dof(self) -> int:
        return len(self.joints)


# Franka's published limits (frankaemika.github.io, "Robot and interface specifications"): joint
# velocities 2.175 rad/s (joints 1-4) and 2.61 (5-7); accelerations 15, 7.5, 10, 12.5, 15, 20, 20 rad/s^2.
PANDA = ArmDescription(
    name="panda",
    urdf="franka_panda/panda.urdf",
    joints=(0, 1, 2, 3, 4, 5, 6),
    tool_link=11,
    v_max=(2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61),
    a_max=(15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0),
    rest=(0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785),
    finger_joints=(9, 10),
)
ARM_MODELS = {"panda": PANDA}

POSITION_TOLERANCE_M = 5e-4  # an IK solution must put the tool this close to its target
ORIENTATION_TOLERANCE_RAD = 0.01
RANDOM_RESTARTS = 12  # random postures tried after the seeds (only when they miss)
REFINE_ITERATIONS = 30  # damped Newton steps after PyBullet's IK (they converge in 3-6 where reachable)
FD_STEP = 1e-6  # rad: finite-difference step of the Jacobian
DAMPING = 1e-3  # damped least squares: keeps steps bounded near singular postures
# DualArm.part: arms closer than PART_BELOW_M at a knot swing their elbows apart in the null space of the
# tool poses, up to PART_STEPS steps of at most PART_STEP_RAD a joint (a step a knot keeps the posture
# change gradual along a path); the clearance gradient by PART_PROBE_RAD differences, seen to PART_WITHIN_M
PART_BELOW_M = 0.03
PART_STEPS = 3
PART_STEP_RAD = 0.05
PART_PROBE_RAD = 0.01
PART_WITHIN_M = 0.15
# Two grippers closer than this lean apart (DualArm.lean): a Panda hand is 20 cm across its fingers
APART_RANGE_M = 0.25
APART_TILT_RAD = float(np.radians(25.0))
# Heights over the table (m) between which the lean allowed grows from the table's to the lifted one
LIFTED_HEIGHTS_M = (0.2, 0.5)


@dataclass(frozen=True)
class IKSolution:
    q: np.ndarray  # (dof,) joint positions
    position_error: float  # m, by forward kinematics
    orientation_error: float  # rad
    within_limits: bool

    @property
    def ok(self) -> bool:
        return (
            self.within_limits
            and self.position_error <= POSITION_TOLERANCE_M
            and self.orientation_error <= ORIENTATION_TOLERANCE_RAD
        )


class DualArm:
    """Both arms in one kinematic world whose frame is the robot's base frame."""

    def __init__(
        self,
        mounts: dict[str, tuple[ArmDescription, np.ndarray]],
        max_tilt_deg: float = 0.0,
        lifted_tilt_deg: float | None = None,
    ):
        import pybullet as p
        import pybullet_data

        self._p = p
        self.client = p.connect(p.DIRECT)
        # the lean allowed at the table, and (growing with the height) in the air: near the table the
        # fingers must reach the cloth without the hand touching the table; lifted, nothing is in the way
        self.max_tilt = float(np.radians(max_tilt_deg))
        self.lifted_tilt = float(np.radians(max_tilt_deg if lifted_tilt_deg is None else lifted_tilt_deg))
        self.arms: dict[str, ArmDescription] = {}
        self.bases: dict[str, np.ndarray] = {}
        self.bodies: dict[str, int] = {}
        self.lower: dict[str, np.ndarray] = {}
        self.upper: dict[str, np.ndarray] = {}
        for arm, (desc, base) in mounts.items():
            quat = matrix_quaternion(base[:3, :3])
            body = p.loadURDF(
                f"{pybullet_data.getDataPath()}/{desc.urdf}", base[:3, 3].tolist(), list(quat),
                useFixedBase=True, physicsClientId=self.client,
            )  # fmt: skip
            self.arms[arm], self.bodies[arm], self.bases[arm] = desc, body, np.asarray(base, float)
            info = [p.getJointInfo(body, j, physicsClientId=self.client) for j in desc.joints]
            self.lower[arm] = np.array([i[8] for i in info])
            self.upper[arm] = np.array([i[9] for i in info])
            for j in desc.finger_joints:
                p.resetJointState(body, j, desc.finger_open, physicsClientId=self.client)
            self.set(arm, np.array(desc.rest))

    def close(self) -> None:
        if self.client is not None:
            self._p.disconnect(self.client)
            self.client = None

    def __enter__(self) -> DualArm:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def lean(
        self,
        arm: str,
        target: np.ndarray,
        up: np.ndarray,
        other: np.ndarray | None = None,
        height: float = 0.0,
    ) -> np.ndarray:
        """The rotation (base frame) that leans a straight-down tool at `target` away from the arm.

        A hand pointing straight down puts the wrist `wrist_to_tool` above the tool point, which is
        out of reach for a high lift beyond the table's middle (over a hanger bar, into a box) or a far
        corner on the table. Leaning the fingers outward, about the horizontal axis across the line from
        the shoulder, brings the wrist closer. The lean is the smallest (up to the workspace's
        `max_tilt_deg` at the table; from `LIFTED_HEIGHTS_M[0]` above it, `height`, the limit grows to
        `lifted_tilt_deg` at `LIFTED_HEIGHTS_M[1]`) that keeps the wrist within `comfortable_reach` of
        the shoulder: zero wherever
        straight down is comfortable, and a continuous function of the target, so a path keeps its
        posture as the lean grows. Identity when no lean is allowed or none is needed.

        With `other` (where the other gripper is at the same moment) closer than `APART_RANGE_M`, the
        hand also leans away from it (the fingertips toward it), more the closer it is (up to
        `APART_TILT_RAD`): two hands pointing straight down at points a hand's width apart touch above the
        fingers; leaning apart, they do not."""
        limit = float(np.interp(height, LIFTED_HEIGHTS_M, (self.max_tilt, self.lifted_tilt)))
        return self._apart(target, up, other) @ self._reach_lean(arm, target, up, limit)

    def _apart(self, target: np.ndarray, up: np.ndarray, other: np.ndarray | None) -> np.ndarray:
        if other is None or self.max_tilt <= 0.0:
            return np.eye(3)
        away = np.asarray(target, float) - np.asarray(other, float)
        away = away - up * float(away @ up)
        gap = float(np.linalg.norm(away))
        if gap >= APART_RANGE_M or gap < 1e-9:
            return np.eye(3)
        tilt = min(self.max_tilt, APART_TILT_RAD) * (1.0 - gap / APART_RANGE_M)
        # the fingers lean toward the other gripper, so the hand above them leans away from its hand
        return _axis_rotation(np.cross(-up, -away / gap), tilt)

    def _reach_lean(self, arm: str, target: np.ndarray, up: np.ndarray, limit: float) -> np.ndarray:
        desc, base = self.arms[arm], self.bases[arm]
        up = np.asarray(up, float)
        shoulder = base[:3, 3] + base[:3, :3] @ np.array([0.0, 0.0, desc.shoulder_height])
        out = np.asarray(target, float) - shoulder
        out = out - up * float(out @ up)
        length = float(np.linalg.norm(out))
        if limit <= 0.0 or length < 1e-9:
            return np.eye(3)
        u = out / length

        def distance(t: float) -> float:
            wrist = target + desc.wrist_to_tool * (np.cos(t) * up - np.sin(t) * u)
            return float(np.linalg.norm(wrist - shoulder))

        if distance(0.0) > desc.comfortable_reach:  # far: the fingers lean outward

            def excess(t: float) -> float:
                return distance(t) - desc.comfortable_reach

            grid = np.linspace(0.0, limit, 46)
        elif distance(0.0) < desc.closest_comfortable:  # close in: inward, the wrist goes out

            def excess(t: float) -> float:
                return desc.closest_comfortable - distance(t)

            grid = np.linspace(0.0, -limit, 46)
        else:
            return np.eye(3)
        values = [excess(float(t)) for t in grid]
        first = next((i for i, v in enumerate(values) if v <= 0.0), None)
        if first is None:
            tilt = float(grid[int(np.argmin(values))])
        else:  # bisection between the last uncomfortable and the first comfortable grid angle
            lo, hi = float(grid[first - 1]), float(grid[first])
            for _ in range(30):
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if excess(mid) <= 0.0 else (mid, hi)
            tilt = hi
        return _axis_rotation(np.cross(-up, u), tilt)

    # ----- kinematics ------------------------------------------------------------------------------
    def set(self, arm: str, q: np.ndarray) -> None:
        body = self.bodies[arm]
        for j, value in zip(self.arms[arm].joints, q, strict=True):
            self._p.resetJointState(body, j, float(value), physicsClientId=self.client)

    def fk(self, arm: str, q: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The tool's position (3,) and rotation (3, 3) in the base frame (at q, or where the arm is)."""
        if q is not None:
            self.set(arm, q)
        state = self._p.getLinkState(
            self.bodies[arm],
            self.arms[arm].tool_link,
            computeForwardKinematics=True,
            physicsClientId=self.client,
        )
        return np.array(state[4]), quaternion_matrix(state[5])

    def link_points(self, arm: str, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Where the arm's links are at q, in the base frame, for drawing it: (chain (K, 3): the base,
        then every joint's link origin down to the hand, then the tool point; fingers (2, 2, 3): each
        finger from its link origin to its tip, which is level with the tool point)."""
        p, body, desc = self._p, self.bodies[arm], self.arms[arm]
        self.set(arm, q)
        links = sorted({*desc.joints, desc.joints[-1] + 1, desc.tool_link, *desc.finger_joints})
        states = p.getLinkStates(body, links, computeForwardKinematics=True, physicsClientId=self.client)
        at = {link: np.array(state[4]) for link, state in zip(links, states, strict=True)}
        chain = [self.bases[arm][:3, 3], *(at[j] for j in (*desc.joints, desc.joints[-1] + 1)),
                 at[desc.tool_link]]  # fmt: skip
        keep = [chain[0]]
        for point in chain[1:]:  # links whose origins coincide (joints 1 and 2, 5 and 6) are one point
            if np.linalg.norm(point - keep[-1]) > 1e-4:
                keep.append(point)
        fingers = np.array([at[f] for f in desc.finger_joints]).reshape(-1, 3)
        if len(fingers):  # fingertips: the finger origins moved along the hand's axis to the tool point
            reach = at[desc.tool_link] - fingers.mean(axis=0)
            fingers = np.stack([fingers, fingers + reach], axis=1)
        return np.array(keep), fingers.reshape(-1, 2, 3)

    def ik(
        self,
        arm: str,
        position: np.ndarray,
        rotation: np.ndarray,
        seed: np.ndarray | None = None,
        restarts: bool = True,
    ) -> IKSolution:
        """Joint positions putting the tool at (position, rotation), from `seed` (default: the rest pose);
        `restarts=False` tries the seed alone (keeping its posture along a path)."""
        desc, body = self.arms[arm], self.bodies[arm]
        p = self._p
        q = np.array(desc.rest if seed is None else seed, dtype=float)
        quat = list(matrix_quaternion(rotation))
        n_movable = len(self._movable(arm))
        lower = [*self.lower[arm], *([0.0] * (n_movable - desc.dof))]
        upper = [*self.upper[arm], *([desc.finger_open] * (n_movable - desc.dof))]
        ranges = [u - lo for lo, u in zip(lower, upper, strict=True)]
        rest = [*desc.rest, *([desc.finger_open] * (n_movable - desc.dof))]
        best = None
        if not restarts:
            # along a path: Newton steps from the last knot's solution first (PyBullet's IK leans toward
            # its rest poses and can jump to another posture between knots a centimetre apart), then
            # PyBullet's from that solution
            refined = self._refine(arm, q, np.asarray(position, float), np.asarray(rotation, float))
            found = self._checked(arm, refined, position, rotation)
            if found.ok:
                return found
        for start in self._seeds(arm, q, np.asarray(position, float))[: None if restarts else 1]:
            self.set(arm, start)
            solution = p.calculateInverseKinematics(
                body, desc.tool_link, list(map(float, position)), quat, lowerLimits=lower, upperLimits=upper,
                jointRanges=ranges, restPoses=rest, maxNumIterations=200, residualThreshold=1e-7,
                physicsClientId=self.client,
            )  # fmt: skip
            q = np.clip(np.array(solution[: desc.dof]), self.lower[arm], self.upper[arm])
            refined = self._refine(arm, q, np.asarray(position, float), np.asarray(rotation, float))
            found = self._checked(arm, refined, position, rotation)
            if found.ok:
                return found
            if best is None or found.position_error < best.position_error:
                best = found
        return best

    def _seeds(self, arm: str, seed: np.ndarray, position: np.ndarray) -> list[np.ndarray]:
        """Where IK starts: the given seed (the last solution: keeps the posture along a path), then the
        rest posture turned toward the target, then the rest posture itself."""
        base = self._p.getBasePositionAndOrientation(self.bodies[arm], physicsClientId=self.client)
        local = quaternion_matrix(base[1]).T @ (position - np.array(base[0]))
        turned = np.array(self.arms[arm].rest, dtype=float)
        turned[0] = np.clip(np.arctan2(local[1], local[0]), self.lower[arm][0], self.upper[arm][0])
        # seeded by the target itself, so a pose gets the same restarts whatever was solved before it
        # (in one process, a plan's joints do not depend on the plans solved earlier)
        key = np.round(np.asarray(position, float) * 1e4).astype(np.int64)
        rng = np.random.default_rng([int(k) % (2**32) for k in key])
        restarts = [rng.uniform(self.lower[arm], self.upper[arm]) for _ in range(RANDOM_RESTARTS)]
        return [seed, turned, np.array(self.arms[arm].rest, dtype=float), *restarts]

    def _refine(self, arm: str, q: np.ndarray, position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
        """Damped least-squares Newton steps on the full pose error, within the joint limits: PyBullet's
        IK alone stops 0.3-4 mm short of the target; a few steps from there reach 1e-6 m. The Jacobian
        is taken by finite differences of forward kinematics (PyBullet's calculateJacobian is expressed
        about the link's centre of mass and in the base's axes, not the tool frame's)."""
        best, best_error = q, np.inf
        for _ in range(REFINE_ITERATIONS):
            at, rot = self.fk(arm, q)
            error = np.concatenate([position - at, _rotation_error(rot, rotation)])
            size = float(np.linalg.norm(error))
            if size < best_error:
                best, best_error = q, size
            if np.linalg.norm(error[:3]) < 1e-7 and np.linalg.norm(error[3:]) < 1e-6:
                break
            jac = self._jacobian(arm, q, (at, rot))
            step = jac.T @ np.linalg.solve(jac @ jac.T + DAMPING**2 * np.eye(6), error)
            q = np.clip(q + step, self.lower[arm], self.upper[arm])
        return best  # out of reach, the steps wander: the closest pose tried

    def _movable(self, arm: str) -> list[int]:
        p, body = self._p, self.bodies[arm]
        count = p.getNumJoints(body, physicsClientId=self.client)
        return [
            j
            for j in range(count)
            if p.getJointInfo(body, j, physicsClientId=self.client)[2] != p.JOINT_FIXED
        ]

    def _checked(self, arm, q, position, rotation) -> IKSolution:
        at, rot = self.fk(arm, q)
        position_error = float(np.linalg.norm(at - np.asarray(position)))
        cos = (np.trace(rot.T @ np.asarray(rotation)) - 1.0) / 2.0
        orientation_error = float(np.arccos(np.clip(cos, -1.0, 1.0)))
        within = bool(np.all(q >= self.lower[arm] - 1e-6) and np.all(q <= self.upper[arm] + 1e-6))
        return IKSolution(q, position_error, orientation_error, within)

    def _jacobian(
        self, arm: str, q: np.ndarray, pose: tuple[np.ndarray, np.ndarray] | None = None
    ) -> np.ndarray:
        """The tool pose's (6, dof) Jacobian at q by finite differences of forward kinematics (`pose`: the
        tool's pose at q, when already known)."""
        at, rot = pose if pose is not None else self.fk(arm, q)
        jac = np.empty((6, len(q)))
        for j in range(len(q)):
            dq = q.copy()
            dq[j] += FD_STEP
            at_j, rot_j = self.fk(arm, dq)
            jac[:3, j] = (at_j - at) / FD_STEP
            jac[3:, j] = _rotation_error(rot, rot_j) / FD_STEP
        return jac

    def part(self, q: dict[str, np.ndarray], steps: int = PART_STEPS) -> tuple[dict[str, np.ndarray], float]:
        """Postures with the same tool poses and the arms' links farther apart: each arm's joints move in
        the null space of its tool pose (a 7-joint arm swings its elbow about the shoulder-wrist line) up
        the gradient of the arms' clearance, at most PART_STEP_RAD a joint a step, each step refined back
        onto the pose and kept only if the arms moved apart. What two real arms do when their elbows
        would meet over the table between them: the tools stay where the plan puts them. Returns the
        postures and their clearance (seen to PART_WITHIN_M)."""
        q = {arm: np.array(v, dtype=float) for arm, v in q.items()}
        poses = {arm: self.fk(arm, q[arm]) for arm in q}  # every step is refined back onto these
        gap = self.clearance(q, within=PART_WITHIN_M)
        for _ in range(steps):
            moved = False
            for arm in q:
                at, rot = poses[arm]
                grad = np.empty(len(q[arm]))
                for j in range(len(q[arm])):
                    trial = dict(q)
                    trial[arm] = q[arm].copy()
                    trial[arm][j] += PART_PROBE_RAD
                    grad[j] = (self.clearance(trial, within=PART_WITHIN_M) - gap) / PART_PROBE_RAD
                jac = self._jacobian(arm, q[arm])
                pinv = jac.T @ np.linalg.inv(jac @ jac.T + DAMPING**2 * np.eye(6))
                null = np.eye(len(q[arm])) - pinv @ jac
                step = null @ grad
                size = float(np.abs(step).max())
                if size < 1e-9:
                    continue
                candidate = np.clip(q[arm] + step * (PART_STEP_RAD / size), self.lower[arm], self.upper[arm])
                candidate = self._refine(arm, candidate, at, rot)
                if not self._checked(arm, candidate, at, rot).ok:
                    continue
                trial = dict(q)
                trial[arm] = candidate
                wider = self.clearance(trial, within=PART_WITHIN_M)
                if wider > gap:
                    q, gap, moved = trial, wider, True
            if not moved:
                break
        return q, gap

    def clearance(self, q: dict[str, np.ndarray], within: float = 0.05) -> float:
        """The smallest distance between the two arms at joint positions `q` (capped at `within`)."""
        for arm, value in q.items():
            self.set(arm, value)
        a, b = (self.bodies[arm] for arm in ("left", "right"))
        points = self._p.getClosestPoints(a, b, within, physicsClientId=self.client)
        return min((pt[8] for pt in points), default=within)


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues: the rotation by `angle` about the unit vector `axis`."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * cross + (1.0 - np.cos(angle)) * cross @ cross


def _rotation_error(current: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The rotation vector (axis * angle, base frame) turning `current` into `target`."""
    r = target @ current.T
    cos = np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0)
    angle = float(np.arccos(cos))
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    if angle < 1e-9:
        return 0.5 * axis
    if np.pi - angle < 1e-6:  # a half turn: the axis from the symmetric part
        w, v = np.linalg.eigh((r + np.eye(3)) / 2.0)
        return v[:, -1] * angle
    return axis * (angle / (2.0 * np.sin(angle)))
