"""Initial cloth states by name: flat, rotated and crumpled, all reproducible from a numpy Generator.

flat: the canonical pose (centred, opening toward the image top) resting on the table, shifted by up to
    `FLAT_SHIFT` along each table axis and turned by up to `FLAT_YAW` about its centre, both drawn from
    the seed: laid by hand, as a person lays a garment out for the robot. Without it a flat task's 120
    bench trials were the same 10-40 episodes over and over (one per garment instance), and their
    intervals counted repeats as evidence.
rotated: flat, turned by a random yaw and shifted by a random translation that keeps the whole garment
    inside the camera's view.
crumpled: a rotated garment picked up by a random node, lifted, dragged and dropped, then picked and
    dropped again (1 or 2 pick-and-drops in all), and left to settle. The physics does the crumpling;
    this module only draws the actions (`crumple_actions`), which ClothScene plays with its grippers.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from clasp_cli.sim.camera import Camera
from clasp_cli.sim.rigid import BoxPart, Part

STATES: tuple[str, ...] = ("flat", "rotated", "crumpled")
VIEW_MARGIN = 0.03  # metres kept between a placed garment and the edge of the camera's view
# A flat start's spread around the canonical pose. Small enough that every name still means what it does
# on the canonical pose (a towel's corners are named by where they lie: at 15 degrees the top left corner
# is still the top left one); large enough that no two trials start alike.
FLAT_SHIFT = 0.05  # metres, uniform in [-FLAT_SHIFT, FLAT_SHIFT] along x and along y
FLAT_YAW = math.radians(15.0)  # radians, uniform in [-FLAT_YAW, FLAT_YAW]
# A garment never starts on or in the box: its nodes are teleported into place, and a node inside a wall
# stays caught in it (measured: trousers laid 2-3 cm toward the box had their waist in its near wall and
# 16-82% of them ended outside the box; the canonical pose of trousers test instance 14 already reached
# 0.8 cm into it). Draws that come nearer than this are drawn again, at most MAX_PLACEMENT_TRIES times.
KEEP_OUT_MARGIN = 0.02  # metres
MAX_PLACEMENT_TRIES = 200


class InitialStateError(ValueError):
    """The scene leaves no room for the garment's start (a task file's box where the garment lies)."""


def check_state(name: str) -> str:
    if name not in STATES:
        raise ValueError(f"unknown initial state {name!r}; expected one of {', '.join(STATES)}")
    return name


def flat_pose(vertices: np.ndarray, rest_z: float) -> np.ndarray:
    out = np.asarray(vertices, dtype=float).copy()
    out[:, 2] = rest_z
    return out


def random_placement(
    vertices: np.ndarray,
    rng: np.random.Generator,
    camera: Camera,
    rest_z: float,
    keep_out: Sequence[BoxPart] = (),
) -> np.ndarray:
    """The flat garment turned by a uniform random yaw and shifted randomly, staying in view and clear
    of `keep_out` (the box's floor and walls: `keep_out_parts`)."""

    def draw() -> np.ndarray:
        yaw = float(rng.uniform(0.0, 2.0 * math.pi))
        return _placed(vertices, yaw, rng, camera, rest_z, max_shift=None, about_centre=False)

    return _clear_placement(draw, keep_out)


def flat_placement(
    vertices: np.ndarray,
    rng: np.random.Generator,
    camera: Camera,
    rest_z: float,
    keep_out: Sequence[BoxPart] = (),
) -> np.ndarray:
    """The canonical pose turned by at most FLAT_YAW about its centre and shifted by at most FLAT_SHIFT
    along each axis, staying in view (a shift that would leave the view is drawn from what is left) and
    clear of `keep_out`."""

    def draw() -> np.ndarray:
        yaw = float(rng.uniform(-FLAT_YAW, FLAT_YAW))
        return _placed(vertices, yaw, rng, camera, rest_z, max_shift=FLAT_SHIFT, about_centre=True)

    return _clear_placement(draw, keep_out)


def keep_out_parts(parts: Sequence[Part]) -> list[BoxPart]:
    """The rigid parts a garment must not start on or in: those standing on the table (the box's floor
    and walls; the table itself and the hanger's bar high above it are not)."""
    return [
        p for p in parts if isinstance(p, BoxPart) and p.name != "table" and p.centre[2] - p.half[2] < 0.05
    ]


def _clear_placement(draw: Callable[[], np.ndarray], keep_out: Sequence[BoxPart]) -> np.ndarray:
    """The first of `draw()`'s placements that keeps KEEP_OUT_MARGIN from every keep-out part. A scene
    without any takes the first draw, so its generator's later draws (a pile's crumpling) stay those of
    a scene without the check."""
    for _ in range(MAX_PLACEMENT_TRIES):
        placed = draw()
        if not any(_overlaps(placed[:, :2], part) for part in keep_out):
            return placed
    names = ", ".join(sorted({p.name for p in keep_out}))
    raise InitialStateError(
        f"no start in {MAX_PLACEMENT_TRIES} draws kept the garment {KEEP_OUT_MARGIN * 100:.0f} cm clear of"
        f" {names}: move the box further from the garment (scene.box.position)"
    )


def _overlaps(xy: np.ndarray, part: BoxPart) -> bool:
    """Whether any point lies over the part's footprint grown by KEEP_OUT_MARGIN."""
    c, s = math.cos(part.yaw), math.sin(part.yaw)
    local = (xy - np.asarray(part.centre[:2])) @ np.array([[c, -s], [s, c]])  # into the part's axes
    half = np.asarray(part.half[:2]) + KEEP_OUT_MARGIN
    return bool(np.any(np.all(np.abs(local) < half, axis=1)))


def _placed(
    vertices: np.ndarray,
    yaw: float,
    rng: np.random.Generator,
    camera: Camera,
    rest_z: float,
    *,
    max_shift: float | None,
    about_centre: bool,
) -> np.ndarray:
    """(x, y) turned by `yaw` (about the garment's bounding-box centre, or the origin), then shifted by a
    uniform draw per axis among the shifts that keep it VIEW_MARGIN inside the view (and within
    `max_shift` of none, if given); lying at `rest_z`."""
    c, s = math.cos(yaw), math.sin(yaw)
    xy = np.asarray(vertices, dtype=float)[:, :2]
    centre = 0.5 * (xy.min(axis=0) + xy.max(axis=0)) if about_centre else np.zeros(2)
    xy = (xy - centre) @ np.array([[c, s], [-s, c]]) + centre
    view_lo, view_hi = camera.view_footprint()
    lo = view_lo + VIEW_MARGIN - xy.min(axis=0)  # smallest shift keeping the low edge in view
    hi = view_hi - VIEW_MARGIN - xy.max(axis=0)
    if max_shift is not None:
        lo, hi = np.maximum(lo, -max_shift), np.minimum(hi, max_shift)
    shift = np.array([rng.uniform(a, b) if a < b else 0.5 * (a + b) for a, b in zip(lo, hi, strict=True)])
    out = np.empty((len(xy), 3))
    out[:, :2] = xy + shift
    out[:, 2] = rest_z
    return out


@dataclass(frozen=True)
class PickDrop:
    """Pick a node seen from above, carry it to `target` (x, y, z) in `lift_seconds`, hold, release, let
    it fall. `pick` in [0, 1) chooses among the visible nodes (a buried node lifted through the layer
    above it made the self-collision solve explode)."""

    pick: float
    target: tuple[float, float, float]
    lift_seconds: float
    hold_seconds: float
    fall_seconds: float


def crumple_actions(rng: np.random.Generator) -> list[PickDrop]:
    """1 or 2 pick-and-drops: the first lifts high (most of the garment hangs), the second drags low."""
    actions = []
    for i in range(int(rng.integers(1, 3))):
        lift = rng.uniform(0.25, 0.40) if i == 0 else rng.uniform(0.10, 0.20)
        r, a = 0.10 * math.sqrt(rng.uniform()), rng.uniform(0.0, 2.0 * math.pi)  # near the view centre
        actions.append(
            PickDrop(
                pick=float(rng.uniform()),
                target=(r * math.cos(a), r * math.sin(a), float(lift)),
                lift_seconds=float(rng.uniform(0.3, 0.45)),
                hold_seconds=0.05,
                fall_seconds=0.4,
            )
        )
    return actions


def smooth_path(start: np.ndarray, end: np.ndarray, steps: int) -> np.ndarray:
    """(steps, 3) positions from start (excluded) to end (included), with zero speed at both ends."""
    t = np.arange(1, steps + 1, dtype=float) / max(steps, 1)
    w = 0.5 - 0.5 * np.cos(math.pi * t)
    return (
        np.asarray(start, dtype=float)[None, :] * (1.0 - w[:, None])
        + np.asarray(end, dtype=float)[None, :] * w[:, None]
    )
