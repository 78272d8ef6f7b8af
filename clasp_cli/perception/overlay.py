"""Pictures for people: a depth frame in false colour with keypoints drawn and labelled."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.keypoints import KeypointSet


def colourise(depth: np.ndarray) -> np.ndarray:
    """(H, W) metres -> (H, W, 3) uint8 RGB; near is bright, missing pixels black."""
    import cv2

    valid = depth > 0
    out = np.zeros((*depth.shape, 3), np.uint8)
    if not valid.any():
        return out
    lo, hi = np.percentile(depth[valid], [1, 99.5])
    scaled = np.clip((hi - depth) / max(hi - lo, 1e-6), 0, 1)
    coloured = cv2.applyColorMap((scaled * 255).astype(np.uint8), cv2.COLORMAP_VIRIDIS)[..., ::-1]
    out[valid] = coloured[valid]
    return out


def draw_keypoints(
    image: np.ndarray, keypoints: KeypointSet, scale: int = 1, labels: bool = True
) -> np.ndarray:
    """Circles (filled = visible, ring = occluded) and descriptor labels on an RGB image."""
    import cv2

    image = np.ascontiguousarray(image)
    if scale != 1:
        image = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
    names = list(keypoints.keypoints)
    for i, name in enumerate(names):
        kp = keypoints.keypoints[name]
        colour = tuple(
            int(c)
            for c in np.array(
                cv2.applyColorMap(np.uint8([[int(255 * i / max(1, len(names) - 1))]]), cv2.COLORMAP_HSV)
            )[0, 0][::-1]
        )
        centre = (int(round((kp.u + 0.5) * scale - 0.5)), int(round((kp.v + 0.5) * scale - 0.5)))
        cv2.circle(image, centre, 2 + scale, colour, -1 if kp.visible else 1, cv2.LINE_AA)
        if labels:
            cv2.putText(
                image,
                name,
                (centre[0] + 4, centre[1] - 3),
                cv2.FONT_HERSHEY_SIMPLEX,
                0.3 * scale,
                colour,
                1,
                cv2.LINE_AA,
            )
    return image


def write_png(path, image: np.ndarray) -> None:
    import cv2

    from clasp_cli.io_utils import write_bytes_atomic

    ok, data = cv2.imencode(".png", np.ascontiguousarray(image[..., ::-1]))
    if not ok:
        raise ValueError("PNG encoding failed")
    write_bytes_atomic(path, data.tobytes())
