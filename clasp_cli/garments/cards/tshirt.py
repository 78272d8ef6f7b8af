"""The T-shirt: a body with two short sleeves; its keypoints follow the wearer's left and right as the
camera sees the garment lying with its collar toward the image top."""

from __future__ import annotations

from clasp_cli.garments.card import GarmentCard


def pattern(rng):  # numpy Generator -> Outline
    """Body with hem, two angled short sleeves, sloped shoulders and a scooped neckline."""
    import math

    import numpy as np

    from clasp_cli.garments.patterns import build_outline, uniform

    for _ in range(100):  # rejection sampling: redraw sleeves that would fold back onto the body
        p = {
            "body_width": uniform(rng, 0.36, 0.48),
            "body_length": uniform(rng, 0.46, 0.60),
            "hem_flare": uniform(rng, -0.01, 0.03),  # extra half-width at the hem
            "armhole_depth": uniform(rng, 0.15, 0.21),  # shoulder point down to the armpit
            "shoulder_drop": uniform(rng, 0.015, 0.04),
            "neck_width": uniform(rng, 0.13, 0.18),
            "neck_depth": uniform(rng, 0.035, 0.08),
            "sleeve_length": uniform(rng, 0.10, 0.20),
            "sleeve_angle_deg": uniform(rng, 15.0, 40.0),  # below the horizontal
            "cuff_ratio": uniform(rng, 0.62, 0.85),  # cuff width / armhole width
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
    return build_outline("tshirt", pts, {"center": (0.0, 0.5 * (length - nd))}, p)


CARD = GarmentCard(
    name="tshirt",
    display_name="T-shirt",
    channel_order=1,
    descriptors=(
        "collar", "left shoulder", "right shoulder", "left sleeve", "right sleeve",
        "left armpit", "right armpit", "left hem", "right hem", "center",
    ),
    pattern=pattern,
    limbs=(("right armpit", "right shoulder"), ("left shoulder", "left armpit")),
    mesh_seed=7102,
    aliases=(
        "t shirt", "tee", "tee shirt", "shirt", "t shirts", "tshirts", "tees", "polo", "polo shirt",
        "undershirt", "jersey",
    ),
    descriptor_aliases={
        "left cuff": "left sleeve", "right cuff": "right sleeve", "neck": "collar", "neckline": "collar",
        "left bottom": "left hem", "right bottom": "right hem", "centre": "center", "middle": "center",
        "left underarm": "left armpit", "right underarm": "right armpit",
    },
    # The planner's idealised drawing of the flat garment in its keypoints' unit box (x right, y down): the
    # frame plan geometry is named in without detected keypoints. A test holds it near the pattern's mean.
    drawing_size_m=(0.7, 0.65),
    drawing={
        "collar": (0.5, 0.06), "left shoulder": (0.28, 0.0), "right shoulder": (0.72, 0.0),
        "left sleeve": (0.0, 0.3), "right sleeve": (1.0, 0.3), "left armpit": (0.28, 0.32),
        "right armpit": (0.72, 0.32), "left hem": (0.28, 1.0), "right hem": (0.72, 1.0),
        "center": (0.5, 0.55),
    },
    top=("left shoulder", "collar", "right shoulder"),
    bottom=("left hem", "right hem"),
    appendages=("left sleeve", "right sleeve"),
    # One lay-out cycle, 5 crumpled test instances each, measured: shoulders 0.86 mean coverage against
    # hem 0.80. The sleeves are not an edge (held by the sleeves it hangs in a heap between them).
    lay_edges=(("left shoulder", "right shoulder"), ("left hem", "right hem")),
    grasp_parts={
        "shoulders": ("left shoulder", "right shoulder"), "shoulder": ("left shoulder", "right shoulder"),
        "hem": ("left hem", "right hem"), "bottom hem": ("left hem", "right hem"),
        "bottom": ("left hem", "right hem"), "sleeves": ("left sleeve", "right sleeve"),
        "arms": ("left sleeve", "right sleeve"), "collar": ("collar",), "neck": ("collar",),
        "armpits": ("left armpit", "right armpit"),
    },
    part_sides={
        "hem": "bottom", "bottom hem": "bottom", "collar": "top", "neck": "top", "neckline": "top",
        "shoulders": "top", "shoulder": "top",
    },
    implied_by=("sleeve", "sleeves", "collar"),
    # Worn garments share the opening-up convention that a towel lacks.
    neighbours=("trousers", "skirt", "towel"),
)  # fmt: skip
