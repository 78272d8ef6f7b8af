"""The towel: a rectangle whose corners and edge midpoints are its keypoints, named by image position."""

from __future__ import annotations

from clasp_cli.garments.card import GarmentCard


def pattern(rng):  # numpy Generator -> Outline
    """A rectangle; its corners and edge midpoints are the descriptors."""
    from clasp_cli.garments.patterns import build_outline, uniform

    p = {"width": uniform(rng, 0.30, 0.55), "aspect": uniform(rng, 0.60, 1.0)}
    w = p["width"] / 2
    h = p["width"] * p["aspect"] / 2
    p["height"] = 2 * h
    pts: list[tuple[str | None, tuple[float, float]]] = [
        ("bottom left", (-w, -h)), ("bottom middle", (0.0, -h)), ("bottom right", (w, -h)),
        ("right middle", (w, 0.0)), ("top right", (w, h)), ("top middle", (0.0, h)),
        ("top left", (-w, h)), ("left middle", (-w, 0.0)),
    ]  # fmt: skip
    return build_outline("towel", pts, {"center": (0.0, 0.0)}, p)


CARD = GarmentCard(
    name="towel",
    display_name="Towel",
    channel_order=0,
    descriptors=(
        "top left", "top right", "bottom left", "bottom right",
        "top middle", "bottom middle", "left middle", "right middle", "center",
    ),
    pattern=pattern,
    mesh_seed=7101,
    aliases=(
        "towels", "cloth", "napkin", "rag", "washcloth", "wash cloth", "dishcloth", "dish cloth",
        "dish towel", "tea towel", "hand towel", "bath towel", "face cloth", "facecloth", "kitchen towel",
        "serviette", "flannel", "duster",
    ),
    descriptor_aliases={
        "upper left": "top left", "top left corner": "top left", "upper right": "top right",
        "top right corner": "top right", "lower left": "bottom left", "bottom left corner": "bottom left",
        "lower right": "bottom right", "bottom right corner": "bottom right", "top center": "top middle",
        "bottom center": "bottom middle", "left center": "left middle", "right center": "right middle",
        "centre": "center", "middle": "center",
    },
    # The planner's idealised drawing of the flat garment in its keypoints' unit box (x right, y down): the
    # frame plan geometry is named in without detected keypoints. A test holds it near the pattern's mean.
    drawing_size_m=(0.36, 0.36),
    drawing={
        "top left": (0.0, 0.0), "top right": (1.0, 0.0), "bottom left": (0.0, 1.0),
        "bottom right": (1.0, 1.0), "top middle": (0.5, 0.0), "bottom middle": (0.5, 1.0),
        "left middle": (0.0, 0.5), "right middle": (1.0, 0.5), "center": (0.5, 0.5),
    },
    top=("top left", "top middle", "top right"),
    bottom=("bottom left", "bottom middle", "bottom right"),
    # A towel's sides are alike: the one whose ends lie farthest apart is taken.
    lay_edges=(
        ("top left", "top right"), ("bottom left", "bottom right"),
        ("top left", "bottom left"), ("top right", "bottom right"),
    ),
    lay_edges_ranked=False,
    grasp_parts={
        "top corners": ("top left", "top right"), "top edge": ("top left", "top right"),
        "top": ("top left", "top right"), "bottom corners": ("bottom left", "bottom right"),
        "bottom edge": ("bottom left", "bottom right"), "bottom": ("bottom left", "bottom right"),
        "left corners": ("top left", "bottom left"), "left edge": ("top left", "bottom left"),
        "right corners": ("top right", "bottom right"), "right edge": ("top right", "bottom right"),
    },
    # A towel is a plain quad, closest to the skirt's trapezoid.
    neighbours=("skirt", "trousers", "tshirt"),
)  # fmt: skip
