"""Garment cards: one module per category holds everything CLASP knows about it; the rest is derived."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from clasp_cli.garments import derived
from clasp_cli.garments.card import GarmentCard
from clasp_cli.garments.cards import CardError, _check, all_cards
from clasp_cli.garments.ontology import CARDS, CATEGORIES, DESCRIPTORS, GARMENT_ALIASES, canonical_garment

# The categories' channel order is the shipped detector's: these four come first, for ever.
FIRST_FOUR = ("towel", "tshirt", "trousers", "skirt")


def test_the_cards_are_the_ontology_in_channel_order():
    assert CATEGORIES[:4] == FIRST_FOUR
    assert [c.channel_order for c in all_cards()] == list(range(len(CATEGORIES)))
    assert {"shorts", "dress"} <= set(CATEGORIES)
    for card in all_cards():
        assert DESCRIPTORS[card.name] == card.descriptors


def test_every_card_is_consistent_with_itself():
    for card in all_cards():
        assert card.problems() == [], card.name


def test_a_card_naming_a_missing_descriptor_is_refused_with_the_card_and_the_fact():
    broken = dataclasses.replace(CARDS["skirt"], top=("left waist", "waist centre"))
    assert broken.problems() == ["top names 'waist centre', which is not one of its descriptors"]
    with pytest.raises(CardError, match="'skirt'.*waist centre"):
        _check([*all_cards()[:3], broken, *all_cards()[4:]])


def test_channel_orders_must_run_without_gaps_and_spellings_must_be_unique():
    cards = list(all_cards())
    with pytest.raises(CardError, match="without gaps"):
        _check([*cards[:-1], dataclasses.replace(cards[-1], channel_order=9)])
    clash = dataclasses.replace(cards[-1], aliases=("pants",))  # already the trousers'
    with pytest.raises(CardError, match="'pants' is a spelling of both"):
        _check([*cards[:-1], clash])


@pytest.mark.parametrize("spelling, category", [("Shorts", "shorts"), ("short pants", "shorts"),
                                                ("sundress", "dress"), ("T-shirt", "tshirt")])  # fmt: skip
def test_the_cards_aliases_are_the_garment_spellings(spelling, category):
    assert canonical_garment(spelling) == category
    assert all(canonical_garment(a) == c.name for c in all_cards() for a in c.aliases)
    assert set(GARMENT_ALIASES.values()) == set(CATEGORIES)


@pytest.mark.parametrize("category", CATEGORIES)
def test_the_outline_runs_clockwise_in_the_image_from_the_first_top_keypoint(category):
    ring = derived.outline_order(category)
    assert ring[0] == CARDS[category].top[0]
    assert "center" not in ring and set(ring) <= set(DESCRIPTORS[category])
    layout = derived.mean_layout(category)
    xy = np.array([layout[n] for n in ring])
    # Shoelace with y down the image: clockwise on screen is a positive signed area.
    signed = 0.5 * float(np.dot(xy[:, 0], np.roll(xy[:, 1], -1)) - np.dot(xy[:, 1], np.roll(xy[:, 0], -1)))
    assert signed > 0


@pytest.mark.parametrize("category", CATEGORIES)
def test_the_derived_layout_and_area_factor_are_those_of_the_train_meshes(category):
    from clasp_cli.garments.mesh import make_garment, variants

    names = DESCRIPTORS[category]
    ring = derived.outline_order(category)
    layouts, ratios = [], []
    for variant in variants(category, "train")[:10]:
        mesh = make_garment(category, variant)
        points = np.array([mesh.vertices[mesh.keypoint_vertices[n], :2] for n in names])
        points -= points.mean(axis=0)
        points[:, 1] *= -1
        layouts.append(points)
        kp = dict(zip(names, points, strict=True))
        ratios.append(mesh.area / derived._polygon_area(np.array([kp[n] for n in ring])))
    mean = np.mean(layouts, axis=0)
    size = float(np.ptp(mean, axis=0).mean())
    for name, point in zip(names, mean, strict=True):  # ten of the forty train meshes: near, not equal
        assert np.hypot(*(point - derived.mean_layout(category)[name])) < 0.08 * size, name
    assert np.mean(ratios) == pytest.approx(derived.area_factor(category), abs=0.03)


@pytest.mark.parametrize("category", CATEGORIES)
def test_the_planners_drawing_stays_near_the_patterns_mean_shape(category):
    measured = derived.normalised_layout(category)
    for name, (x, y) in CARDS[category].drawing.items():
        assert np.hypot(x - measured[name][0], y - measured[name][1]) < 0.15, name


@pytest.mark.parametrize("category", ["shorts", "dress"])
def test_new_categories_have_fifty_instances_that_fit_the_camera_and_mesh(category):
    from clasp_cli.garments.mesh import draw_outline, make_garment, variants

    assert len(variants(category)) == 50 and len(variants(category, "test")) == 10
    for variant in variants(category):
        outline = draw_outline(category, variant)
        assert 2 * np.linalg.norm(outline.polygon, axis=1).max() < 0.9  # any in-plane pose stays in view
    mesh = make_garment(category, 0)
    assert set(mesh.keypoint_vertices) == set(DESCRIPTORS[category])
    assert 150 < mesh.num_nodes < 700


def test_a_card_is_plain_data_that_imports_no_numpy():
    import subprocess
    import sys

    code = "import sys; import clasp_cli.garments.ontology; print('numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_a_new_card_takes_the_next_channel_block_and_leaves_the_old_ones_in_place():
    from clasp_cli.perception.channels import channel_layout

    layout = channel_layout()
    assert layout["towel"] == slice(0, 9) and layout["skirt"] == slice(27, 34)
    assert layout["shorts"].start == 34 and layout["dress"].start == 42
    assert isinstance(all_cards()[0], GarmentCard)


def test_the_derived_templates_are_the_tables_the_closed_loop_was_tuned_with():
    # The four first garments' values as the hand-kept tables had them (mm, and three decimals): the
    # derivation reproduces them exactly, so no closed-loop decision moved when they were replaced.
    assert derived.mean_layout("tshirt")["collar"] == (0.0, -0.152)
    assert derived.mean_layout("trousers")["left leg inner"] == (-0.058, 0.258)
    assert derived.mean_layout("skirt")["hem middle"] == (0.0, 0.241)
    factors = {c: derived.area_factor(c) for c in ("towel", "tshirt", "trousers", "skirt")}
    assert factors == {"towel": 1.0, "tshirt": 1.093, "trousers": 1.024, "skirt": 1.008}
