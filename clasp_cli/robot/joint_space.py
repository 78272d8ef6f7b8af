"""The grippers' timed Cartesian paths as joint trajectories of two real arms, timed by TOPP-RA in joint
space (docs/robot.md).

Each rest-to-rest piece of the Cartesian plan (the primitives' straight moves) is solved by inverse
kinematics at knots a centimetre apart, each seeded with the last solution so the arm keeps its
posture, and the knots become one path through the 20 numbers [left joints (7), right joints (7), left
tool xyz, right tool xyz]. One TOPP-RA run over that path meets the arms' joint velocity and
acceleration limits and the cloth's Cartesian limits at once, and both arms stay on one clock, as
the cloth between them needs. Before anything is written: a knot out of reach, outside the joint
limits, or with the arms closer than `MIN_CLEARANCE_M` fails with the plan step it belongs to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.motion import ArmPlan, GripperEvent, MotionLimits, Trajectory
from clasp_cli.motion.errors import InfeasibleMotion
from clasp_cli.robot.formats import gripper_yaws, held_masks, tool_rotation
from clasp_cli.robot.kinematics import PART_BELOW_M
from clasp_cli.robot.transforms import apply

KNOT_SPACING_M = 0.01  # IK knots along a move; the joint spline between them stays within ~0.1 mm
# Where the spline between 1 cm knots leaves the path (the joints turn fast near the edge of reach or
# while the tool leans), the move is solved again with knots this much closer, and then closer still
KNOT_REFINEMENTS = (4, 16)
MAX_TRACKING_ERROR_M = 0.002  # the tool may leave the Cartesian path by this between knots
MIN_CLEARANCE_M = 0.01  # the arms' links never closer than this
CLEARANCE_SEEN_M = 0.05  # DualArm.clearance's default reach: farther apart reads as this
LIMIT_MARGIN = 0.95  # TOPP-RA gets 95% of each joint limit: round-off never lands on the limit itself
WRIST_MARGIN_RAD = 0.5  # a free hand turns half round only for a wrist this much nearer mid-range
HELD_LOOKAHEAD = 6  # points of the next held move a free hand's half turn is judged on
REST_SPEED = 1e-9  # m/s: a sample this slow is a stop between two straight moves
MAX_BACKTRACKS = 8  # half-turn choices revisited (to_joint_space) before the first failure is final


class RobotMotionError(ValueError):
    """A step the arms cannot do (out of reach, past a joint limit, a collision): where and why; `arm`:
    the arm that cannot (None: both, or the pair, as in a collision)."""

    def __init__(self, message: str, arm: str | None = None):
        super().__init__(message)
        self.arm = arm


@dataclass(frozen=True)
class JointPlan:
    """Joint positions of every arm sampled every `dt` on one clock, plus the gripper events."""

    dt: float
    joint_names: dict[str, list[str]]
    trajectories: dict[str, Trajectory]
    events: tuple[GripperEvent, ...]
    tracking_error_m: float  # largest distance of the tool (by FK) from the Cartesian path it follows
    min_clearance_m: float  # closest the two arms came, at the knots
    # (Cartesian plan time, joint plan time) at both ends of every rest-to-rest move: the two clocks
    # agree at the rests and run at their own pace between (TOPP-RA times each in its own space)
    breaks: tuple[tuple[float, float], ...] = ()
    # per arm, the tool point (base frame) the joint path carries beside the joints, at every sample
    tools: dict[str, np.ndarray] | None = None

    @property
    def duration(self) -> float:
        return float(next(iter(self.trajectories.values())).times[-1])


def _rest_cuts(plan: ArmPlan) -> list[int]:
    """Sample indices where every gripper is at rest: the ends of straight moves."""
    speed = np.max([np.linalg.norm(plan.trajectories[a].velocities, axis=1) for a in plan.arms], axis=0)
    rest = np.flatnonzero(speed <= REST_SPEED)
    cuts = sorted({0, len(plan.times) - 1, *rest.tolist()})
    return cuts


def to_joint_space(
    chunks: list[ArmPlan],
    labels: list[str],
    kinematics,
    base_from_table: np.ndarray,
    cartesian: MotionLimits,
    start: dict[str, np.ndarray] | None = None,
) -> JointPlan:
    """Joint trajectories for the played chunks (one ArmPlan per primitive phase, `labels` saying which
    plan step each belongs to), from the joint positions `start` (where the arms are: the end of the
    last cycle; None: IK from the arms' rest posture). Raises RobotMotionError at the first step the
    arms cannot do."""
    whole = ArmPlan.concat(chunks)
    yaws, holding = gripper_yaws(whole), held_masks(whole)
    arms = list(whole.arms)
    descs = {arm: kinematics.arms[arm] for arm in arms}
    v_joint = [v * LIMIT_MARGIN for arm in arms for v in descs[arm].v_max]
    a_joint = [a * LIMIT_MARGIN for arm in arms for a in descs[arm].a_max]
    limits = MotionLimits(v_max=(*v_joint, *(cartesian.v_max * len(arms))),
                          a_max=(*a_joint, *(cartesian.a_max * len(arms))))  # fmt: skip
    seeds = {arm: np.array(descs[arm].rest, dtype=float) for arm in arms}
    # every sample's tool point in the base frame and height over the table: what a free hand's choice
    # of half turn looks ahead at (the held move after its grasp)
    ahead = {arm: (apply(base_from_table, whole.positions(arm)), whole.positions(arm)[:, 2]) for arm in arms}
    last_knot: list[np.ndarray] = []  # the last knot solved: the next move starts from it exactly
    if start is not None:
        seeds = {arm: np.asarray(start[arm], dtype=float) for arm in arms}
        at = [apply(base_from_table, whole.positions(arm)[0]) for arm in arms]
        last_knot.append(np.concatenate([*(seeds[arm] for arm in arms), *at]))
    flips = {arm: 0 for arm in arms}  # 1: this gripper works turned half round (robot/formats.py yaw + pi)
    # every rest-to-rest move: (chunk index, first sample, last sample, the chunk's first sample in whole)
    moves, offset_in = [], 0
    for index, chunk in enumerate(chunks):
        cuts = _rest_cuts(chunk)
        moves += [(index, a, b, offset_in) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]
        offset_in += len(chunk.times) - 1
    # Solved in order. Before its grasp a free hand chooses which half turn to work in (the one leaving
    # its wrist the most room over the held move after it, judged on a few points ahead); where the held
    # move then fails all the same (that arm cannot reach, or the arms meet), the solve goes back to that
    # choice and takes the other half turn (each choice revisited once), as a planner backtracks
    solved: list[tuple[Trajectory, float, float]] = []
    states: list[tuple] = []  # the solver's state before each move
    choices: list[dict[str, int]] = []  # per move: the half turns a free hand chose there
    forced: dict[tuple[int, str], int] = {}
    first_error: RobotMotionError | None = None
    i, tries = 0, 0
    while i < len(moves):
        index, a, b, offset = moves[i]
        if len(states) <= i:
            states.append(({arm: q.copy() for arm, q in seeds.items()}, dict(flips), list(last_knot)))
        force = {arm: flip for (move, arm), flip in forced.items() if move == i}
        chose: dict[str, int] = {}
        try:
            solved.append(_piece(chunks[index], a, b, offset, yaws, holding, arms, kinematics,
                                 base_from_table, seeds, flips, limits, labels[index], last_knot, ahead,
                                 force, chose))  # fmt: skip
            choices.append(chose)
            i += 1
            continue
        except RobotMotionError as exc:
            first_error = first_error or exc
            # the arm that failed, or (the arms meeting) either: the latest choice not yet revisited
            suspects = [exc.arm] if exc.arm is not None else arms
            back, arm = next(((j, arm) for j in range(i - 1, -1, -1) for arm in suspects
                              if arm in choices[j] and (j, arm) not in forced), (None, None))  # fmt: skip
            if back is None or tries >= MAX_BACKTRACKS:
                raise first_error from None
            tries += 1
            forced[(back, arm)] = 1 - choices[back][arm]
        # back to the move where that half turn was chosen, in the state the solver had before it
        for key in [key for key in forced if key[0] > back]:
            del forced[key]
        del solved[back:], choices[back:], states[back + 1 :]
        seeds.clear()
        seeds.update({arm: q.copy() for arm, q in states[back][0].items()})
        flips.update(states[back][1])
        last_knot[:] = states[back][2]
        i = back
    pieces: list[Trajectory] = [piece for piece, _, _ in solved]
    tracking = max([0.0, *(err for _, err, _ in solved)])
    clearance = min([np.inf, *(gap for _, _, gap in solved)])
    events: list[GripperEvent] = []
    breaks: list[tuple[float, float]] = []
    out_at = {}  # the joint plan's clock at each move's start
    clock = 0.0
    for (index, a, b, offset), piece in zip(moves, pieces, strict=True):
        breaks += [
            (float(whole.times[offset + a]), clock),
            (float(whole.times[offset + b]), clock + piece.duration),
        ]
        out_at.setdefault(index, clock)
        clock += piece.duration
    chunk_start, chunk_end = 0.0, 0.0
    for index, chunk in enumerate(chunks):  # each chunk's gripper events, at the same share of its time
        chunk_start = out_at.get(index, chunk_end)
        chunk_end = max(
            (breaks[2 * k + 1][1] for k, m in enumerate(moves) if m[0] == index), default=chunk_start
        )
        for event in chunk.events:
            share = event.time / chunk.duration if chunk.duration > 0 else 1.0
            at = chunk_start + share * (chunk_end - chunk_start)
            events.append(GripperEvent(at, event.arm, event.action, event.point))
    if not pieces:  # nothing moves: stand where the seeds put the arms
        q = np.concatenate([seeds[arm] for arm in arms])
        pieces.append(Trajectory.still(np.concatenate([q, np.zeros(3 * len(arms))])))
    joint = Trajectory.concat(pieces).sample(whole.dt)
    n = sum(descs[arm].dof for arm in arms)
    trajectories, start = {}, 0
    for arm in arms:
        dof = descs[arm].dof
        cols = slice(start, start + dof)
        acc = None if joint.accelerations is None else joint.accelerations[:, cols]
        trajectories[arm] = Trajectory(joint.times, joint.positions[:, cols], joint.velocities[:, cols], acc)
        start += dof
    assert start == n
    names = {arm: [f"{arm}_{descs[arm].name}_joint{j + 1}" for j in range(descs[arm].dof)] for arm in arms}
    tools = {arm: joint.positions[:, n + 3 * i : n + 3 * i + 3] for i, arm in enumerate(arms)}
    return JointPlan(whole.dt, names, trajectories, tuple(events), tracking, float(clearance),
                     tuple(breaks), tools)  # fmt: skip


def _piece(chunk, a, b, offset, yaws, holding, arms, kinematics, base_from_table, seeds, flips, limits,
           label, last_knot, ahead, force=None, chose=None):  # fmt: skip
    """One rest-to-rest move: IK at the knots, one TOPP-RA run over [joints..., tool xyz...]; where the
    tool would leave the path between the knots, the move is solved again with denser knots. `force`:
    per free arm, the half turn to take for its next grasp (else chosen); `chose` gets the choices."""
    force, chose = force or {}, chose if chose is not None else {}
    start = ({arm: q.copy() for arm, q in seeds.items()}, dict(flips), list(last_knot))
    for density in (1, *KNOT_REFINEMENTS):
        seeds.update({arm: q.copy() for arm, q in start[0].items()})
        flips.update(start[1])
        last_knot[:] = start[2]
        chose.clear()
        try:
            return _solve_piece(chunk, a, b, offset, yaws, holding, arms, kinematics, base_from_table,
                                seeds, flips, limits, label, last_knot, KNOT_SPACING_M / density,
                                ahead, force, chose)  # fmt: skip
        except _OffPath as exc:
            off = exc
        except InfeasibleMotion as exc:  # the joint spline through these knots cannot be timed
            off = exc
    if isinstance(off, InfeasibleMotion):
        raise RobotMotionError(
            f"{label}: no timing of this move keeps the arms within their joint limits ({off})"
        )
    raise RobotMotionError(
        f"{label}: the arms would leave the path by {off.error * 1000:.1f} mm (a change of posture "
        "mid-move: the target is at the edge of what the arm can reach in one posture)"
    )


class _OffPath(Exception):
    def __init__(self, error: float):
        super().__init__(error)
        self.error = error


def _solve_piece(chunk, a, b, offset, yaws, holding, arms, kinematics, base_from_table, seeds, flips,
                 limits, label, last_knot, spacing, ahead, force, chose):  # fmt: skip
    from clasp_cli.motion import make_path, time_parameterize

    positions = {arm: apply(base_from_table, chunk.positions(arm)[a : b + 1]) for arm in arms}
    # carrying cloth during this move (the masks of the whole plan: a grasp closes in an earlier chunk)
    held = {arm: bool(holding[arm][offset + a : offset + b].any()) for arm in arms}
    travel = max(float(np.linalg.norm(np.diff(positions[arm], axis=0), axis=1).sum()) for arm in arms)
    count = max(2, int(np.ceil(travel / spacing)) + 1)
    index = np.unique(np.linspace(0, b - a, count).round().astype(int))
    up = base_from_table[:3, :3]
    knots, gap = [], np.inf
    preferred: dict[str, int] = {}  # a free hand's half turns for this move, judged at its first knot
    for k in index:
        if k == 0 and last_knot:  # where the previous move ended: the same joints, bit for bit
            knots.append(last_knot[0])
            continue
        q_all, cart = [], []
        for arm in arms:
            target = positions[arm][k]
            yaw = float(yaws[arm][offset + a + k]) + flips[arm] * np.pi
            # along the move: keep the posture (the seed alone); a free gripper is the same turned half
            # round, so that is tried next, and it may then change posture (anything else jumps)
            # near the edge of reach the fingers lean outward; near the other gripper, away from it
            others = [positions[o][k] for o in arms if o != arm]
            height = float(chunk.positions(arm)[a + k][2])  # the task frame's z: over the table
            lean = kinematics.lean(arm, target, up[:, 2], others[0] if others else None, height)
            solution = kinematics.ik(arm, target, lean @ up @ tool_rotation(yaw), seeds[arm], restarts=False)
            if not solution.ok and not (held[arm] and k > 0):  # holding: never turn the wrist round
                other = kinematics.ik(
                    arm, target, lean @ up @ tool_rotation(yaw + np.pi), seeds[arm], restarts=False
                )
                if other.ok:
                    solution, flips[arm] = other, 1 - flips[arm]
            if solution.ok and not held[arm]:
                # a free hand takes the half turn that leaves its wrist the most room: holding, it must not
                # turn the wrist round (that would twist the cloth), so the turns a held move needs come
                # out of that room; judged over the next held move when there is one, else here
                hold = _next_hold(holding[arm], offset + a + k)
                half = lean @ up @ tool_rotation(yaw + np.pi)
                if hold is None:
                    turned = _wrist_turned(kinematics, arm, target, half, solution.q)
                else:  # decided once a move, with the held move after the grasp in view
                    if arm not in preferred and arm in force:  # a choice revisited (to_joint_space)
                        preferred[arm] = chose[arm] = force[arm]
                        turned = None
                        if force[arm] != flips[arm]:
                            turned = _turn_half(kinematics, arm, target, half, solution.q)
                    elif arm not in preferred:

                        def margin(q, flip, arm=arm, hold=hold):
                            return _held_wrist_margin(kinematics, arm, q, flip, hold, yaws, ahead, up, arms)

                        turned = _wrist_turned(kinematics, arm, target, half, solution.q, margin, flips[arm])
                        preferred[arm] = flips[arm] if turned is None else 1 - flips[arm]
                        chose[arm] = preferred[arm]
                    else:
                        turned = None
                        if preferred[arm] != flips[arm]:  # not turned yet where that was out of reach
                            turned = _turn_half(kinematics, arm, target, half, solution.q)
                if turned is not None:
                    solution, flips[arm] = turned, 1 - flips[arm]
            if not solution.ok and (not held[arm] or k == 0):
                for turn in (0, 1):
                    other = kinematics.ik(
                        arm, target, lean @ up @ tool_rotation(yaw + turn * np.pi), seeds[arm]
                    )
                    if other.ok:
                        solution, flips[arm] = other, (flips[arm] + turn) % 2
                        break
            if not solution.ok:
                why = ("past a joint limit" if not solution.within_limits else
                       f"out of reach ({solution.position_error * 100:.1f} cm short)")  # fmt: skip
                if held[arm] and k > 0:
                    turned = kinematics.ik(
                        arm, target, lean @ up @ tool_rotation(yaw + np.pi), seeds[arm], restarts=False
                    )
                    if turned.ok:  # the pose is in reach: only the wrist's range ends
                        why = "its wrist would have to turn half round while it holds the cloth"
                where = ", ".join(f"{c:.3f}" for c in target)
                raise RobotMotionError(
                    f"{label}: the {arm} arm cannot reach ({where}) in the base frame: {why}", arm
                )
            seeds[arm] = solution.q
            q_all.append(solution.q)
            cart.append(target)
        here = kinematics.clearance({arm: seeds[arm] for arm in arms})
        if here < PART_BELOW_M and len(arms) == 2:  # elbows closing in: swing them apart, tools kept
            parted, parted_gap = kinematics.part({arm: seeds[arm] for arm in arms})
            seeds.update(parted)
            q_all = [parted[arm] for arm in arms]
            here = min(parted_gap, CLEARANCE_SEEN_M)  # as clearance() reports it
        gap = min(gap, here)
        if gap < MIN_CLEARANCE_M:
            raise RobotMotionError(f"{label}: the arms would collide (links {gap * 100:.1f} cm apart)")
        knots.append(np.concatenate([*q_all, *cart]))
    last_knot[:] = [knots[-1]]
    knots = np.array(knots)
    if len(knots) < 2 or np.allclose(knots[0], knots[-1]):
        last_knot[:] = [knots[0]]  # standing still: where it stands, exactly
        still = Trajectory.still(knots[0], chunk.times[b] - chunk.times[a])
        return still, 0.0, gap
    path = make_path(knots, "spline") if len(knots) > 2 else make_path(knots, "linear")
    timed = time_parameterize(path, limits)
    tracking = _tracking_error(timed, arms, kinematics, [arm for arm in arms if held[arm]])
    if tracking > MAX_TRACKING_ERROR_M:
        raise _OffPath(tracking)
    return timed, tracking, gap


def _next_hold(held: np.ndarray, at: int) -> tuple[int, int] | None:
    """The samples [start, stop) of the arm's next hold of the cloth after sample `at`; None: none."""
    ahead = np.flatnonzero(held[at:])
    if not len(ahead):
        return None
    start = at + int(ahead[0])
    ends = np.flatnonzero(~held[start:])
    return start, start + (int(ends[0]) if len(ends) else len(held) - start)


def _held_wrist_margin(kinematics, arm, q, flip, hold, yaws, ahead, up, arms) -> float:
    """How far the arm's wrist joint stays from its limits over the held move `hold` (samples), solved
    from posture `q` with the gripper turned `flip` half turns, at HELD_LOOKAHEAD points along it;
    -inf where a point is out of reach. A held wrist never turns round, so this is what decides the
    half turn before the grasp: nearest mid-range at the grasp left fold-tshirt's right wrist at -1.5
    rad, and the carry to the shoulders turned it 1.45 rad more (the base swings round beneath it)."""
    lower, upper = kinematics.lower[arm][-1], kinematics.upper[arm][-1]
    positions, heights = ahead[arm]
    others = [ahead[o][0] for o in arms if o != arm]
    seed, lo, hi = np.array(q, dtype=float), np.inf, -np.inf
    for j in np.unique(np.linspace(hold[0], hold[1] - 1, HELD_LOOKAHEAD).round().astype(int)):
        target = positions[j]
        lean = kinematics.lean(arm, target, up[:, 2], others[0][j] if others else None, float(heights[j]))
        rotation = lean @ up @ tool_rotation(float(yaws[arm][j]) + flip * np.pi)
        solution = kinematics.ik(arm, target, rotation, seed, restarts=False)
        if not solution.ok:
            return -np.inf
        seed = solution.q
        lo, hi = min(lo, float(seed[-1])), max(hi, float(seed[-1]))
    return min(lo - lower, upper - hi)


def _turn_half(kinematics, arm, target, rotation, q):
    """The solution for `rotation` (the gripper turned half round) from posture `q` with the last joint
    turned by pi toward the middle of its range, the rest refined; None where that is out of range."""
    lower, upper = kinematics.lower[arm][-1], kinematics.upper[arm][-1]
    seed = np.array(q, dtype=float)
    seed[-1] += -np.pi if seed[-1] > 0.5 * (lower + upper) else np.pi
    if not lower <= seed[-1] <= upper:
        return None
    turned = kinematics.ik(arm, target, rotation, seed, restarts=False)
    return turned if turned.ok else None


def _wrist_turned(kinematics, arm, target, rotation, q, margin=None, flip: int = 0):
    """The solution for the gripper turned half round from posture `q` (the last joint turned by pi
    toward the middle of its range, the rest refined), when it leaves the wrist farther from its limits
    by more than `WRIST_MARGIN_RAD`; else None (no flip-flopping between two equally good halves).

    `margin(q, flip)`: the wrist's margin over the arm's next held move from posture q with `flip`
    half turns (_held_wrist_margin); without it, the margin here and now (nearer mid-range)."""
    lower, upper = kinematics.lower[arm][-1], kinematics.upper[arm][-1]
    turned = _turn_half(kinematics, arm, target, rotation, q)
    if turned is None:
        return None
    if margin is None:
        now, then = (min(w - lower, upper - w) for w in (float(q[-1]), float(turned.q[-1])))
    else:
        now, then = margin(q, flip), margin(turned.q, 1 - flip)
    return turned if then > now + WRIST_MARGIN_RAD else None


def _tracking_error(timed: Trajectory, arms, kinematics, checked) -> float:
    """Largest distance between the tool by forward kinematics and the Cartesian path, between knots,
    of the `checked` arms (those holding cloth: a free arm's way between two poses is its own)."""
    probe = timed.sample(max(timed.duration / 50.0, 1e-3))
    worst, start, n_joints = 0.0, 0, sum(kinematics.arms[a].dof for a in arms)
    for i, arm in enumerate(arms):
        dof = kinematics.arms[arm].dof
        for row in probe.positions if arm in checked else ():
            at, _ = kinematics.fk(arm, row[start : start + dof])
            worst = max(worst, float(np.linalg.norm(at - row[n_joints + 3 * i : n_joints + 3 * i + 3])))
        start += dof
    return worst
