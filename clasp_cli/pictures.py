"""Pictures for people, one style everywhere: a depth image in false colour with its keypoints.

Used by `clasp sim render`, `clasp run` (before.png, after.png, episode.gif), `clasp detect -o`,
`clasp dataset show` and the bench report's thumbnails:

- colour is height above the background (the deepest value, normally the table), through the turbo map
  with a square-root curve (a cloth 3 mm above the table and a second layer on it stay apart), bare
  background dark grey; a `DepthScale` can be fixed for a whole episode so a GIF's colours mean the same
  in every frame;
- keypoints: a filled dot when visible, a ring with a cross when hidden (its label dimmed); each label
  carries the score when there is one ("left sleeve 0.93") and is placed where it covers no other label,
  no dot and stays inside the picture (a leader line joins a label moved away from its dot);
- a colour bar in millimetres and a caption strip (the outcome and metric; the step being executed);
- optionally the two arms over it, as the camera would see them (`clasp run --arms`): translucent
  links, the far ones first, left arm blue and right arm orange, the fingers solid.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.dsl.keypoints import KeypointSet

BACKGROUND = (40, 40, 40)  # RGB of the bare table
_FONT_SCALE = 0.4
_DOT = 4


@dataclass(frozen=True)
class DepthScale:
    """Heights above `background_m` (the depth of the table) from 0 to `span_m` span the colour map."""

    background_m: float
    span_m: float = 0.03

    @classmethod
    def of(cls, *depths: np.ndarray, min_span_m: float = 0.03) -> DepthScale:
        """A scale covering every depth image given (one for a whole episode)."""
        far, tallest = 0.0, 0.0
        finite = [np.asarray(d, np.float64)[np.isfinite(d)] for d in depths]
        finite = [f for f in finite if f.size]
        if finite:
            far = max(float(f.max()) for f in finite)
            tallest = max(float(far - f.min()) for f in finite)
        return cls(far, max(min_span_m, tallest))


def png_bytes(rgb: np.ndarray) -> bytes:
    """An (H, W, 3) RGB picture as PNG file bytes."""
    import cv2

    ok, buf = cv2.imencode(".png", np.ascontiguousarray(rgb[:, :, ::-1]))
    if not ok:  # pragma: no cover - cv2 encodes any uint8 image
        raise RuntimeError("PNG encoding failed")
    return buf.tobytes()


def colour_depth(depth: np.ndarray, scale: DepthScale | None = None) -> np.ndarray:
    """(H, W) metres -> (H, W, 3) uint8 RGB in the house style (missing pixels are background)."""
    import cv2

    d = np.asarray(depth, dtype=np.float64)
    scale = scale or DepthScale.of(d)
    finite = np.isfinite(d) & (d > 0)
    height = np.where(finite, scale.background_m - d, 0.0)
    level = np.sqrt(np.clip(height / scale.span_m, 0.0, 1.0))
    index = np.round(64 + 191 * level).astype(np.uint8)
    rgb = cv2.applyColorMap(index, cv2.COLORMAP_TURBO)[:, :, ::-1].copy()
    rgb[height < 1e-4] = BACKGROUND
    return rgb


def label_text(name: str, keypoint, scores: bool = True) -> str:
    """'left sleeve 0.93': the descriptor, and its detection score when it is not a certainty."""
    score = getattr(keypoint, "score", None)
    return name + (f" {score:.2f}" if scores and score is not None and score < 0.995 else "")


def _centres(keypoints: KeypointSet, width: int, height: int) -> dict[str, tuple[int, int]]:
    sx, sy = width / keypoints.image_size[0], height / keypoints.image_size[1]
    return {
        name: (int(round((kp.u + 0.5) * sx - 0.5)), int(round((kp.v + 0.5) * sy - 0.5)))
        for name, kp in keypoints.keypoints.items()
    }


def layout_labels(
    keypoints: KeypointSet, width: int, height: int, scores: bool = True
) -> dict[str, tuple[str, tuple[int, int, int, int]]]:
    """Where each label goes in a width x height picture: {name: (text, (x0, y0, x1, y1))}, boxes that
    overlap no other label or dot where the picture leaves room, and always inside it."""
    import cv2

    centres = _centres(keypoints, width, height)
    taken = [(cx - _DOT - 1, cy - _DOT - 1, cx + _DOT + 1, cy + _DOT + 1) for cx, cy in centres.values()]
    out = {}
    # Visible keypoints choose first (their labels matter more), then in the ontology's order.
    for name in sorted(keypoints.keypoints, key=lambda n: not keypoints.keypoints[n].visible):
        text = label_text(name, keypoints.keypoints[name], scores)
        (tw, th), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, _FONT_SCALE, 1)
        box = _place(centres[name], tw + 4, th + 6, width, height, taken)
        taken.append(box)
        out[name] = (text, box)
    return out


def draw_keypoints(
    rgb: np.ndarray, keypoints: KeypointSet, scores: bool = True, labels: bool = True
) -> np.ndarray:
    """Dots and labels on a picture of the keypoints' image (any size: positions are scaled);
    `labels=False` draws the dots only (thumbnails)."""
    import cv2

    out = np.ascontiguousarray(rgb.copy())
    height, width = out.shape[:2]
    centres = _centres(keypoints, width, height)
    boxes = layout_labels(keypoints, width, height, scores) if labels else {}
    for name, kp in keypoints.keypoints.items():
        cx, cy = centres[name]
        if kp.visible:
            cv2.circle(out, (cx, cy), _DOT, (255, 255, 255), -1, lineType=cv2.LINE_AA)
        else:  # hidden: a ring with a cross
            cv2.circle(out, (cx, cy), _DOT, (255, 255, 255), 1, lineType=cv2.LINE_AA)
            cv2.line(out, (cx - 2, cy - 2), (cx + 2, cy + 2), (255, 255, 255), 1, cv2.LINE_AA)
            cv2.line(out, (cx - 2, cy + 2), (cx + 2, cy - 2), (255, 255, 255), 1, cv2.LINE_AA)
        cv2.circle(out, (cx, cy), _DOT + 1, (0, 0, 0), 1, lineType=cv2.LINE_AA)
    for name, (text, (x0, y0, x1, y1)) in boxes.items():
        cx, cy = centres[name]
        nearest = (min(max(cx, x0), x1), min(max(cy, y0), y1))
        if abs(nearest[0] - cx) + abs(nearest[1] - cy) > 2 * _DOT + 6:  # moved away: a leader line
            cv2.line(out, (cx, cy), nearest, (230, 230, 230), 1, cv2.LINE_AA)
        cv2.rectangle(out, (x0, y0), (x1, y1), (25, 25, 25), -1)
        colour = (255, 255, 255) if keypoints.keypoints[name].visible else (160, 160, 160)
        cv2.putText(
            out, text, (x0 + 2, y1 - 4), cv2.FONT_HERSHEY_SIMPLEX, _FONT_SCALE, colour, 1, cv2.LINE_AA
        )
    return out


def _place(centre, w, h, width, height, taken) -> tuple[int, int, int, int]:
    """The first box of size w x h near `centre` (right, left, above, below, then further out) that lies
    inside the picture and overlaps nothing taken; the least overlapping one when none is free."""
    cx, cy = centre
    gap = _DOT + 3
    candidates = []
    for ring in range(0, 6):
        far = ring * (h + 1)
        candidates += [
            (cx + gap, cy - h // 2 + dy) for dy in (0, -far, far)
        ] + [
            (cx - gap - w, cy - h // 2 + dy) for dy in (0, -far, far)
        ] + [
            (cx - w // 2 + dx, cy - gap - h - far) for dx in (0, -w // 2, w // 2)
        ] + [
            (cx - w // 2 + dx, cy + gap + far) for dx in (0, -w // 2, w // 2)
        ]  # fmt: skip
    best, best_overlap = None, None
    for x, y in candidates:
        x = int(min(max(x, 1), width - w - 2))
        y = int(min(max(y, 1), height - h - 2))
        box = (x, y, x + w, y + h)
        overlap = sum(_overlap(box, other) for other in taken)
        if overlap == 0:
            return box
        if best_overlap is None or overlap < best_overlap:
            best, best_overlap = box, overlap
    return best  # type: ignore[return-value]


def _overlap(a, b) -> int:
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return max(0, w) * max(0, h)


def colour_bar(height: int, scale: DepthScale, width: int = 58) -> np.ndarray:
    """A vertical colour bar (height x width RGB) labelled in millimetres above the table."""
    import cv2

    bar = np.full((height, width, 3), 255, np.uint8)
    top, bottom = 20, height - 8
    ramp = np.linspace(1.0, 0.0, bottom - top)
    index = np.round(64 + 191 * np.sqrt(ramp)).astype(np.uint8)[:, None]
    colours = cv2.applyColorMap(index, cv2.COLORMAP_TURBO)[:, :, ::-1]
    bar[top:bottom, 4:16] = colours
    span_mm = scale.span_m * 1000
    for fraction in (1.0, 0.5, 0.25, 0.1, 0.0):
        y = int(top + (1 - np.sqrt(fraction)) * (bottom - top - 1))
        cv2.line(bar, (16, y), (19, y), (0, 0, 0), 1)
        label = f"{fraction * span_mm:.0f}" if fraction else "0"
        cv2.putText(bar, label, (21, y + 4), cv2.FONT_HERSHEY_SIMPLEX, 0.35, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(bar, "mm", (4, 13), cv2.FONT_HERSHEY_SIMPLEX, 0.38, (0, 0, 0), 1, cv2.LINE_AA)
    return bar


def caption(rgb: np.ndarray, text: str, ok: bool | None = None, lines: int | None = None) -> np.ndarray:
    """The picture with a strip of text under it (green for a success, red for a failure); `lines`
    fixes the strip's height (frames of one GIF must share a size), the text cut to fit."""
    import cv2

    width = rgb.shape[1]
    wrapped = _wrap(text, width)
    if lines is not None:
        if len(wrapped) > lines:
            wrapped = wrapped[:lines]
            wrapped[-1] = wrapped[-1][: max(0, len(wrapped[-1]) - 3)] + "..."
        wrapped += [""] * (lines - len(wrapped))
    lines_ = wrapped
    strip = np.full((8 + 14 * len(lines_), width, 3), 255, np.uint8)
    colour = (0, 0, 0) if ok is None else ((26, 127, 55) if ok else (207, 34, 46))
    for i, line in enumerate(lines_):
        cv2.putText(strip, line, (4, 15 + 14 * i), cv2.FONT_HERSHEY_SIMPLEX, 0.38, colour, 1, cv2.LINE_AA)
    return np.vstack([rgb, strip])


def _wrap(text: str, width: int) -> list[str]:
    import cv2

    words, lines, line = text.split(), [], ""
    for word in words:
        trial = f"{line} {word}".strip()
        if cv2.getTextSize(trial, cv2.FONT_HERSHEY_SIMPLEX, 0.38, 1)[0][0] > width - 8 and line:
            lines.append(line)
            line = word
        else:
            line = trial
    return [*lines, line] if line else lines or [""]


ARM_COLOURS = {"left": (90, 170, 255), "right": (255, 150, 60)}  # RGB
ARM_ALPHA = 0.55  # links are translucent: the cloth under them stays readable


def draw_arms(rgb: np.ndarray, arms: dict, upscale: int = 1) -> np.ndarray:
    """The arms (robot/arm_frames.py ArmPixels per arm) over a picture at the camera's resolution times
    `upscale`: each link a band as wide as it looks from the camera, the farthest links first."""
    import cv2

    out = rgb.copy()
    segments = []  # (depth, arm, a, b, width): drawn far to near, so a nearer link covers a farther one
    for arm, pix in arms.items():
        for i in range(len(pix.chain) - 1):
            a, b = pix.chain[i] * upscale, pix.chain[i + 1] * upscale
            if np.isfinite(a).all() and np.isfinite(b).all():
                width = 0.5 * (pix.width[i] + pix.width[i + 1]) * upscale
                segments.append((-0.5 * (pix.depth[i] + pix.depth[i + 1]), arm, a, b, width))
    for _, arm, a, b, width in sorted(segments, key=lambda s: s[0]):
        band = out.copy()
        colour = ARM_COLOURS.get(arm, (220, 220, 220))
        p, q = tuple(int(round(v)) for v in a), tuple(int(round(v)) for v in b)
        cv2.line(band, p, q, colour, max(1, int(round(width))), cv2.LINE_AA)
        out = cv2.addWeighted(band, ARM_ALPHA, out, 1.0 - ARM_ALPHA, 0.0)
        cv2.circle(out, q, max(1, int(round(width / 4))), (30, 30, 30), -1, cv2.LINE_AA)  # the joint
    for arm, pix in arms.items():
        for finger in pix.fingers:
            if np.isfinite(finger).all():
                p, q = (tuple(int(round(v)) for v in point * upscale) for point in finger)
                cv2.line(out, p, q, ARM_COLOURS.get(arm, (220, 220, 220)), max(1, upscale), cv2.LINE_AA)
    return out


def depth_picture(
    depth: np.ndarray,
    keypoints: KeypointSet | None = None,
    scale: DepthScale | None = None,
    upscale: int = 2,
    bar: bool = True,
    text: str | None = None,
    ok: bool | None = None,
    lines: int | None = None,
    arms: dict | None = None,
) -> np.ndarray:
    """The house picture of a depth image: colours, keypoints, colour bar, caption (RGB uint8); `arms`:
    the robot's arms drawn over it (draw_arms)."""
    import cv2

    scale = scale or DepthScale.of(depth)
    rgb = colour_depth(depth, scale)
    if upscale != 1:
        rgb = cv2.resize(
            rgb, (rgb.shape[1] * upscale, rgb.shape[0] * upscale), interpolation=cv2.INTER_NEAREST
        )
    if arms:
        rgb = draw_arms(rgb, arms, upscale)
    if keypoints is not None:
        rgb = draw_keypoints(rgb, keypoints)
    if bar:
        rgb = np.hstack([rgb, colour_bar(rgb.shape[0], scale)])
    if text is not None:
        rgb = caption(rgb, text, ok, lines)
    return np.ascontiguousarray(rgb)
