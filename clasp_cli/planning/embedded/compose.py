"""Composing a plan: the retrieved example adapted to the intent, on the garment's geometry.

Folds are computed, not copied: the fold line follows from the direction and where the edge must land,
the contact points are the moving side's far edge, and the targets are their mirror images across the fold
line (so the edge lands where the task's fold criterion expects it). After each fold the cloth state is
folded too, so the next fold grasps the new edge (after a left-to-right half fold, the crease lies where
"top middle" and "bottom middle" were). The retrieved example supplies what the instruction leaves open:
the default direction (the towel's example folds left to right, the T-shirt's bottom to top).

Flattening, hanging and placing reuse the example's steps with its contact points carried over to the
garment at hand: by name when it has the same keypoint, else the keypoint at the same place in the
garment's unit box (the T-shirt example's "left shoulder" is the towel's "top left").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.dsl.models import AcrossArg, BetweenArg, KeypointArg, Plan, Step
from clasp_cli.garments.ontology import DESCRIPTORS
from clasp_cli.planning.embedded.folding import ClothState, FoldLine, Vertex, contact_points
from clasp_cli.planning.embedded.layout import Layout, appendages, normalised_position
from clasp_cli.planning.embedded.point_naming import Named, location, name_location
from clasp_cli.planning.reading.intent import FoldSpec, Motion, Target


class CompositionError(Exception):
    def __init__(self, message: str, hint: str | None = None):
        super().__init__(message)
        self.message, self.hint = message, hint


@dataclass(frozen=True)
class FoldOp:
    motion: Motion
    target: Target
    single: bool  # one arm (corner / diagonal folds)


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-12 else v


# A sequence of folds halves the width first (left onto right), then the length (bottom onto top), and
# alternates: the convention of the task files (fold-towel-twice, fold-tshirt-twice, fold-tshirt-thirds).
SEQUENCE_START: Motion = (1, 0)
SEQUENCE_NEXT: Motion = (0, -1)


def perpendicular(motion: Motion) -> Motion:
    """The next fold of an alternation: across the previous one."""
    return SEQUENCE_NEXT if motion[1] == 0 else SEQUENCE_START


def example_motion(example: Plan) -> tuple[Motion, bool] | None:
    """The direction of an example's first fold (grasp -> moveto), snapped to the 8 garment directions."""
    layout = Layout.nominal(example.garment)
    steps = example.steps
    for first, second in zip(steps, steps[1:], strict=False):
        if first.primitive != "grasp" or second.primitive != "moveto":
            continue
        points = [a for a in first.args if isinstance(a, KeypointArg | BetweenArg)]
        targets = [a for a in second.args if isinstance(a, KeypointArg | BetweenArg)]
        if not points or len(points) != len(targets):
            continue
        shift = np.mean([location(t, layout) for t in targets], axis=0) - np.mean(
            [location(p, layout) for p in points], axis=0
        )
        d = _unit(shift)
        motion = (int(np.sign(d[0])) if abs(d[0]) > 0.4 else 0, int(np.sign(d[1])) if abs(d[1]) > 0.4 else 0)
        if motion != (0, 0):
            return motion, len(points) == 1
    return None


def fold_ops(spec: FoldSpec, default: Motion, previous: Motion | None, layout: Layout) -> list[FoldOp]:
    """The folds one fold clause asks for, with the directions it leaves open filled in.

    `default` is the retrieved example's direction (for a single fold); sequences ("twice", "in thirds")
    without a direction start with SEQUENCE_START instead.
    """
    motion = spec.motion
    if motion is None and spec.axis is not None:
        motion = _axis_motion(spec.axis, default, layout)
    if motion is None:
        if spec.again and previous:
            motion = perpendicular(previous)
        elif spec.times > 1 or spec.pattern is not None:
            motion = SEQUENCE_START
        else:
            motion = default
    opposite = (-motion[0], -motion[1])
    if spec.pattern == "thirds":
        # A letter fold: the first third over (its edge to two thirds), then the opposite side onto it.
        return [FoldOp(motion, Target("absolute", 2 / 3), False), FoldOp(opposite, Target(), False)]
    if spec.pattern == "gate":
        # Both sides to the middle: each edge lands on the centre line.
        return [
            FoldOp(motion, Target("absolute", 0.5), False),
            FoldOp(opposite, Target("absolute", 0.5), False),
        ]
    diagonal = motion[0] != 0 and motion[1] != 0
    if spec.times <= 1:
        return [FoldOp(motion, spec.target, diagonal)]
    # "In quarters" halves the same way twice (a strip); "twice" alternates unless a direction is given.
    same = not spec.counted or spec.motion is not None
    ops, current = [], motion
    for _ in range(spec.times):
        ops.append(FoldOp(current, Target(), current[0] != 0 and current[1] != 0))
        if not same:
            current = perpendicular(current)
    return ops


def _axis_motion(axis: str, default: Motion, layout: Layout) -> Motion:
    """ "Lengthwise": the fold line runs along the garment's long side, so the motion crosses it."""
    xs = [float(np.dot(p, layout.x_axis())) for p in layout.points.values()]
    ys = [float(np.dot(p, layout.y_axis())) for p in layout.points.values()]
    width, height = max(xs) - min(xs), max(ys) - min(ys)
    if abs(width - height) < 0.05 * max(width, height):
        return default  # square: either way is lengthwise
    tall = height > width
    across_x = tall if axis == "length" else not tall
    return (1, 0) if across_x else (0, 1)


class Composer:
    """Builds steps over a layout while tracking the folded cloth state."""

    def __init__(self, layout: Layout):
        self.layout = layout
        sticking_out = set(appendages(layout.garment))
        outline = [Vertex(layout.points[n], n in sticking_out) for n in layout.outline()]
        self.flat = ClothState([outline])
        self.state = ClothState([list(outline)])
        self.notes: list[str] = []
        self.tolerance = 0.02 * layout.size()
        self.fold_lines: list[tuple[FoldLine, list[np.ndarray]]] = []  # each fold made, with its contacts

    # --- folds -----------------------------------------------------------------------------------------
    def _direction(self, motion: Motion) -> np.ndarray:
        u = self.layout.direction(motion)
        if motion[0] != 0 and motion[1] != 0:
            # Diagonal: the fold runs along the diagonal through the two corners that lie furthest out at
            # right angles to the motion, and the corner furthest against the motion crosses it. (Laying
            # that corner onto the opposite one folds along another line unless the garment is square: a
            # 0.75-aspect towel folded corner to corner scored 6.2-8.9% against its diagonal, issue 12.)
            verts = [v.point for v in self.state.vertices() if not v.appendage] or [
                v.point for v in self.state.vertices()
            ]
            side = np.array([-u[1], u[0]])
            values = [float(np.dot(p, side)) for p in verts]
            a, b = verts[int(np.argmin(values))], verts[int(np.argmax(values))]
            along = _unit(b - a)
            normal = np.array([-along[1], along[0]])
            return normal if float(np.dot(normal, u)) >= 0 else -normal
        return u

    def _nameable(self, vertex: Vertex) -> bool:
        return name_location(vertex.point, self.layout, allow_approximate=False) is not None

    def _name(self, point: np.ndarray, along: np.ndarray, what: str) -> Named:
        beyond = not self.flat.covers(point, self.tolerance)
        found = name_location(point, self.layout, along, beyond=beyond)
        if found is None:
            raise CompositionError(
                f"no visible keypoint marks the {what}",
                "visible keypoints: " + ", ".join(self.layout.usable),
            )
        if found.approximate:
            self.notes.append(
                f"the {what} is approximated by {found.label!r} "
                f"({found.error * self.layout.metres_per_unit * 100:.1f} cm away)"
            )
        return found

    def fold(self, op: FoldOp) -> list[Step]:
        d = self._direction(op.motion)
        low, high = self.state.extent(d)
        flat_low, flat_high = self.flat.extent(d)
        land = self._landing(op.target, low, high, flat_low, flat_high)
        if land <= low + self.tolerance:
            if op.target.kind == "margin":
                size_cm = (high - low) * self.layout.metres_per_unit * 100
                raise CompositionError(
                    f"a {op.target.value * 100:g} cm margin leaves nothing to fold: "
                    f"the garment is about {size_cm:.0f} cm across",
                    "with --keypoints the size comes from the detection (see --camera-width)",
                )
            raise CompositionError("the fold would move nothing: its edge already lies there")
        if land > high + self.tolerance:
            raise CompositionError(
                "the fold would carry the edge past the far edge of the garment",
                "ask for at most a half fold, or a smaller margin",
            )
        line = FoldLine(d, (low + land) / 2.0)
        contacts = contact_points(self.state, line, op.single, self._nameable)
        if not contacts:
            raise CompositionError(
                "no visible keypoint lies on the edge that this fold must move",
                "visible keypoints: " + ", ".join(self.layout.usable),
            )
        diagonal = op.motion[0] != 0 and op.motion[1] != 0
        if len(contacts) == 2 and not diagonal:
            contacts = self._clamped(contacts, line)
        return self._fold_steps(line, contacts, mirror=diagonal)

    def _clamped(self, contacts: list[Vertex], line: FoldLine) -> list[Vertex]:
        """Contacts slid inward along the moving edge until their mirror image lies on the garment.

        A partial fold of a garment that narrows past the fold line (a skirt's wide hem folded up a third
        toward its narrow waist) would lay the corners beside the garment, where no keypoint can name
        them. Holding the edge a little in from each corner lays them on the outline instead: the same
        fold line, the flap's corners tucked in (a note says how far).
        """
        out, moved_cm = [], []
        for own, other in (contacts, contacts[::-1]):
            landing = line.reflect(own.point)
            if self.flat.covers(landing, self.tolerance) or name_location(landing, self.layout, beyond=True):
                out.append(own)  # on the garment, or close enough to a keypoint to be named by it
                continue
            step = 0.0
            for step in np.linspace(0.0, 0.45, 46)[1:]:
                point = own.point + step * (other.point - own.point)
                if self.flat.covers(line.reflect(point), self.tolerance):
                    break
            else:
                out.append(own)  # nothing inside reaches the outline: named (or refused) as before
                continue
            moved_cm.append(
                float(np.linalg.norm(step * (other.point - own.point))) * self.layout.metres_per_unit * 100
            )
            out.append(Vertex(point))
        if moved_cm:
            self.notes.append(
                "the fold would lay the edge's ends beside the narrower garment: held "
                + " and ".join(f"{m:.1f} cm" for m in moved_cm)
                + " in from them, so they land on the outline"
            )
        return out

    def _landing(self, target: Target, low: float, high: float, flat_low: float, flat_high: float) -> float:
        per_metre = 1.0 / self.layout.metres_per_unit
        if target.kind == "relative":
            return low + target.value * (high - low)
        if target.kind == "absolute":
            return flat_low + target.value * (flat_high - flat_low)
        if target.kind == "margin":
            return high - target.value * per_metre
        return low + 2.0 * target.value * per_metre  # depth: the fold line lies `value` in

    def _fold_steps(self, line: FoldLine, contacts: list[Vertex], mirror: bool = False) -> list[Step]:
        """`mirror`: name each landing as the contact across the fold line where two keypoints mark that
        line (diagonal folds: their landing is a corner only on a square garment)."""
        grasp = [self._name(v.point, line.direction, "contact point") for v in contacts]
        targets = [self._target(g, v.point, line, mirror) for g, v in zip(grasp, contacts, strict=True)]
        self.state = self.state.fold(line)
        self.fold_lines.append((line, [v.point for v in contacts]))
        return [
            Step(primitive="grasp", args=[g.arg for g in grasp]),
            Step(primitive="moveto", args=[t.arg for t in targets]),
            Step(primitive="release", args=[]),
        ]

    def _target(self, contact: Named, point: np.ndarray, line: FoldLine, mirror: bool) -> Named:
        """Where a contact point lands: a keypoint or between(...) when one marks it, otherwise (or first,
        with `mirror`), for a keypoint folded over a line through two keypoints, across(contact, a, b)."""
        landing = line.reflect(point)
        beyond = not self.flat.covers(landing, self.tolerance)
        named = name_location(landing, self.layout, line.direction, allow_approximate=False, beyond=beyond)
        if named is not None and not mirror:
            return named
        on_line = [n for n in self.layout.usable if abs(line.signed(self.layout.points[n])) <= self.tolerance]
        if isinstance(contact.arg, KeypointArg) and len(on_line) >= 2:
            a, b = max(
                ((a, b) for i, a in enumerate(on_line) for b in on_line[i + 1 :]),
                key=lambda ab: float(np.linalg.norm(self.layout.points[ab[0]] - self.layout.points[ab[1]])),
            )
            return Named(AcrossArg(point=contact.arg.name, start=a, end=b), 0.0, False)
        return named if named is not None else self._name(landing, line.direction, "fold target")

    def corner(self, source: str, target: str) -> list[Step]:
        """One keypoint laid onto another, with one arm."""
        p, q = self.layout.points[source], self.layout.points[target]
        d = _unit(q - p)
        line = FoldLine(d, float(np.dot((p + q) / 2.0, d)))
        for name, what in ((source, "corner"), (target, "corner's target")):
            if name not in self.layout.usable:
                self.notes.append(f"{name!r} is not visible; the {what} is named by its position instead")
        return self._fold_steps(line, [Vertex(p)])

    def sleeves(self, sides: tuple[str, ...]) -> list[Step]:
        """Each sleeve folded over the body along the line through its armpit, one arm each."""
        if self.layout.garment != "tshirt":
            raise CompositionError(f"a {self.layout.garment} has no sleeves")
        steps: list[Step] = []
        for side in sides:
            inward = self.layout.x_axis() * (1.0 if side == "left" else -1.0)
            armpit = self.layout.points[f"{side} armpit"]
            line = FoldLine(inward, float(np.dot(armpit, inward)))
            contacts = contact_points(self.state, line, True, self._nameable)
            if not contacts:
                raise CompositionError(f"the {side} sleeve is not visible")
            steps += self._fold_steps(line, contacts)
        return steps

    # --- flatten / hang / place: the example's steps, carried over ---------------------------------------
    def transfer(self, example: Plan) -> list[Step]:
        mapping: dict[str, str] = {}
        steps: list[Step] = []
        for step in example.steps:
            points = [a for a in step.args if isinstance(a, KeypointArg | BetweenArg)]
            carried: list[str] = []
            for arg in points:
                carried.append(self._carry(arg, example.garment, mapping, carried))
            found: list[Named] = []
            for index, name in enumerate(carried):
                # The step's other points are taken: a substitute must not collide with them.
                taken = [g.label for g in found] + carried[index + 1 :]
                found.append(self._on_cloth(name, taken))
            named = iter(found)
            args = [
                next(named).arg if isinstance(a, KeypointArg | BetweenArg) else a.model_copy()
                for a in step.args
            ]
            steps.append(Step(primitive=step.primitive, args=args))
        return steps

    def _carry(self, arg, garment: str, mapping: dict[str, str], used: list[str]) -> str:
        """The keypoint of this garment that plays the example's contact point's part."""
        label = arg.name if isinstance(arg, KeypointArg) else arg.label
        if label in mapping:
            return mapping[label]
        names = DESCRIPTORS[self.layout.garment]
        if isinstance(arg, KeypointArg) and arg.name in names:
            mapping[label] = arg.name
            return arg.name
        example_layout = Layout.nominal(garment)
        where = example_layout.normalised(location(arg, example_layout))
        ranked = sorted(
            (n for n in names if n not in used),
            key=lambda n: float(np.linalg.norm(normalised_position(self.layout.garment, n) - where)),
        )
        mapping[label] = ranked[0]
        return ranked[0]

    def _on_cloth(self, name: str, used: list[str]) -> Named:
        """Name a contact point that is on the cloth now and visible, substituting a neighbour if needed."""
        point = self.layout.points[name]
        if not self.state.covers(point, self.tolerance):
            # Folded away: hold the cloth at its nearest corner instead.
            verts = [v.point for v in self.state.vertices() if self._nameable(v)]
            if verts:
                point = min(verts, key=lambda p: float(np.linalg.norm(p - point)))
        found = name_location(point, self.layout, allow_approximate=False)
        if found is not None and found.label not in used:
            if found.label != name:
                self.notes.append(f"{name!r} is folded away or hidden; using {found.label!r}")
            return found
        substitute = self._neighbour(name, used)
        if substitute is None:
            raise CompositionError(
                f"{name!r} is not visible and neither is a neighbouring keypoint",
                "visible keypoints: " + ", ".join(self.layout.usable),
            )
        self.notes.append(f"{name!r} is not visible; using its neighbour on the outline {substitute!r}")
        error = float(np.linalg.norm(self.layout.points[substitute] - point))
        return Named(KeypointArg(name=substitute), error, True)

    def _neighbour(self, name: str, used: list[str]) -> str | None:
        """The nearest visible, unused keypoint next to `name` along the outline (either way round)."""
        outline = self.layout.outline()
        if name not in outline:
            return None
        i, n = outline.index(name), len(outline)
        options = []
        for step in (1, -1):
            for k in range(1, n):
                other = outline[(i + step * k) % n]
                if other in self.layout.usable and other not in used:
                    options.append((k, other))
                    break
        if not options:
            return None
        point = self.layout.points[name]
        partners = [self.layout.points[u] for u in used if u in self.layout.points]

        def key(option: tuple[int, str]) -> tuple:
            k, other = option
            distance = float(np.linalg.norm(self.layout.points[other] - point))
            # Ties (a corner between two edges): the one nearer the other held point, along the same edge.
            near = min((float(np.linalg.norm(self.layout.points[other] - p)) for p in partners), default=0.0)
            return (k, round(distance / self.layout.size(), 3), near)

        return min(options, key=key)[1]
