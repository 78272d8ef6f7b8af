"""COCO keypoints in and out: the format people label their own frames in.

One COCO category per garment: its `keypoints` are the garment's descriptors in ontology order and its
`skeleton` joins neighbours along the garment's outline (1-based, as COCO writes it). A keypoint is
`[x, y, v]` with v = 2 labelled and visible, 1 labelled but hidden (under another layer), 0 not labelled;
x, y are pixels of the depth image the annotation's `image_id` names (`file_name`: a .npy in metres or a
16-bit PNG in millimetres). Annotations may carry a `score` (a detection, `clasp detect --format coco`).

The file is read through pydantic models, so a malformed one fails with the path of the bad field.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, model_validator

from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.garments.ontology import CATEGORIES, DESCRIPTORS

SUPERCATEGORY = "garment"


class _Loose(BaseModel):
    model_config = ConfigDict(extra="allow")  # COCO files carry more (licenses, info, iscrowd...)


class CocoImage(_Loose):
    id: int
    file_name: str
    width: int = Field(gt=0)
    height: int = Field(gt=0)


class CocoCategory(_Loose):
    id: int
    name: str
    keypoints: list[str] = Field(default_factory=list)
    skeleton: list[tuple[int, int]] = Field(default_factory=list)


class CocoAnnotation(_Loose):
    id: int
    image_id: int
    category_id: int
    keypoints: list[float]
    num_keypoints: int | None = None
    score: float | None = None

    @model_validator(mode="after")
    def _triples(self) -> CocoAnnotation:
        if len(self.keypoints) % 3:
            raise ValueError(f"keypoints holds {len(self.keypoints)} numbers, not x, y, v triples")
        return self


class CocoFile(_Loose):
    images: list[CocoImage]
    annotations: list[CocoAnnotation]
    categories: list[CocoCategory]


def skeleton(garment: str) -> list[tuple[str, str]]:
    """Neighbouring descriptors along the garment's outline, a closed loop: what a person reads as the
    garment's shape."""
    from clasp_cli.garments.derived import outline_order

    ring = list(outline_order(garment))
    return [(a, b) for a, b in zip(ring, ring[1:] + ring[:1], strict=True)]


def categories() -> list[dict]:
    out = []
    for index, garment in enumerate(CATEGORIES, start=1):
        names = list(DESCRIPTORS[garment])
        edges = [[names.index(a) + 1, names.index(b) + 1] for a, b in skeleton(garment)]
        out.append({"id": index, "name": garment, "supercategory": SUPERCATEGORY, "keypoints": names,
                    "skeleton": edges})  # fmt: skip
    return out


def to_coco(frames: list[tuple[str, KeypointSet]], with_scores: bool = False) -> dict:
    """A COCO keypoints file: one image and one annotation per (file name, keypoint set)."""
    cats = categories()
    ids = {c["name"]: c["id"] for c in cats}
    images, annotations = [], []
    for index, (file_name, kps) in enumerate(frames, start=1):
        width, height = kps.image_size
        images.append({"id": index, "file_name": file_name, "width": width, "height": height})
        flat, labelled, xs, ys = [], 0, [], []
        for name in DESCRIPTORS[kps.garment]:
            kp = kps.keypoints.get(name)
            if kp is None:
                flat += [0.0, 0.0, 0]
                continue
            flat += [round(kp.u, 3), round(kp.v, 3), 2 if kp.visible else 1]
            labelled += 1
            xs.append(kp.u)
            ys.append(kp.v)
        box = [min(xs), min(ys), max(xs) - min(xs), max(ys) - min(ys)] if xs else [0, 0, 0, 0]
        annotation = {"id": index, "image_id": index, "category_id": ids[kps.garment], "keypoints": flat,
                      "num_keypoints": labelled, "bbox": [round(b, 3) for b in box],
                      "area": round(box[2] * box[3], 3), "iscrowd": 0}  # fmt: skip
        if with_scores:
            annotation["score"] = round(
                sum(kp.score for kp in kps.keypoints.values()) / max(1, len(kps.keypoints)), 4
            )
        annotations.append(annotation)
    return {"images": images, "annotations": annotations, "categories": cats}


MAX_COCO_BYTES = (
    512 * 1024 * 1024
)  # labelled datasets run to many images; the YAML reader's 2 MB is for plans


class CocoError(ValueError):
    """A COCO file that cannot be read: the message names the file and the line or field."""


def load_coco(path: str | Path) -> CocoFile:
    """Read and check a COCO keypoints file (JSON): CocoError naming the line or the field on failure."""
    import json

    from pydantic import ValidationError

    path = Path(path)
    if path.stat().st_size > MAX_COCO_BYTES:
        raise CocoError(f"{path}: larger than {MAX_COCO_BYTES // 2**20} MB")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as exc:
        raise CocoError(f"{path}: not UTF-8 text ({exc.reason})") from None
    except json.JSONDecodeError as exc:
        raise CocoError(f"{path}:{exc.lineno}:{exc.colno}: not JSON: {exc.msg}") from None
    try:
        return CocoFile.model_validate(data)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "(the top level)"
        raise CocoError(f"{path}: {where}: {first['msg']} ({exc.error_count()} problem(s))") from None


def keypoint_sets(coco: CocoFile) -> list[tuple[CocoImage, KeypointSet, CocoAnnotation]]:
    """Each annotation as a KeypointSet of its garment (unlabelled keypoints left out). Categories are
    matched by name to the garments, keypoints by name to the descriptors; others raise ValueError."""
    from clasp_cli.garments.ontology import canonical_garment

    images = {image.id: image for image in coco.images}
    cats = {cat.id: cat for cat in coco.categories}
    out = []
    for ann in coco.annotations:
        cat = cats.get(ann.category_id)
        if cat is None:
            raise ValueError(f"annotation {ann.id}: no category with id {ann.category_id}")
        garment = canonical_garment(cat.name)
        if garment is None:
            raise ValueError(f"category {cat.name!r} is not a garment CLASP knows ({', '.join(CATEGORIES)})")
        names = cat.keypoints or list(DESCRIPTORS[garment])
        unknown = [n for n in names if n not in DESCRIPTORS[garment]]
        if unknown:
            raise ValueError(f"category {cat.name!r}: {unknown} are not {garment} descriptors")
        if len(ann.keypoints) != 3 * len(names):
            raise ValueError(
                f"annotation {ann.id}: {len(ann.keypoints) // 3} keypoints, the category has {len(names)}"
            )
        image = images.get(ann.image_id)
        if image is None:
            raise ValueError(f"annotation {ann.id}: no image with id {ann.image_id}")
        points = {}
        for i, name in enumerate(names):
            x, y, v = ann.keypoints[3 * i : 3 * i + 3]
            if v > 0:
                points[name] = Keypoint(u=float(x), v=float(y), visible=v >= 2)
        size = (image.width, image.height)
        out.append((image, KeypointSet(garment=garment, image_size=size, keypoints=points), ann))
    return out


def evaluate_coco(detector, path: str | Path, images: str | Path | None, read_depth) -> tuple[dict, int]:
    """The detector against a COCO file's labelled frames: (the metrics summary as `clasp eval keypoints`
    gives it, per garment and overall, over labelled visible keypoints; the number of annotations).
    `read_depth(path)` reads one frame (metres); the garment is the annotation's category."""
    import numpy as np

    from clasp_cli.perception.metrics import KeypointErrors

    path = Path(path)
    folder = Path(images) if images is not None else path.parent
    errors = KeypointErrors()
    frames = keypoint_sets(load_coco(path))
    for image, truth, _ in frames:
        depth = read_depth(folder / image.file_name)
        if depth.shape[:2] != (image.height, image.width):
            raise CocoError(
                f"{image.file_name}: the depth image is {depth.shape[1]} x {depth.shape[0]}, the file says "
                f"{image.width} x {image.height}"
            )
        found = detector.detect(depth, truth.garment)
        names = [n for n in DESCRIPTORS[truth.garment] if n in truth.keypoints]
        true_uv = np.array([[truth.keypoints[n].u, truth.keypoints[n].v] for n in names]).reshape(-1, 2)
        pred_uv = np.array([[found.keypoints[n].u, found.keypoints[n].v] for n in names]).reshape(-1, 2)
        visible = np.array([truth.keypoints[n].visible for n in names], bool)
        errors.add(truth.garment, pred_uv, true_uv, visible)
    return errors.summary(), len(frames)
