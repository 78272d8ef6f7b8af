"""Flat sewing-pattern outlines of the four garment categories, with their shape parameters.

An outline is a counter-clockwise polygon in metres, in the canonical pose of the world frame: lying on
the table, the opening (collar, waist) toward +y (the image top), the garment's image-left side at -x.
Every boundary descriptor is a polygon vertex, so the triangulation puts a mesh vertex exactly on it;
interior descriptors (the centres) are listed separately and inserted as mesh vertices.

Shape parameters are drawn from ranges with a numpy Generator; the ranges keep every instance inside
the default camera's 0.9 m view (rotated ones included) and its angles wide enough to triangulate well.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from clasp_cli.garments.ontology import DESCRIPTORS


@dataclass(frozen=True)
class Outline:
    """A garment's flat pattern: polygon, descriptor anchor points and the parameters that made it."""

    category: str
    polygon: np.ndarray  # (M, 2) counter-clockwise, no repeated closing vertex
    keypoints: dict[str, tuple[float, float]]  # descriptor -> (x, y); boundary ones are polygon vertices
    interior: tuple[str, ...]  # descriptors inside the polygon (inserted as extra mesh vertices)
    params: dict[str, float] = field(default_factory=dict)


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _arc(x0: float, x1: float, y_end: float, sag: float, n: int) -> list[tuple[float, float]]:
    """Points strictly between x0 and x1 of a parabola through (x0, y_end), (x1, y_end) sagging by `sag`
    at the middle (sag > 0 bends toward -y)."""
    pts = []
    for t in np.linspace(0.0, 1.0, n + 2)[1:-1]:
        x = x0 + (x1 - x0) * t
        pts.append((float(x), float(y_end - sag * 4.0 * t * (1.0 - t))))
    return pts


def _outline(
    category: str,
    points: list[tuple[str | None, tuple[float, float]]],
    interior: dict[str, tuple],
    params: dict[str, float],
) -> Outline:
    """Build an Outline from named/unnamed polygon points (CCW), centring the bounding box at the origin."""
    poly = np.array([p for _, p in points], dtype=float)
    inner = np.array(list(interior.values()), dtype=float).reshape(-1, 2)
    centre = 0.5 * (poly.min(axis=0) + poly.max(axis=0))
    poly -= centre
    inner -= centre
    keypoints = {name: (float(x), float(y)) for (name, _), (x, y) in zip(points, poly, strict=True) if name}
    keypoints.update({name: (float(x), float(y)) for name, (x, y) in zip(interior, inner, strict=True)})
    ordered = {name: keypoints[name] for name in DESCRIPTORS[category]}
    return Outline(category, poly, ordered, tuple(interior), params)


def tshirt(rng: np.random.Generator) -> Outline:
    """Body with hem, two angled short sleeves, sloped shoulders and a scooped neckline."""
    for _ in range(100):  # rejection sampling: redraw sleeves that would fold back onto the body
        p = {
            "body_width": _u(rng, 0.36, 0.48),
            "body_length": _u(rng, 0.46, 0.60),
            "hem_flare": _u(rng, -0.01, 0.03),  # extra half-width at the hem
            "armhole_depth": _u(rng, 0.15, 0.21),  # shoulder point down to the armpit
            "shoulder_drop": _u(rng, 0.015, 0.04),
            "neck_width": _u(rng, 0.13, 0.18),
            "neck_depth": _u(rng, 0.035, 0.08),
            "sleeve_length": _u(rng, 0.10, 0.20),
            "sleeve_angle_deg": _u(rng, 15.0, 40.0),  # below the horizontal
            "cuff_ratio": _u(rng, 0.62, 0.85),  # cuff width / armhole width
        }
        w, length = p["body_width"] / 2, p["body_length"]
        attach = p["armhole_depth"] - p["shoulder_drop"]
        theta = math.radians(p["sleeve_angle_deg"])
        d = np.array([math.cos(theta), -math.sin(theta)])  # sleeve direction (right sleeve)
        n = np.array([-math.sin(theta), -math.cos(theta)])  # across the sleeve, toward the hem
        shoulder = np.array([w, length - p["shoulder_drop"]])
        armpit = np.array([w, length - p["armhole_depth"]])
        cuff_top = shoulder + p["sleeve_length"] * d
        cuff_bottom = cuff_top + p["cuff_ratio"] * attach * n
        underarm = cuff_bottom - armpit
        # The underarm seam must leave the armpit outward and not too steeply (a wide armpit angle).
        if (
            underarm[0] > 0.04
            and math.atan2(-underarm[1], underarm[0]) < math.radians(55)
            and cuff_top[0] < 0.40
        ):
            break
    cuff_mid = 0.5 * (cuff_top + cuff_bottom)
    hem = w + p["hem_flare"]
    nw, nd = p["neck_width"] / 2, p["neck_depth"]
    neck = [(nw * math.cos(a), length - nd * math.sin(a)) for a in np.linspace(0, math.pi, 9)[1:-1]]

    def mirror(q: np.ndarray) -> tuple[float, float]:
        return (-float(q[0]), float(q[1]))

    pts: list[tuple[str | None, tuple[float, float]]] = [
        ("left hem", (-hem, 0.0)),
        ("right hem", (hem, 0.0)),
        ("right armpit", tuple(armpit)),
        (None, tuple(cuff_bottom)),
        ("right sleeve", tuple(cuff_mid)),
        (None, tuple(cuff_top)),
        ("right shoulder", tuple(shoulder)),
        (None, (nw, length)),
    ]
    pts += [("collar" if abs(x) < 1e-12 else None, (0.0 if abs(x) < 1e-12 else x, y)) for x, y in neck]
    pts += [
        (None, (-nw, length)),
        ("left shoulder", mirror(shoulder)),
        (None, mirror(cuff_top)),
        ("left sleeve", mirror(cuff_mid)),
        (None, mirror(cuff_bottom)),
        ("left armpit", mirror(armpit)),
    ]
    return _outline("tshirt", pts, {"center": (0.0, 0.5 * (length - nd))}, p)


def trousers(rng: np.random.Generator) -> Outline:
    """Waistband, hips, two tapered legs with a V between them up to the crotch."""
    p = {
        "waist_width": _u(rng, 0.30, 0.40),
        "hip_extra": _u(rng, 0.0, 0.03),  # hip half-width beyond the waist
        "hip_depth": _u(rng, 0.08, 0.13),  # waist down to the widest point of the hips
        "length": _u(rng, 0.52, 0.72),
        "rise": _u(rng, 0.19, 0.27),  # waist down to the crotch
        "leg_width": _u(rng, 0.13, 0.19),  # at the hem
        "leg_gap": _u(rng, 0.08, 0.16),  # between the two inner hem corners
    }
    length, ww = p["length"], p["waist_width"] / 2
    hip = ww + p["hip_extra"]
    inner = p["leg_gap"] / 2
    outer = inner + p["leg_width"]
    crotch_y = length - p["rise"]
    pts: list[tuple[str | None, tuple[float, float]]] = [
        ("left leg outer", (-outer, 0.0)),
        ("left leg inner", (-inner, 0.0)),
        ("crotch", (0.0, crotch_y)),
        ("right leg inner", (inner, 0.0)),
        ("right leg outer", (outer, 0.0)),
        (None, (hip, length - p["hip_depth"])),
        ("right waist", (ww, length)),
        ("left waist", (-ww, length)),
        (None, (-hip, length - p["hip_depth"])),
    ]
    return _outline("trousers", pts, {"center": (0.0, crotch_y + 0.45 * p["rise"])}, p)


def skirt(rng: np.random.Generator) -> Outline:
    """A flared panel: a gently curved waist and a wider, curved hem."""
    p = {
        "waist_width": _u(rng, 0.26, 0.38),
        "flare": _u(rng, 0.04, 0.17),  # extra half-width at the hem
        "length": _u(rng, 0.34, 0.56),
        "waist_sag": _u(rng, 0.0, 0.025),
        "hem_sag": _u(rng, 0.0, 0.05),  # the hem's middle lies lower than its corners
    }
    length, ww = p["length"], p["waist_width"] / 2
    hw = ww + p["flare"]
    hem_sag, waist_sag = p["hem_sag"], p["waist_sag"]
    pts: list[tuple[str | None, tuple[float, float]]] = [("left hem", (-hw, 0.0))]
    hem = _arc(-hw, hw, 0.0, hem_sag, 7)
    pts += [
        ("hem middle" if i == 3 else None, (0.0, y) if i == 3 else (x, y)) for i, (x, y) in enumerate(hem)
    ]
    pts += [("right hem", (hw, 0.0)), ("right waist", (ww, length))]
    waist = _arc(ww, -ww, length, waist_sag, 5)
    pts += [
        ("waist middle" if i == 2 else None, (0.0, y) if i == 2 else (x, y)) for i, (x, y) in enumerate(waist)
    ]
    pts += [("left waist", (-ww, length))]
    return _outline("skirt", pts, {"center": (0.0, 0.5 * (length - waist_sag - hem_sag))}, p)


def towel(rng: np.random.Generator) -> Outline:
    """A rectangle; its corners and edge midpoints are the descriptors."""
    p = {"width": _u(rng, 0.30, 0.55), "aspect": _u(rng, 0.60, 1.0)}
    w = p["width"] / 2
    h = p["width"] * p["aspect"] / 2
    p["height"] = 2 * h
    pts: list[tuple[str | None, tuple[float, float]]] = [
        ("bottom left", (-w, -h)), ("bottom middle", (0.0, -h)), ("bottom right", (w, -h)),
        ("right middle", (w, 0.0)), ("top right", (w, h)), ("top middle", (0.0, h)),
        ("top left", (-w, h)), ("left middle", (-w, 0.0)),
    ]  # fmt: skip
    return _outline("towel", pts, {"center": (0.0, 0.0)}, p)


PATTERNS: dict[str, Callable[[np.random.Generator], Outline]] = {
    "tshirt": tshirt,
    "trousers": trousers,
    "skirt": skirt,
    "towel": towel,
}
