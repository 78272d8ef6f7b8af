"""Writing a picture as PNG (the pictures themselves: clasp_cli/pictures.py, one style everywhere)."""

from __future__ import annotations

import numpy as np


def write_png(path, image: np.ndarray) -> None:
    import cv2

    from clasp_cli.io_utils import write_bytes_atomic

    ok, data = cv2.imencode(".png", np.ascontiguousarray(image[..., ::-1]))
    if not ok:
        raise ValueError("PNG encoding failed")
    write_bytes_atomic(path, data.tobytes())
