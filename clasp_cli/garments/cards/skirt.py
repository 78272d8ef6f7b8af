"""The skirt: a flared panel with a gently curved waist and a wider, curved hem."""

from __future__ import annotations

from clasp_cli.garments.card import GarmentCard


def pattern(rng):  # numpy Generator -> Outline
    """A flared panel: a gently curved waist and a wider, curved hem."""
    from clasp_cli.garments.patterns import arc, build_outline, uniform

    p = {
        "waist_width": uniform(rng, 0.26, 0.38),
        "flare": uniform(rng, 0.04, 0.17),  # extra half-width at the hem
        "length": uniform(rng, 0.34, 0.56),
        "waist_sag": uniform(rng, 0.0, 0.025),
        "hem_sag": uniform(rng, 0.0, 0.05),  # the hem's middle lies lower than its corners
    }
    length, ww = p["length"], p["waist_width"] / 2
    hw = ww + p["flare"]
    hem_sag, waist_sag = p["hem_sag"], p["waist_sag"]
    pts: list[tuple[str | None, tuple[float, float]]] = [("left hem", (-hw, 0.0))]
    hem = arc(-hw, hw, 0.0, hem_sag, 7)
    pts += [
        ("hem middle" if i == 3 else None, (0.0, y) if i == 3 else (x, y)) for i, (x, y) in enumerate(hem)
    ]
    pts += [("right hem", (hw, 0.0)), ("right waist", (ww, length))]
    waist = arc(ww, -ww, length, waist_sag, 5)
    pts += [
        ("waist middle" if i == 2 else None, (0.0, y) if i == 2 else (x, y)) for i, (x, y) in enumerate(waist)
    ]
    pts += [("left waist", (-ww, length))]
    return build_outline("skirt", pts, {"center": (0.0, 0.5 * (length - waist_sag - hem_sag))}, p)


CARD = GarmentCard(
    name="skirt",
    display_name="Skirt",
    channel_order=3,
    descriptors=(
        "left waist", "right waist", "waist middle", "left hem", "right hem", "hem middle", "center",
    ),
    pattern=pattern,
    mesh_seed=7104,
    aliases=("skirts", "miniskirt", "mini skirt", "maxi skirt", "midi skirt", "pencil skirt"),
    descriptor_aliases={
        "centre": "center", "middle": "center", "waist center": "waist middle", "hem center": "hem middle",
    },
    # The planner's idealised drawing of the flat garment in its keypoints' unit box (x right, y down): the
    # frame plan geometry is named in without detected keypoints. A test holds it near the pattern's mean.
    drawing_size_m=(0.6, 0.5),
    drawing={
        "left waist": (0.2, 0.0), "right waist": (0.8, 0.0), "waist middle": (0.5, 0.0),
        "left hem": (0.0, 1.0), "right hem": (1.0, 1.0), "hem middle": (0.5, 1.0), "center": (0.5, 0.5),
    },
    top=("left waist", "waist middle", "right waist"),
    bottom=("left hem", "hem middle", "right hem"),
    # One lay-out cycle, 5 crumpled test instances: waist 0.82 mean coverage against hem 0.80.
    lay_edges=(("left waist", "right waist"), ("left hem", "right hem")),
    grasp_parts={
        "waist": ("left waist", "right waist"), "waistband": ("left waist", "right waist"),
        "top": ("left waist", "right waist"), "hem": ("left hem", "right hem"),
        "hemline": ("left hem", "right hem"), "bottom": ("left hem", "right hem"),
    },
    part_sides={"waist": "top", "waistband": "top", "hem": "bottom", "hemline": "bottom"},
    neighbours=("trousers", "towel", "tshirt"),
)  # fmt: skip
