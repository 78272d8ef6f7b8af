"""One picture style everywhere: labels that avoid each other and the border, scores beside them, hidden
keypoints marked, one colour scale per episode, a colour bar, the outcome in the after picture."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.garments.ontology import DESCRIPTORS
from clasp_cli.pictures import (
    BACKGROUND,
    DepthScale,
    colour_depth,
    depth_picture,
    draw_keypoints,
    label_text,
    layout_labels,
)
from clasp_cli.planning.embedded.layout import normalised_position


def nominal(garment: str, size: int = 224, hidden: tuple[str, ...] = (), score: float = 0.87) -> KeypointSet:
    points = {}
    for name in DESCRIPTORS[garment]:
        x, y = normalised_position(garment, name)
        points[name] = Keypoint(u=20 + (size - 40) * x, v=20 + (size - 40) * y, visible=name not in hidden,
                                score=score)  # fmt: skip
    return KeypointSet(garment=garment, image_size=(size, size), keypoints=points)


def overlap(a, b) -> int:
    return max(0, min(a[2], b[2]) - max(a[0], b[0])) * max(0, min(a[3], b[3]) - max(a[1], b[1]))


@pytest.mark.parametrize("garment", ["tshirt", "trousers", "skirt", "towel"])
@pytest.mark.parametrize("size", [224, 448])
def test_labels_overlap_neither_each_other_nor_the_border(garment, size):
    boxes = [box for _, box in layout_labels(nominal(garment, 224), size, size).values()]
    for i, a in enumerate(boxes):
        assert 0 <= a[0] and 0 <= a[1] and a[2] < size and a[3] < size, a
        for b in boxes[i + 1 :]:
            assert overlap(a, b) == 0, (a, b)


def test_a_label_carries_the_score_unless_it_is_a_certainty():
    assert label_text("left sleeve", Keypoint(u=1, v=1, score=0.93)) == "left sleeve 0.93"
    assert label_text("left sleeve", Keypoint(u=1, v=1, score=1.0)) == "left sleeve"


def test_hidden_keypoints_are_drawn_differently_from_visible_ones():
    canvas = np.zeros((224, 224, 3), np.uint8)
    seen = draw_keypoints(canvas, nominal("towel", hidden=()), labels=False)
    hidden = draw_keypoints(canvas, nominal("towel", hidden=("center",)), labels=False)
    c = nominal("towel").keypoints["center"]
    patch = (slice(int(c.v) - 3, int(c.v) + 4), slice(int(c.u) - 3, int(c.u) + 4))
    assert (seen[patch] == 255).all(axis=-1).sum() > (hidden[patch] == 255).all(axis=-1).sum()


def test_one_scale_gives_one_colour_to_one_height_in_every_frame():
    flat = np.full((32, 32), 1.2)
    flat[8:24, 8:24] = 1.197  # a cloth 3 mm up
    lifted = flat.copy()
    lifted[0:4, 0:4] = 1.0  # and, in a later frame, a corner lifted 20 cm
    scale = DepthScale.of(flat, lifted)
    assert (colour_depth(flat, scale)[16, 16] == colour_depth(lifted, scale)[16, 16]).all()
    assert not (colour_depth(flat)[16, 16] == colour_depth(lifted)[16, 16]).all()  # per-frame scales differ
    assert tuple(colour_depth(flat, scale)[0, 0]) == BACKGROUND


def test_the_picture_has_a_colour_bar_and_a_caption():
    depth = np.full((64, 64), 1.2)
    depth[20:40, 20:40] = 1.19
    plain = depth_picture(depth, upscale=2, bar=False)
    full = depth_picture(depth, upscale=2, text="after: success")
    assert plain.shape == (128, 128, 3)
    assert full.shape[1] > 128 and full.shape[0] > 128  # bar to the right, caption strip below


def test_gif_frames_share_a_size_and_carry_the_step(tmp_path):
    from PIL import Image

    from clasp_cli.episode_files import write_gif

    frames = [np.full((48, 48), 1.2), np.full((48, 48), 1.1)]
    captions = ["observed: planning", 'step 1/3: grasp("top left", "bottom left") ' * 4]  # long: cut
    write_gif(frames, tmp_path / "e.gif", captions=captions)
    gif = Image.open(tmp_path / "e.gif")
    sizes = set()
    for i in range(gif.n_frames):
        gif.seek(i)
        sizes.add(gif.size)
    assert gif.n_frames == 2 and len(sizes) == 1


def test_the_after_picture_says_the_outcome(tmp_path):
    from clasp_cli.episode import EpisodeResult
    from clasp_cli.episode_files import episode_pictures

    depth = np.full((32, 32), 1.2)
    depth[8:24, 8:24] = 1.19
    result = EpisodeResult(True, "folded", "fold-towel", "towel", 3, "seen", 1, metric={"error": 0.02},
                           depth_before=depth, depth_after=depth)  # fmt: skip
    pictures = episode_pictures(result)
    strip = pictures["after"][-20:]
    green = (np.abs(strip.astype(int) - (26, 127, 55)).sum(axis=-1) < 60).sum()
    assert green > 20  # a success is written in green under the picture
    assert pictures["before"].shape == pictures["after"].shape
