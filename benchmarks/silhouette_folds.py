"""Which looks the silhouette's names apply to: flat unseen instances against the same instances folded.

    python benchmarks/silhouette_folds.py [--variants 10] [--json out.json]

Each unseen test instance of the five outline-named categories is drawn flat as a top-down mask (the
pattern's outline, 4 mm a pixel) and folded four ways on the mask: by a third and in half across its
width, in half and by a quarter down from its opening (collar, waist). For each look: the best outline
fit's IoU and stretch, and whether `name_by_silhouette` would name it (IoU >= FLAT_IOU at a size of the
category's). A folded garment should not be named: its keypoints are no longer where a flat outline
puts them.
"""

from __future__ import annotations

import argparse
import json

import cv2
import numpy as np

METRES_PER_PX = 0.004
SIZE = 300
FOLDS = {
    "third across": (1 / 3, 0),
    "half across": (0.5, 0),
    "half down": (0.5, 1),
    "quarter down": (0.25, 1),
}


def flat_mask(polygon: np.ndarray) -> np.ndarray:
    xy = (np.asarray(polygon, float) - np.asarray(polygon, float).mean(axis=0)) * [1.0, -1.0]
    pixels = xy / METRES_PER_PX + SIZE / 2
    mask = np.zeros((SIZE, SIZE), np.uint8)
    cv2.fillPoly(mask, [np.round(pixels * 4).astype(np.int32)], 1, shift=2)
    return mask.astype(bool)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variants", type=int, default=10)
    parser.add_argument("--json", default=None)
    args = parser.parse_args()

    from clasp_cli.garments.mesh import draw_outline, variants
    from clasp_cli.perception.silhouette import fit_silhouette, plausible_size
    from clasp_cli.perception.silhouette_names import FLAT_IOU
    from clasp_cli.testing.masks import folded_mask

    rows = []
    for category in ("tshirt", "trousers", "skirt", "dress", "shorts"):
        for variant in variants(category, "test")[: args.variants]:
            flat = flat_mask(draw_outline(category, variant).polygon)
            looks = {"flat": flat, **{name: folded_mask(flat, f, a) for name, (f, a) in FOLDS.items()}}
            for look, mask in looks.items():
                fit = fit_silhouette(mask, METRES_PER_PX, category)
                named = fit is not None and fit.iou >= FLAT_IOU and plausible_size(fit, category)
                rows.append(
                    {"category": category, "variant": variant, "look": look, "iou": fit.iou,
                     "stretch": [round(v, 3) for v in fit.scale], "named": bool(named)}
                )  # fmt: skip
    print(f"{'category':9s} " + " ".join(f"{look:>13s}" for look in ["flat", *FOLDS]))
    for category in ("tshirt", "trousers", "skirt", "dress", "shorts"):
        counts = []
        for look in ["flat", *FOLDS]:
            picked = [r for r in rows if r["category"] == category and r["look"] == look]
            counts.append(f"{sum(r['named'] for r in picked)}/{len(picked)} named")
        print(f"{category:9s} " + " ".join(f"{c:>13s}" for c in counts))
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(rows, handle, indent=1)


if __name__ == "__main__":
    main()
