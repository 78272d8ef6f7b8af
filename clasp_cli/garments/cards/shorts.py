"""Shorts: a waistband and two short, flared legs; the journal extension's lower-body garment."""

from __future__ import annotations

from clasp_cli.garments.card import GarmentCard


def pattern(rng):  # numpy Generator -> Outline
    """Waistband, hips, two short legs widening to the hem, a shallow V up to the crotch."""
    from clasp_cli.garments.patterns import build_outline, uniform

    p = {
        "waist_width": uniform(rng, 0.30, 0.40),
        "hip_extra": uniform(rng, 0.01, 0.04),  # hip half-width beyond the waist
        "hip_depth": uniform(rng, 0.06, 0.10),  # waist down to the widest point of the hips
        "length": uniform(rng, 0.26, 0.40),
        "rise_share": uniform(rng, 0.55, 0.72),  # waist-to-crotch over the whole length
        "leg_width": uniform(rng, 0.16, 0.24),  # at the hem
        "leg_gap": uniform(rng, 0.04, 0.12),  # between the two inner hem corners
    }
    length, ww = p["length"], p["waist_width"] / 2
    hip = ww + p["hip_extra"]
    inner = p["leg_gap"] / 2
    outer = inner + p["leg_width"]
    rise = p["rise_share"] * length
    crotch_y = length - rise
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
    return build_outline("shorts", pts, {"center": (0.0, crotch_y + 0.45 * rise)}, p)


CARD = GarmentCard(
    name="shorts",
    display_name="Shorts",
    channel_order=4,
    descriptors=(
        "left waist", "right waist", "crotch", "left leg outer", "left leg inner",
        "right leg outer", "right leg inner", "center",
    ),
    pattern=pattern,
    mesh_seed=7105,
    aliases=(
        "short pants", "pair of shorts", "bermudas", "bermuda shorts", "board shorts", "boardshorts",
        "swim shorts", "hot pants", "trunks", "swimming trunks", "cargo shorts",
    ),
    descriptor_aliases={
        "left hip": "left waist", "right hip": "right waist", "left cuff": "left leg outer",
        "right cuff": "right leg outer", "centre": "center", "middle": "center",
    },
    drawing_size_m=(0.5, 0.35),
    drawing={
        "left waist": (0.15, 0.0), "right waist": (0.85, 0.0), "crotch": (0.5, 0.6),
        "left leg outer": (0.0, 1.0), "left leg inner": (0.42, 1.0), "right leg outer": (1.0, 1.0),
        "right leg inner": (0.58, 1.0), "center": (0.5, 0.3),
    },
    top=("left waist", "right waist"),
    bottom=("left leg outer", "left leg inner", "right leg inner", "right leg outer"),
    lay_edges=(("left waist", "right waist"), ("left leg outer", "right leg outer")),
    grasp_parts={
        "waist": ("left waist", "right waist"), "waistband": ("left waist", "right waist"),
        "top": ("left waist", "right waist"), "legs": ("left leg outer", "right leg outer"),
        "leg openings": ("left leg outer", "right leg outer"), "hems": ("left leg outer", "right leg outer"),
        "hem": ("left leg outer", "right leg outer"), "bottom": ("left leg outer", "right leg outer"),
    },
    part_sides={
        "waist": "top", "waistband": "top", "legs": "bottom", "leg openings": "bottom", "hems": "bottom",
        "hem": "bottom",
    },
    # Trousers with short legs; then the skirt (waist on top, a wide bottom).
    neighbours=("trousers", "skirt", "towel", "tshirt"),
)  # fmt: skip
