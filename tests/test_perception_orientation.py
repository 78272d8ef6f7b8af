"""The auxiliary orientation target: a 2-D Procrustes fit of the canonical keypoint layout."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from tiny_models import tiny_config

from clasp_cli.garments.ontology import CATEGORIES
from clasp_cli.perception.channels import channel_layout, num_channels
from clasp_cli.perception.model import KeypointModel
from clasp_cli.perception.orientation import canonical_layout, fit_rotation, orientation_targets


def _rotate(points: np.ndarray, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return points @ np.array([[c, s], [-s, c]])  # row vectors: p' = R p


def test_canonical_layout_puts_the_opening_at_the_image_top() -> None:
    layout = canonical_layout()
    tshirt = channel_layout()["tshirt"]
    names = ("collar", "left shoulder", "right shoulder", "left sleeve", "right sleeve")
    collar, left_shoulder, right_shoulder, _, _ = (layout[tshirt][i] for i in range(len(names)))
    hem = layout[tshirt][7]
    assert collar[1] < hem[1]  # v grows downward: the collar is above the hem
    assert left_shoulder[0] < 0 < right_shoulder[0]  # left is image left
    assert np.allclose(layout[tshirt].mean(axis=0), 0.0)


@pytest.mark.parametrize("angle", [0.0, 0.4, -2.5, math.pi - 0.01])
def test_fit_rotation_recovers_a_rigid_motion(angle: float) -> None:
    rng = np.random.default_rng(0)
    reference = rng.normal(size=(7, 2))
    observed = 80.0 * _rotate(reference, angle) + np.array([100.0, 50.0])  # scaled and shifted too
    assert fit_rotation(reference, observed) == pytest.approx(angle, abs=1e-9)
    assert fit_rotation(reference[:2], observed[:2]) is None  # two points do not fix a layout's angle


def test_targets_follow_the_pose_and_skip_undetermined_frames() -> None:
    layout = canonical_layout()
    slices = channel_layout()
    category = np.array([CATEGORIES.index("trousers"), CATEGORIES.index("skirt")])
    uv = np.zeros((2, num_channels(), 2))
    in_image = np.zeros((2, num_channels()), bool)
    sl = slices["trousers"]
    uv[0, sl] = 500.0 * _rotate(layout[sl], 1.2) + 112.0
    in_image[0, sl] = True
    in_image[1, slices["skirt"]][:2] = True  # only two skirt keypoints in view
    in_image[1, slices["tshirt"]] = True  # other categories' channels are never read
    targets, valid = orientation_targets(uv, in_image, category)
    assert valid.tolist() == [True, False]
    assert targets[0] == pytest.approx([math.cos(1.2), math.sin(1.2)], abs=1e-6)


def test_orientation_head_is_optional() -> None:
    clip = torch.rand(2, 1, 64, 64)
    plain = KeypointModel(tiny_config())
    assert plain.forward_all(clip)[2] is None
    config = tiny_config().__class__.from_dict(tiny_config().to_dict() | {"orientation_head": True})
    heat, vis, orientation = KeypointModel(config).forward_all(clip)
    assert orientation.shape == (2, 2) and heat.shape == vis.shape
