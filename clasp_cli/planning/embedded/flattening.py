"""One flattening cycle from the current observation: grasp an edge's two ends, stretch(), lay().

Used by the embedded planner whenever it is asked for the rest of a flattening task (closed loop). The
edge is chosen from what is visible now and believed: of the garment's lay-out edges (the card's
lay_edges) whose two ends are both visible, those whose ends the detector believes most (`belief`: their
scores, and whether they lie as far apart as that edge of the flat garment would), and of those the best
one for the garment (T-shirt shoulders, waists), or for a towel the one whose ends lie farthest apart
(the least bunched, so the grasp holds a real edge), avoiding the edge of a previous cycle that made no
progress; once a lay-out has gained, its edge again (laying out the same edge repeats what worked).
Where no edge has both ends visible, the two visible keypoints farthest apart (a plan may only grasp
visible keypoints); where no two lie far enough apart (a tight pile), the two ends of the garment's
silhouette (grasp_extremes(), from the camera's mask).

When the loop asks for a correction (lay-outs stopped gaining), the cycle instead corrects one leftover
fold: `unfold` the visible keypoint farthest from where the flat garment, fitted to the other visible
keypoints, would have it (a sleeve or leg folded over the body), if one lies far off and the fit is
good; otherwise there is no correction to make.
"""

from __future__ import annotations

import itertools

import numpy as np

from clasp_cli.dsl.models import KeypointArg, Step
from clasp_cli.observation import Observation
from clasp_cli.planning.embedded.layout import lay_edges, lay_edges_ranked, outline_order

MIN_GAP = 0.05  # m: two points closer than this are not an edge to hold apart
BELIEF_TIE = 1e-6  # edges believed alike: chosen among by rank, gain or spread as before
# A detected edge whose ends lie apart by less than half or more than 1.2 times its flat length is misnamed
# far more often than not: of the detector's edges on the looks before 139 later flattening cycles
# (MuJoCo, seed 1, audited) 5% and 10% were a real edge of the garment there, against 50-71% between.
EDGE_LENGTH = (0.5, 1.2)
UNFOLD_OVER = 0.08  # m: a keypoint this far from its fitted flat position is a leftover fold
UNFOLD_FIT = 0.03  # m: largest RMS residual of the fit to the other keypoints that is trusted


def _gap(observation: Observation, a: str, b: str) -> float:
    pa, pb = observation.points[a], observation.points[b]
    return float(np.linalg.norm(np.asarray(pa, float)[:2] - np.asarray(pb, float)[:2]))


def belief(
    observation: Observation, edge: tuple[str, str], flat: dict[str, np.ndarray] | None = None
) -> float:
    """How much an edge's two ends are believed: the lower of their scores (a detector's calibrated
    probability of lying within 8 px of the truth), and none at all where the two detected ends lie
    implausibly near or far for that edge (outside EDGE_LENGTH of its length in `flat`, the estimated
    flat layout): a misnamed pair. 1 for keypoints without a score (ground truth is never misnamed)."""
    kps = observation.keypoints.keypoints
    scores = [kps[n].score for n in edge]
    if all(score is None for score in scores):
        return 1.0
    if flat is not None and all(n in flat for n in edge):
        length = float(np.linalg.norm(np.asarray(flat[edge[0]], float) - np.asarray(flat[edge[1]], float)))
        if length > 0 and not EDGE_LENGTH[0] <= _gap(observation, *edge) / length < EDGE_LENGTH[1]:
            return 0.0
    return min(1.0 if score is None else float(score) for score in scores)


def choose_edge(
    garment: str,
    observation: Observation,
    avoid: tuple[tuple[str, str], ...] = (),
    prefer: tuple[str, str] | None = None,
    flat: dict[str, np.ndarray] | None = None,
) -> tuple[tuple[str, str], str]:
    """The pair to grasp and why it was chosen. Among the visible lay-out edges, the best believed
    (`belief`: every edge alike for ground truth); of those, `prefer` (the edge of the cycle that gained
    most so far) when both its ends are visible, else the best-ranked or the one whose ends lie farthest
    apart."""
    visible = set(observation.visible()) & set(observation.points)
    edges = [e for e in lay_edges(garment) if set(e) <= visible and _gap(observation, *e) >= MIN_GAP]
    fresh = [e for e in edges if e not in avoid and tuple(reversed(e)) not in avoid]
    pool = fresh or edges
    note = ""
    if pool:
        # Measured on the detector's looks before 139 later flattening cycles (MuJoCo, seed 1, audited:
        # benchmarks/loop_report.py): the edge chosen by rank alone was a real edge of the garment in 28%,
        # the best-scored one in 40%, the best-scored of those as long as the flat edge in 51%. Where none
        # is believed, grasping the silhouette's ends instead lost (docs/perception.md).
        most = max(belief(observation, e, flat) for e in pool)
        believed = [e for e in pool if belief(observation, e, flat) >= most - BELIEF_TIE]
        if len(believed) < len(pool):
            note = f" (the best believed: {most:.2f})"
        pool = believed
    if prefer is not None:
        for edge in pool:
            if set(edge) == set(prefer):
                return edge, "the edge whose lay-out gained most so far" + note
    if pool and lay_edges_ranked(garment):
        return pool[0], "the best lay-out edge with both ends visible" + note
    if pool:
        edge = max(pool, key=lambda e: _gap(observation, *e))
        return edge, "the visible edge whose ends lie farthest apart" + note
    pairs = [p for p in itertools.combinations(sorted(visible), 2) if _gap(observation, *p) >= MIN_GAP]
    if pairs:
        why = "no edge has both ends visible: the two visible keypoints farthest apart"
        return max(pairs, key=lambda p: _gap(observation, *p)), why
    raise ValueError("fewer than two visible keypoints lie far enough apart to lay the garment out")


def worst_misplaced(
    observation: Observation, flat: dict[str, np.ndarray], skip: tuple[str, ...] = ()
) -> tuple[str, float] | None:
    """The visible keypoint farthest from where the flat layout, fitted to the others, puts it."""
    from clasp_cli.garments.flat_fit import misplacements

    names = [n for n in observation.visible() if n in observation.points and n in flat]
    errors = misplacements(flat, observation.points, names, UNFOLD_FIT)
    # Only outline keypoints (corners, sleeves, legs) are picked: moving an inner one (the centre) drags
    # the whole garment (measured: a skirt went from 0.95 to 0.44 coverage).
    garment = observation.keypoints.garment
    errors = {n: e for n, e in errors.items() if n not in skip and n in outline_order(garment)}
    if not errors:
        return None
    name = max(errors, key=errors.get)
    return name, errors[name]


def correction_cycle(
    observation: Observation, flat: dict[str, np.ndarray] | None, skip: tuple[str, ...] = ()
) -> tuple[list[Step], str]:
    """unfold() the worst-misplaced visible keypoint, or no steps when none lies far off."""
    worst = worst_misplaced(observation, flat, skip) if flat is not None else None
    if worst is None or worst[1] <= UNFOLD_OVER:
        return [], "no visible keypoint lies far from where the flat garment would have it"
    name, error = worst
    why = f'"{name}" lies {error * 100:.0f} cm from where the flat garment would have it'
    return [Step(primitive="unfold", args=[KeypointArg(name=name)])], why


def flatten_cycle(
    garment: str,
    observation: Observation,
    avoid: tuple[tuple[str, str], ...] = (),
    prefer: tuple[str, str] | None = None,
    flat: dict[str, np.ndarray] | None = None,
) -> tuple[list[Step], str]:
    """The next lay-out cycle: grasp an edge, stretch(), lay(); where no two visible keypoints lie far
    enough apart, grasp the silhouette's two ends instead (grasp_extremes: the mask's geometry)."""
    try:
        (a, b), why = choose_edge(garment, observation, avoid, prefer, flat)
        grasp = Step(primitive="grasp", args=[KeypointArg(name=a), KeypointArg(name=b)])
    except ValueError as exc:
        grasp, why = Step(primitive="grasp_extremes", args=[]), f"{exc}: the silhouette's two ends"
    steps = [
        grasp,
        Step(primitive="stretch", args=[]),
        Step(primitive="lay", args=[]),
    ]
    return steps, why
