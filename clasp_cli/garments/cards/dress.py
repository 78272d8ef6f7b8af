"""The dress: a sleeveless A-line dress with shoulder straps, a scooped neck, a waist and a flared hem."""

from __future__ import annotations

from clasp_cli.garments.card import GarmentCard


def pattern(rng):  # numpy Generator -> Outline
    """Straps, curved armholes, a bodice narrowing to the waist, an A-line skirt with a curved hem."""
    import math

    import numpy as np

    from clasp_cli.garments.patterns import arc, build_outline, uniform

    p = {
        "length": uniform(rng, 0.52, 0.68),  # shoulder line to hem
        "shoulder_width": uniform(rng, 0.26, 0.34),  # across the straps' outer edges
        "neck_width": uniform(rng, 0.12, 0.17),
        "neck_depth": uniform(rng, 0.06, 0.12),
        "armhole_depth": uniform(rng, 0.13, 0.18),  # shoulder line down to the armpit
        "bust_width": uniform(rng, 0.34, 0.42),
        "waist_width": uniform(rng, 0.28, 0.34),
        "waist_drop": uniform(rng, 0.10, 0.16),  # armpit down to the waist
        "hem_width": uniform(rng, 0.40, 0.52),
        "hem_sag": uniform(rng, 0.0, 0.03),  # the hem's middle lies lower than its corners
    }
    length = p["length"]
    sw, nw, nd = p["shoulder_width"] / 2, p["neck_width"] / 2, p["neck_depth"]
    bw, ww, hw = p["bust_width"] / 2, p["waist_width"] / 2, p["hem_width"] / 2
    armpit_y = length - p["armhole_depth"]
    waist_y = armpit_y - p["waist_drop"]
    # The armhole: a quadratic curve from the armpit up to the strap, bowed in toward the body.
    a0, a2 = np.array([bw, armpit_y]), np.array([sw, length])
    control = np.array([sw, armpit_y + 0.2 * p["armhole_depth"]])
    armhole = [tuple((1 - t) ** 2 * a0 + 2 * t * (1 - t) * control + t**2 * a2) for t in (1 / 3, 2 / 3)]
    neck = [(nw * math.cos(a), length - nd * math.sin(a)) for a in np.linspace(0, math.pi, 9)[1:-1]]

    def mirror(q: tuple[float, float]) -> tuple[float, float]:
        return (-float(q[0]), float(q[1]))

    pts: list[tuple[str | None, tuple[float, float]]] = [("left hem", (-hw, 0.0))]
    hem = arc(-hw, hw, 0.0, p["hem_sag"], 7)
    pts += [("hem middle", (0.0, y)) if i == 3 else (None, (x, y)) for i, (x, y) in enumerate(hem)]
    pts += [
        ("right hem", (hw, 0.0)),
        ("right waist", (ww, waist_y)),
        ("right armpit", (bw, armpit_y)),
        *[(None, (float(x), float(y))) for x, y in armhole],
        ("right shoulder", (sw, length)),
        (None, (nw, length)),
    ]
    pts += [("collar", (0.0, y)) if abs(x) < 1e-12 else (None, (x, y)) for x, y in neck]
    pts += [
        (None, (-nw, length)),
        ("left shoulder", (-sw, length)),
        *[(None, mirror((float(x), float(y)))) for x, y in reversed(armhole)],
        ("left armpit", (-bw, armpit_y)),
        ("left waist", (-ww, waist_y)),
    ]
    return build_outline("dress", pts, {"center": (0.0, 0.5 * (waist_y + armpit_y) - 0.05)}, p)


CARD = GarmentCard(
    name="dress",
    display_name="Dress",
    channel_order=5,
    descriptors=(
        "collar", "left shoulder", "right shoulder", "left armpit", "right armpit", "left waist",
        "right waist", "left hem", "right hem", "hem middle", "center",
    ),
    pattern=pattern,
    mesh_seed=7106,
    aliases=(
        "dresses", "sundress", "sun dress", "frock", "gown", "slip dress", "shift dress", "summer dress",
        "sleeveless dress",
    ),
    descriptor_aliases={
        "neck": "collar", "neckline": "collar", "left strap": "left shoulder",
        "right strap": "right shoulder",
        "left underarm": "left armpit", "right underarm": "right armpit", "hem center": "hem middle",
        "centre": "center", "middle": "center",
    },
    drawing_size_m=(0.46, 0.6),
    drawing={
        "collar": (0.5, 0.15), "left shoulder": (0.2, 0.0), "right shoulder": (0.8, 0.0),
        "left armpit": (0.12, 0.25), "right armpit": (0.88, 0.25), "left waist": (0.17, 0.5),
        "right waist": (0.83, 0.5), "left hem": (0.0, 1.0), "right hem": (1.0, 1.0),
        "hem middle": (0.5, 1.0), "center": (0.5, 0.45),
    },
    top=("left shoulder", "collar", "right shoulder"),
    bottom=("left hem", "hem middle", "right hem"),
    lay_edges=(("left shoulder", "right shoulder"), ("left hem", "right hem")),
    grasp_parts={
        "shoulders": ("left shoulder", "right shoulder"), "straps": ("left shoulder", "right shoulder"),
        "top": ("left shoulder", "right shoulder"), "hem": ("left hem", "right hem"),
        "hemline": ("left hem", "right hem"), "bottom": ("left hem", "right hem"),
        "waist": ("left waist", "right waist"), "armpits": ("left armpit", "right armpit"),
        "collar": ("collar",), "neck": ("collar",),
    },
    part_sides={
        "hem": "bottom", "hemline": "bottom", "collar": "top", "neck": "top", "neckline": "top",
        "shoulders": "top", "straps": "top",
    },
    # A skirt below, a sleeveless top above.
    neighbours=("skirt", "tshirt", "towel", "trousers", "shorts"),
)  # fmt: skip
