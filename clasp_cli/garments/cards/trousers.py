"""Trousers: a waistband and two long legs with a V between them up to the crotch."""

from __future__ import annotations

from clasp_cli.garments.card import GarmentCard


def pattern(rng):  # numpy Generator -> Outline
    """Waistband, hips, two tapered legs with a V between them up to the crotch."""
    from clasp_cli.garments.patterns import build_outline, uniform

    p = {
        "waist_width": uniform(rng, 0.30, 0.40),
        "hip_extra": uniform(rng, 0.0, 0.03),  # hip half-width beyond the waist
        "hip_depth": uniform(rng, 0.08, 0.13),  # waist down to the widest point of the hips
        "length": uniform(rng, 0.52, 0.72),
        "rise": uniform(rng, 0.19, 0.27),  # waist down to the crotch
        "leg_width": uniform(rng, 0.13, 0.19),  # at the hem
        "leg_gap": uniform(rng, 0.08, 0.16),  # between the two inner hem corners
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
    return build_outline("trousers", pts, {"center": (0.0, crotch_y + 0.45 * p["rise"])}, p)


CARD = GarmentCard(
    name="trousers",
    display_name="Trousers",
    channel_order=2,
    descriptors=(
        "left waist", "right waist", "crotch", "left leg outer", "left leg inner",
        "right leg outer", "right leg inner", "center",
    ),
    pattern=pattern,
    mesh_seed=7103,
    aliases=(
        "trouser", "pants", "pant", "jeans", "slacks", "chinos", "sweatpants", "joggers", "khakis",
        "denims", "pair of pants", "pair of trousers", "pair of jeans",
    ),
    descriptor_aliases={
        "left hip": "left waist", "right hip": "right waist", "left cuff": "left leg outer",
        "right cuff": "right leg outer", "centre": "center", "middle": "center",
    },
    # The planner's idealised drawing of the flat garment in its keypoints' unit box (x right, y down): the
    # frame plan geometry is named in without detected keypoints. A test holds it near the pattern's mean.
    drawing_size_m=(0.55, 0.95),
    drawing={
        "left waist": (0.2, 0.0), "right waist": (0.8, 0.0), "crotch": (0.5, 0.35),
        "left leg outer": (0.0, 1.0), "left leg inner": (0.4, 1.0), "right leg outer": (1.0, 1.0),
        "right leg inner": (0.6, 1.0), "center": (0.5, 0.18),
    },
    top=("left waist", "right waist"),
    bottom=("left leg outer", "left leg inner", "right leg inner", "right leg outer"),
    # Measured over one lay-out cycle on 5 crumpled test instances: the waist best.
    lay_edges=(("left waist", "right waist"), ("left leg outer", "right leg outer")),
    grasp_parts={
        "waist": ("left waist", "right waist"), "waistband": ("left waist", "right waist"),
        "top": ("left waist", "right waist"), "legs": ("left leg outer", "right leg outer"),
        "cuffs": ("left leg outer", "right leg outer"), "ankles": ("left leg outer", "right leg outer"),
        "hems": ("left leg outer", "right leg outer"), "bottom": ("left leg outer", "right leg outer"),
    },
    part_sides={
        "waist": "top", "waistband": "top", "legs": "bottom", "leg openings": "bottom",
        "cuffs": "bottom", "ankles": "bottom", "hems": "bottom", "hem": "bottom",
    },
    implied_by=("legs",),
    # A skirt and trousers share the layout (waist on top, hems or legs below).
    neighbours=("skirt", "towel", "tshirt"),
)  # fmt: skip
