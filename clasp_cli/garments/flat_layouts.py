"""The mean flat layout of each category's train meshes: keypoint positions in metres about their
centroid, garment frame (x right, y down, the opening toward -y).

A real robot knows its garment categories, not the instance: this is the category's template, what the
closed loop fits to observed keypoints to estimate an instance's flat size and where a keypoint of the
flat garment would lie (clasp_cli/loop/flat_estimate.py). Made by `make_mean_layouts()` over the 40
train meshes of each category; tests/test_loop.py checks the table against it. An affine fit of this
template to a flat train mesh's keypoints leaves an RMS residual of at most 4.8% of the garment's size
(T-shirt 4.0%, trousers 4.8%, skirt 4.7%, towel 0), against 6-45% on crumpled piles.
"""

from __future__ import annotations

import numpy as np

MEAN_LAYOUT: dict[str, dict[str, tuple[float, float]]] = {
    "towel": {
        "top left": (-0.221, -0.176), "top right": (0.221, -0.176), "bottom left": (-0.221, 0.176),
        "bottom right": (0.221, 0.176), "top middle": (0.0, -0.176), "bottom middle": (0.0, 0.176),
        "left middle": (-0.221, 0.0), "right middle": (0.221, 0.0), "center": (0.0, 0.0),
    },
    "tshirt": {
        "collar": (0.0, -0.152), "left shoulder": (-0.211, -0.184), "right shoulder": (0.211, -0.184),
        "left sleeve": (-0.318, -0.063), "right sleeve": (0.318, -0.063), "left armpit": (-0.211, -0.03),
        "right armpit": (0.211, -0.03), "left hem": (-0.222, 0.313), "right hem": (0.222, 0.313),
        "center": (0.0, 0.081),
    },
    "trousers": {
        "left waist": (-0.175, -0.349), "right waist": (0.175, -0.349), "crotch": (0.0, -0.115),
        "left leg outer": (-0.217, 0.258), "left leg inner": (-0.058, 0.258),
        "right leg outer": (0.217, 0.258), "right leg inner": (0.058, 0.258), "center": (0.0, -0.22),
    },
    "skirt": {
        "left waist": (-0.159, -0.231), "right waist": (0.159, -0.231), "waist middle": (0.0, -0.22),
        "left hem": (-0.254, 0.215), "right hem": (0.254, 0.215), "hem middle": (0.0, 0.241),
        "center": (0.0, 0.011),
    },
}  # fmt: skip


def make_mean_layouts() -> dict[str, dict[str, tuple[float, float]]]:
    """MEAN_LAYOUT recomputed from the meshes (a few seconds)."""
    from clasp_cli.garments.mesh import make_garment, variants
    from clasp_cli.garments.ontology import DESCRIPTORS

    out = {}
    for category, names in DESCRIPTORS.items():
        layouts = []
        for variant in variants(category, "train"):
            mesh = make_garment(category, variant)
            points = np.array([mesh.vertices[mesh.keypoint_vertices[n], :2] for n in names])
            points -= points.mean(axis=0)
            points[:, 1] *= -1  # the mesh's y runs up the image; the layout's down
            layouts.append(points)
        mean = np.mean(layouts, axis=0)
        out[category] = {n: (float(x), float(y)) for n, (x, y) in zip(names, mean, strict=True)}
    return out
