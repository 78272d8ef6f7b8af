"""The garment's flat shape fitted to its silhouette: the depth mask against the category's train outlines.

A detector may misname or misplace keypoints, but the mask (clasp_cli/observation.py `cloth_mask`) is
the garment's footprint as the camera sees it, and no naming can spoil it. A garment lying flat shows
its pattern's outline; a pile or a fold shows something no outline of its category matches. So each
train outline of the category (clasp_cli/garments/derived.py draws them; the test instances stay
unseen) is laid on the mask: turned in 24 steps from the mask's principal axis, stretched per garment
axis so that its spread matches the mask's, the best few refined by a climb that also turns the card's
limbs (a T-shirt's sleeves) about their bases, and scored by the intersection over union of the two.
The best fit's IoU says how much the footprint looks like a flat garment of the category, and its
stretch how large that garment is.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

MIN_PIXELS = 50  # fewer mask pixels than this is no silhouette to fit
RASTER_SHIFT = 2  # cv2.fillPoly's fixed-point bits: quarter-pixel vertices


@dataclass(frozen=True)
class SilhouetteFit:
    iou: float  # of the fitted outline and the mask
    scale: tuple[float, float]  # the fitted outline's stretch along the garment's x and y, of its template's
    area_m2: float  # the fitted outline's area (m^2)
    template: int  # which train outline fitted best (its index among the category's train variants)
    angle: float  # the garment's x axis in the image (rad, from the image's u axis toward v)
    limb_turns: tuple[float, ...] = ()  # each card limb's turn about its pivot (rad), in the card's order
    centre: tuple[float, float] = (0.0, 0.0)  # the mask's centroid (u, v), where the outline's lies


@dataclass(frozen=True)
class _Template:
    polygon: np.ndarray  # (M, 2) metres, centroid at the origin, x right, y down (the image's sense)
    spread: np.ndarray  # (2,) standard deviation of the outline's area along x and y (m)
    area: float  # m^2
    body: np.ndarray  # the polygon without its limbs (each cut off along its base)
    limbs: tuple[tuple[np.ndarray, np.ndarray], ...]  # (limb polygon from base to base, pivot)
    keypoints: dict[str, np.ndarray]  # descriptor -> (x, y), the polygon's frame
    on_limb: dict[str, int]  # descriptor -> the limb it lies on (its vertex moves with it)

    def posed(self, turns: np.ndarray) -> list[np.ndarray]:
        """The outline with each limb turned about its pivot by `turns` (rad), as polygons to fill."""
        if not self.limbs or not np.any(turns):
            return [self.polygon]
        out = [self.body]
        for (limb, pivot), turn in zip(self.limbs, turns, strict=True):
            out.append((limb - pivot) @ _turn(float(turn)).T + pivot)
        return out


def _cut_limbs(polygon: np.ndarray, keypoints: dict, category: str):
    """The card's limbs (GarmentCard.limbs) cut from `polygon`: the body, and each limb with its pivot."""
    from clasp_cli.garments.ontology import card

    def vertex(name: str) -> int:
        return int(np.argmin(np.linalg.norm(polygon - np.asarray(keypoints[name]), axis=1)))

    keep = np.ones(len(polygon), dtype=bool)
    limbs = []
    for start, end in card(category).limbs:
        a, b = vertex(start), vertex(end)
        run = [(a + k) % len(polygon) for k in range(1, (b - a) % len(polygon))]
        keep[run] = False
        limbs.append((polygon[[a, *run, b]], 0.5 * (polygon[a] + polygon[b])))
    return polygon[keep], tuple(limbs)


def _moments(polygon: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Area, centroid and per-axis variance of a simple polygon's interior (Green's theorem)."""
    x, y = polygon[:, 0], polygon[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2.0
    centroid = np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6.0 * area)
    second = np.array(
        [((x * x + x * xn + xn * xn) * cross).sum(), ((y * y + y * yn + yn * yn) * cross).sum()]
    )
    variance = second / (12.0 * area) - centroid**2
    return abs(float(area)), centroid, variance


@cache
def templates(category: str) -> tuple[_Template, ...]:
    """The category's train outlines as fitting templates (cached: drawn, not meshed, in milliseconds)."""
    from clasp_cli.garments.derived import _train_outlines

    out = []
    flip = np.array([1.0, -1.0])  # the pattern's y is up
    for outline in _train_outlines(category):
        polygon = np.asarray(outline.polygon, dtype=float) * flip
        area, centroid, variance = _moments(polygon)
        polygon = polygon - centroid
        keypoints = {n: np.asarray(p, float) * flip - centroid for n, p in outline.keypoints.items()}
        body, limbs = _cut_limbs(polygon, keypoints, category)
        on_limb = {
            n: i
            for n, p in keypoints.items()
            for i, (limb, _) in enumerate(limbs)
            if np.min(np.linalg.norm(limb[1:-1] - p, axis=1), initial=np.inf) < 1e-9
        }
        spread = np.sqrt(np.maximum(variance, 1e-12))
        out.append(_Template(polygon, spread, area, body, limbs, keypoints, on_limb))
    return tuple(out)


@cache
def size_range(category: str) -> tuple[np.ndarray, np.ndarray]:
    """The train outlines' spread along the garment's x and y over their mean, lowest and highest,
    widened by SIZE_MARGIN: how far an instance of the category may plausibly be from the typical one
    (a fit outside it has stretched an outline over a pile or a fold)."""
    spreads = np.array([t.spread for t in templates(category)])
    relative = spreads / spreads.mean(axis=0)
    return relative.min(axis=0) / (1 + SIZE_MARGIN), relative.max(axis=0) * (1 + SIZE_MARGIN)


def relative_size(fit: SilhouetteFit, category: str) -> np.ndarray:
    """The fitted outline's spread along the garment's x and y over the category's typical one: the
    garment's size per axis, in the terms of `size_range`."""
    bank = templates(category)
    return np.array(fit.scale) * bank[fit.template].spread / np.mean([t.spread for t in bank], axis=0)


def plausible_size(fit: SilhouetteFit, category: str) -> bool:
    """Whether the fit stretched its outline within the category's sizes (`size_range`): a garment folded
    in half or by a third fits its category's outline closely, but only stretched out of any instance's
    proportions (measured on synthetic folds: tests/test_silhouette.py)."""
    low, high = size_range(category)
    size = relative_size(fit, category)
    return bool(np.all(size >= low) and np.all(size <= high))


SIZE_MARGIN = 0.2  # replayed: 0.1 read 14 of 97 looks at a flat garment as not flat, 0.2 nine


def fit_silhouette(mask: np.ndarray, metres_per_px: float, category: str) -> SilhouetteFit | None:
    """The category's train outline that best covers `mask` (see the module's docstring), or None when
    the mask has too few pixels to say anything."""
    rows, cols = np.nonzero(mask)
    if len(rows) < MIN_PIXELS:
        return None
    pixels = np.column_stack([cols, rows]).astype(float)  # (u, v): x right, y down, as the templates
    centre = pixels.mean(axis=0)
    offsets = pixels - centre
    covariance = offsets.T @ offsets / len(offsets)
    _, axes = np.linalg.eigh(covariance)
    major = float(np.arctan2(axes[1, 1], axes[0, 1]))
    bank = templates(category)
    coarse = _Canvas(rows // COARSE, cols // COARSE, centre / COARSE)

    scored: dict[tuple[float, int], float] = {}  # the scouts' turns are scored again with every template

    def coarse_iou(angle: float, index: int) -> float:
        if (angle, index) not in scored:
            stretch = _stretch(angle, index)
            scored[angle, index] = coarse.iou([bank[index].polygon], stretch, angle, metres_per_px * COARSE)
        return scored[angle, index]

    def _stretch(angle: float, index: int) -> np.ndarray:
        turn = _turn(angle)  # the mask's spread along the garment's axes, from its covariance (m)
        spread = np.sqrt(np.maximum(np.einsum("ij,ik,kj->j", turn, covariance, turn), 0.0)) * metres_per_px
        return spread / bank[index].spread

    # The turn: the principal axis alone is not enough (a T-shirt's spread is nearly the same along its
    # two axes, so its principal axis can lie anywhere), so a few of the templates try a full circle of
    # turns from it, all at a quarter of the mask's pixels, and the best few turns go on.
    scouts = range(0, len(bank), max(1, len(bank) // SCOUTS))
    turns = major + np.arange(TURNS) * (2 * np.pi / TURNS)
    by_turn = sorted(turns.tolist(), key=lambda a: -max(coarse_iou(a, i) for i in scouts))[:KEPT_TURNS]
    # Every template at those turns, then the best few refined and scored again at full size.
    order = sorted(((a, i) for a in by_turn for i in range(len(bank))), key=lambda c: -coarse_iou(*c))
    ranked = [(a, i, _stretch(a, i)) for a, i in order]
    fine = _Canvas(rows, cols, centre)
    best: SilhouetteFit | None = None
    for angle, index, stretch in ranked[:REFINED]:
        template = bank[index]
        angle, stretch, turns = _refine(coarse, template, angle, stretch, metres_per_px * COARSE)
        iou = fine.iou(template.posed(turns), stretch, angle, metres_per_px)
        if best is None or iou > best.iou:
            best = SilhouetteFit(
                iou=round(iou, 4),
                scale=(float(stretch[0]), float(stretch[1])),
                area_m2=float(template.area * stretch[0] * stretch[1]),
                template=index,
                angle=float(angle),
                limb_turns=tuple(float(t) for t in turns),
                centre=(float(centre[0]), float(centre[1])),
            )
    return best


def fitted_keypoints(fit: SilhouetteFit, category: str, metres_per_px: float) -> dict[str, np.ndarray]:
    """Where the fitted outline puts each of the category's keypoints in the image (u, v pixels): the
    best template's keypoints, turned with their limbs, stretched, turned and laid as the fit was."""
    template = templates(category)[fit.template]
    out = {}
    for name, point in template.keypoints.items():
        if name in template.on_limb:
            limb = template.on_limb[name]
            pivot = template.limbs[limb][1]
            point = (point - pivot) @ _turn(fit.limb_turns[limb]).T + pivot
        scaled = point / metres_per_px * np.asarray(fit.scale)
        out[name] = scaled @ _turn(fit.angle).T + np.asarray(fit.centre)
    return out


COARSE = 2  # the first pass's pixel size, in mask pixels
TURNS = 24  # turns tried, a full circle from the principal axis
SCOUTS = 8  # templates that choose the turns
KEPT_TURNS = 3
REFINED = 4  # candidates refined and scored again at full size
# The spread-matched stretch is not the best-covering one where the instance's shape differs from the
# template's (a longer sleeve moves the spread), nor does a rigid outline cover a flat garment whose
# sleeve or leg lies at another angle than its pattern's: each refined candidate climbs the IoU over the
# stretch, the turn and each limb's turn, one coordinate at a time, halving the steps when none gains.
REFINE_STEPS = (0.04, 0.04, 0.04)  # log-stretch along x, along y, turn (rad)
LIMB_STEP = 0.1  # rad: a limb's first step in the climb
LIMB_SWING = 1.5  # rad: the most a limb turns from its pattern's angle (a sleeve laid along the body)
# A limb turned across the body changes no pixel until it comes out on the other side: the climb would
# stop on that plateau, so each limb first tries these turns, the others held as drawn.
LIMB_GRID = 13
REFINE_HALVINGS = 2
REFINE_ROUNDS = 8  # coordinate passes in a climb


def _refine(canvas, template, angle, stretch, metres_per_px):
    """Hill-climb (angle, stretch, limb turns) on `canvas` from the given start: the rigid outline
    first, then each limb over LIMB_GRID turns, then everything together."""
    limbs = len(template.limbs)
    params = np.array([np.log(stretch[0]), np.log(stretch[1]), angle, *np.zeros(limbs)])

    known: dict[bytes, float] = {}  # the climb steps back onto points it has scored: score each once

    def score(p):
        key = p.tobytes()
        if key not in known:
            known[key] = canvas.iou(template.posed(p[3:]), np.exp(p[:2]), float(p[2]), metres_per_px)
        return known[key]

    rigid = np.array([*REFINE_STEPS, *[0.0] * limbs])
    params, current = _climb(score, params, score(params), rigid, halvings=0)
    for axis in range(3, 3 + limbs):
        for turn in np.linspace(-LIMB_SWING, LIMB_SWING, LIMB_GRID):
            trial = params.copy()
            trial[axis] = turn
            value = score(trial)
            if value > current:
                params, current = trial, value
    steps = np.array([*REFINE_STEPS, *[LIMB_STEP] * limbs])
    params, current = _climb(score, params, current, steps, halvings=REFINE_HALVINGS if limbs else 0)
    return float(params[2]), np.exp(params[:2]), params[3:]


def _climb(score, params, current, steps, halvings):
    """Coordinate ascent of `score` from `params` (scoring `current`): a step along each axis at a time,
    `steps` halved up to `halvings` times when none gains; limb turns stay within LIMB_SWING."""
    for _ in range(REFINE_ROUNDS):
        improved = False
        for axis, step in enumerate(steps):
            if step == 0:
                continue
            for sign in (1.0, -1.0):
                trial = params.copy()
                trial[axis] += sign * step
                if axis >= 3 and abs(trial[axis]) > LIMB_SWING:
                    continue
                value = score(trial)
                if value > current:
                    params, current, improved = trial, value, True
                    break
        if not improved:
            if halvings == 0:
                break
            steps, halvings = steps / 2, halvings - 1
    return params, current


def _turn(angle: float) -> np.ndarray:
    """Columns: the garment's x and y axes in the image, for a garment turned by `angle`."""
    return np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])


class _Canvas:
    """The mask on a canvas with room around it, for rasterising outlines laid on it."""

    def __init__(self, rows: np.ndarray, cols: np.ndarray, centre: np.ndarray):
        top, left = int(rows.min()), int(cols.min())
        height, width = int(rows.max()) - top + 1, int(cols.max()) - left + 1
        pad = int(0.5 * max(height, width)) + 2  # an outline may stick out past the mask's bounds
        self.shape = (height + 2 * pad, width + 2 * pad)
        self.observed = np.zeros(self.shape, dtype=np.uint8)
        self.observed[rows - top + pad, cols - left + pad] = 1
        self.count = int(np.count_nonzero(self.observed))
        self.origin = centre - np.array([left - pad, top - pad])  # the mask's centroid on the canvas

    def iou(
        self, polygons: list[np.ndarray], stretch: np.ndarray, angle: float, metres_per_px: float
    ) -> float:
        """IoU of the mask and the union of `polygons` (template metres) laid on it."""
        import cv2

        fitted = np.zeros(self.shape, dtype=np.uint8)
        for polygon in polygons:  # one at a time: fillPoly's rule for overlapping polygons is parity
            outline = (polygon / metres_per_px * stretch) @ _turn(angle).T + self.origin
            vertices = np.round(outline * (1 << RASTER_SHIFT)).astype(np.int32)
            cv2.fillPoly(fitted, [vertices], 1, lineType=cv2.LINE_8, shift=RASTER_SHIFT)
        overlap = cv2.countNonZero(cv2.bitwise_and(fitted, self.observed))
        union = self.count + cv2.countNonZero(fitted) - overlap
        return overlap / union if union else 0.0
