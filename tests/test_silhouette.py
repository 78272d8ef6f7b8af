"""The garment's flat shape fitted to its depth silhouette (clasp_cli/perception/silhouette.py)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from clasp_cli.garments.mesh import draw_outline, variants
from clasp_cli.perception.silhouette import fit_silhouette

METRES_PER_PX = 0.004  # about the simulated camera's


def _mask(polygon_m: np.ndarray, angle: float, size: int = 200, offset=(0.0, 0.0)) -> np.ndarray:
    """A top-down mask of a flat outline (metres, pattern frame: y up), turned by `angle` about its
    vertices' mean, that mean `offset` (pattern frame) from the image's centre."""
    xy = np.asarray(polygon_m, float)
    xy = (xy - xy.mean(axis=0) + np.asarray(offset, float)) * [1.0, -1.0]
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    pixels = xy @ turn.T / METRES_PER_PX + size / 2
    mask = np.zeros((size, size), np.uint8)
    cv2.fillPoly(mask, [np.round(pixels * 4).astype(np.int32)], 1, shift=2)
    return mask.astype(bool)


def _area(polygon: np.ndarray) -> float:
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


@pytest.mark.parametrize("category", ["tshirt", "trousers", "towel", "skirt", "dress", "shorts"])
def test_an_unseen_flat_instance_under_any_turn_is_fitted_closely_and_at_its_size(category):
    rng = np.random.default_rng(7)
    for variant in variants(category, "test")[:3]:
        outline = draw_outline(category, variant)
        angle = float(rng.uniform(-np.pi, np.pi))
        fit = fit_silhouette(_mask(outline.polygon, angle), METRES_PER_PX, category)
        assert fit.iou >= 0.9, (variant, fit)
        assert fit.area_m2 == pytest.approx(_area(outline.polygon), rel=0.08)


def _posed_mask(category: str, variant: int, turns: tuple[float, ...], angle: float) -> np.ndarray:
    """The mask of a flat instance whose card limbs are turned about their bases' midpoints (pattern
    frame, y up; each limb drawn over the body, as cloth lying on itself shows)."""
    from clasp_cli.garments.ontology import card

    outline = draw_outline(category, variant)
    polygon = np.asarray(outline.polygon, float)
    index = {n: int(np.argmin(np.linalg.norm(polygon - p, axis=1))) for n, p in outline.keypoints.items()}
    keep, parts = np.ones(len(polygon), bool), []
    for (start, end), turn in zip(card(category).limbs, turns, strict=True):
        a, b = index[start], index[end]
        run = [(a + k) % len(polygon) for k in range(1, (b - a) % len(polygon))]
        keep[run] = False
        pivot = (polygon[a] + polygon[b]) / 2
        rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
        parts.append((polygon[[a, *run, b]] - pivot) @ rotation.T + pivot)
    centre = polygon.mean(axis=0)
    masks = [_mask(part, angle, 300, part.mean(axis=0) - centre) for part in [polygon[keep], *parts]]
    return np.logical_or.reduce(masks)


@pytest.mark.parametrize("variant", variants("tshirt", "test")[:2])
def test_a_flat_tshirt_with_its_sleeves_turned_down_fits_with_them_turned(variant, monkeypatch):
    """Sleeves lying at another angle than the pattern draws them: the fit turns the card's limbs (by
    about as much: the pattern's y is up, the image's down, so the signs flip), the garment reads as flat
    at its flat size, and rigid outlines fit the same mask worse."""
    import clasp_cli.perception.silhouette as silhouette

    outline = draw_outline("tshirt", variant)
    mask = _posed_mask("tshirt", variant, (-0.6, 0.6), angle=0.7)
    fit = fit_silhouette(mask, METRES_PER_PX, "tshirt")
    assert fit.iou >= 0.94, fit
    assert fit.limb_turns == pytest.approx((0.6, -0.6), abs=0.2)
    assert fit.area_m2 == pytest.approx(_area(outline.polygon), rel=0.08)
    monkeypatch.setattr(silhouette, "LIMB_SWING", 0.0)
    monkeypatch.setattr(silhouette, "LIMB_STEP", 0.0)
    assert fit_silhouette(mask, METRES_PER_PX, "tshirt").iou < fit.iou - 0.01


def test_a_pile_fits_no_outline_of_its_category():
    """A T-shirt bunched into a lumpy pile: its footprint looks like no flat T-shirt."""
    rng = np.random.default_rng(3)
    mask = np.zeros((200, 200), np.uint8)
    for _ in range(6):
        centre = rng.uniform(70, 130, size=2).astype(int)
        cv2.circle(mask, tuple(int(c) for c in centre), int(rng.integers(15, 30)), 1, -1)
    fit = fit_silhouette(mask.astype(bool), METRES_PER_PX, "tshirt")
    assert fit.iou < 0.85


def test_a_folded_tshirt_is_not_read_as_a_flat_one():
    outline = draw_outline("tshirt", variants("tshirt", "test")[0])
    polygon = np.asarray(outline.polygon, float)
    folded = polygon.copy()
    middle = (polygon[:, 1].max() + polygon[:, 1].min()) / 2
    folded[:, 1] = np.where(folded[:, 1] < middle, 2 * middle - folded[:, 1], folded[:, 1])  # hem onto collar
    fit = fit_silhouette(_mask(folded, 0.4), METRES_PER_PX, "tshirt")
    assert fit is not None and fit.iou < 0.85


def test_too_few_pixels_is_no_fit():
    mask = np.zeros((100, 100), bool)
    mask[50:53, 50:53] = True
    assert fit_silhouette(mask, METRES_PER_PX, "towel") is None


# --- names from the silhouette (clasp_cli/perception/silhouette_names.py) ---------------------------------


def _flat_look(category: str, angle: float):
    """A flat unseen instance's mask (300 x 300) and its true keypoints in the mask's pixels."""
    outline = draw_outline(category, variants(category, "test")[1])
    polygon = np.asarray(outline.polygon, float)
    mean = polygon.mean(axis=0)
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])

    def to_pixels(p):
        return ((np.asarray(p, float) - mean) * [1.0, -1.0]) @ turn.T / METRES_PER_PX + 150

    truth = {n: to_pixels(p) for n, p in outline.keypoints.items()}
    return _mask(polygon, angle, 300), truth


def test_misnamed_and_misplaced_keypoints_of_a_flat_garment_are_taken_from_its_outline():
    from clasp_cli.garments.ontology import DESCRIPTORS
    from clasp_cli.perception.silhouette_names import name_by_silhouette

    mask, truth = _flat_look("tshirt", 2.2)
    names = DESCRIPTORS["tshirt"]
    seen = {n: truth[n] + [1.0, -1.0] for n in names}  # the network's places: a pixel off, named right
    seen["left sleeve"], seen["right sleeve"] = truth["right sleeve"], truth["left sleeve"]  # swapped
    seen["collar"] = truth["collar"] + [40.0, 0.0]  # off the garment
    uv = np.array([seen[n] for n in names])
    named = name_by_silhouette(uv, names, mask, METRES_PER_PX, "tshirt")
    assert named is not None and not named.mirrored
    assert {"left sleeve", "right sleeve", "collar"} <= set(named.moved)
    errors = {n: float(np.linalg.norm(named.uv[i] - truth[n])) for i, n in enumerate(names)}
    for name in ("left sleeve", "right sleeve", "collar"):
        assert errors[name] < 8.0, name  # Table I's AP@8 radius
    for i, name in enumerate(names):
        if name not in named.moved:
            assert np.array_equal(named.uv[i], uv[i]), name  # the network's place is kept
    # Where the instance's shape differs from every train outline a right keypoint may be moved off (this
    # T-shirt's armpits, by up to 12 px), but the look as a whole is far better named than it was.
    before = np.mean([np.linalg.norm(uv[i] - truth[n]) for i, n in enumerate(names)])
    assert np.mean(list(errors.values())) < before / 3


def test_a_garment_lying_face_down_keeps_the_networks_left_and_right():
    """The outline is the same face up and face down: where the network names left and right the other
    way round throughout, its naming is kept rather than overruled."""
    from clasp_cli.garments.ontology import DESCRIPTORS
    from clasp_cli.perception.silhouette_names import mirror_name, name_by_silhouette

    mask, truth = _flat_look("trousers", -0.9)
    names = DESCRIPTORS["trousers"]
    uv = np.array([truth[mirror_name(n)] for n in names])
    named = name_by_silhouette(uv, names, mask, METRES_PER_PX, "trousers")
    assert named is not None and named.mirrored and named.moved == ()


@pytest.mark.parametrize("category", ["tshirt", "trousers", "dress"])
def test_a_garment_folded_in_half_or_by_a_third_is_not_renamed_by_its_outline(category):
    """Folded, a garment can still fit its category's outline closely, but only with the outline stretched
    out of any instance's proportions: its keypoints stay the network's."""
    from clasp_cli.garments.ontology import DESCRIPTORS
    from clasp_cli.perception.silhouette_names import name_by_silhouette
    from clasp_cli.testing.masks import folded_mask

    names = DESCRIPTORS[category]
    outline = draw_outline(category, variants(category, "test")[2])
    flat = _mask(outline.polygon, 0.0, 300)
    uv = np.full((len(names), 2), 150.0)
    assert name_by_silhouette(uv, names, flat, METRES_PER_PX, category) is not None
    for fraction, axis in ((1 / 3, 0), (0.5, 0), (0.5, 1)):
        folded = folded_mask(flat, fraction, axis)
        assert name_by_silhouette(uv, names, folded, METRES_PER_PX, category) is None, (fraction, axis)


def test_a_pile_keeps_the_networks_keypoints():
    from clasp_cli.garments.ontology import DESCRIPTORS
    from clasp_cli.perception.silhouette_names import name_by_silhouette

    mask = np.zeros((200, 200), np.uint8)
    for centre, radius in (((90, 100), 25), ((120, 95), 20), ((105, 125), 22)):
        cv2.circle(mask, centre, radius, 1, -1)
    names = DESCRIPTORS["tshirt"]
    uv = np.full((len(names), 2), 100.0)
    assert name_by_silhouette(uv, names, mask.astype(bool), METRES_PER_PX, "tshirt") is None


# --- a towel: named by its rectangle's image directions ----------------------------------------------------


def _image_named(truth: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A towel's true keypoints (pixels, v down) under the names their image directions give them."""
    from clasp_cli.garments.naming import named_by_position

    up = {n: np.array([p[0], -p[1]]) for n, p in truth.items()}
    return {n: np.array([p[0], -p[1]]) for n, p in named_by_position("towel", up).items()}


@pytest.mark.parametrize("angle", [0.4, 1.9, -2.6])
def test_a_turned_flat_towel_is_named_by_the_image_directions_of_its_rectangle(angle):
    """The network finds the corners but names them as another turn would: the fitted rectangle renames
    them by where they lie in the image, as the oracle's naming does."""
    from clasp_cli.garments.ontology import DESCRIPTORS
    from clasp_cli.perception.silhouette_names import name_by_silhouette

    mask, truth = _flat_look("towel", angle)
    named_truth = _image_named(truth)
    names = DESCRIPTORS["towel"]
    quarter = {
        "top left": "top right",
        "top right": "bottom right",
        "bottom right": "bottom left",
        "bottom left": "top left",
        "top middle": "right middle",
        "right middle": "bottom middle",
        "bottom middle": "left middle",
        "left middle": "top middle",
        "center": "center",
    }
    uv = np.array([named_truth[quarter[n]] + [0.5, 0.5] for n in names])  # right places, names a turn off
    named = name_by_silhouette(uv, names, mask, METRES_PER_PX, "towel")
    assert named is not None and set(named.moved) == set(names) - {"center"}
    for i, name in enumerate(names):
        assert np.linalg.norm(named.uv[i] - named_truth[name]) < 8.0, name


@pytest.mark.parametrize("fraction, axis", [(0.5, 0), (0.5, 1)])
def test_a_folded_towel_keeps_the_networks_names(fraction, axis):
    """Folded in half a towel is still a rectangle of a towel's size, but its corners lie stacked in
    pairs, as the network puts them: its names stay the network's (the oracle keeps the names of before
    the fold)."""
    from clasp_cli.garments.ontology import DESCRIPTORS
    from clasp_cli.perception.silhouette_names import name_by_silhouette
    from clasp_cli.testing.masks import folded_mask

    mask, truth = _flat_look("towel", 0.0)
    names = DESCRIPTORS["towel"]
    folded = folded_mask(mask, fraction, axis)
    seen = dict(_image_named(truth))
    for name in ("top left", "bottom left") if axis == 0 else ("top left", "top right"):
        partner = name.replace("left", "right") if axis == 0 else name.replace("top", "bottom")
        seen[name] = seen[partner].copy()  # laid over onto its partner
    uv = np.array([seen[n] for n in names])
    assert name_by_silhouette(uv, names, folded, METRES_PER_PX, "towel") is None
    # the same places on the towel spread out are its corners (two stacked, two unmatched): not renamed
    assert name_by_silhouette(uv, names, mask, METRES_PER_PX, "towel") is None


def test_in_an_episode_a_towel_is_named_by_its_rectangle_only_while_it_covers_most_of_its_largest_area():
    """A folded towel's network corners can cover its folded rectangle as a spread towel's cover its own:
    in an episode the towel's largest area so far tells them apart, whatever the network's corners."""
    from clasp_cli.garments.ontology import DESCRIPTORS
    from clasp_cli.perception.silhouette_names import name_by_silhouette
    from clasp_cli.testing.masks import folded_mask

    mask, truth = _flat_look("towel", 0.3)
    names = DESCRIPTORS["towel"]
    spread_m2 = float(mask.sum()) * METRES_PER_PX**2
    nowhere = np.full((len(names), 2), 150.0)  # all at the middle: the corner rule would refuse them
    assert name_by_silhouette(nowhere, names, mask, METRES_PER_PX, "towel") is None
    named = name_by_silhouette(nowhere, names, mask, METRES_PER_PX, "towel", spread_m2=spread_m2)
    assert named is not None
    for i, name in enumerate(names):
        assert np.linalg.norm(named.uv[i] - _image_named(truth)[name]) < 8.0, name
    folded = folded_mask(_flat_look("towel", 0.0)[0], 0.5, 0)
    rows, cols = np.nonzero(folded)
    corners = {
        "top left": (cols.min(), rows.min()),
        "top right": (cols.max(), rows.min()),
        "bottom right": (cols.max(), rows.max()),
        "bottom left": (cols.min(), rows.max()),
    }
    uv = np.array([corners.get(n, (cols.mean(), rows.mean())) for n in names], float)
    assert name_by_silhouette(uv, names, folded, METRES_PER_PX, "towel") is not None  # alone: looks spread
    flat_m2 = float(_flat_look("towel", 0.0)[0].sum()) * METRES_PER_PX**2
    assert name_by_silhouette(uv, names, folded, METRES_PER_PX, "towel", spread_m2=flat_m2) is None


def test_the_spread_memory_hands_the_detector_the_episodes_largest_area_so_far():
    from clasp_cli.observation import SpreadMemory
    from clasp_cli.perception.detector import Detector

    class Recording(Detector):
        def __init__(self, areas):
            self.areas, self.given = iter(areas), []

        def detect(self, depth, garment, camera=None, spread_m2=None):
            self.given.append(spread_m2)
            self.last_area_m2 = next(self.areas)
            return "keypoints"

    detector, memory = Recording([0.09, 0.2, 0.1, None]), SpreadMemory()
    for _ in range(4):
        assert memory.detect(detector, np.zeros((4, 4)), "towel", None) == "keypoints"
    assert detector.given == [0.0, 0.09, 0.2, 0.2]

    class Theirs:  # a user's detector, without the keyword: called as it is
        def detect(self, depth, garment, camera=None):
            return "theirs"

    assert memory.detect(Theirs(), np.zeros((4, 4)), "towel", None) == "theirs"
