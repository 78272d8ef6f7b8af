"""Procedural garment meshes: valid cloth sheets, descriptors where they belong, variants and splits."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.garments import (
    CATEGORIES,
    DESCRIPTORS,
    NUM_VARIANTS,
    GarmentError,
    garment_split,
    make_garment,
    variants,
)
from clasp_cli.garments.naming import corners_stacked, named_by_position, towel_renaming
from clasp_cli.garments.topology import check_mesh, edge_list


@pytest.mark.parametrize("category", CATEGORIES)
def test_every_variant_is_a_clean_disk(category):
    for variant in range(NUM_VARIANTS):
        mesh = make_garment(category, variant)
        report = check_mesh(mesh.vertices, mesh.faces)
        assert report.problems() == [], f"{category} {variant}: {report.problems()}"
        assert report.min_angle_deg > 15.0, (
            f"{category} {variant}: sliver triangle {report.min_angle_deg:.1f} deg"
        )


@pytest.mark.parametrize("category", CATEGORIES)
def test_triangles_face_up_and_lie_flat_in_metres(category):
    mesh = make_garment(category, 0)
    assert mesh.vertices.dtype == np.float64 and mesh.vertices.shape[1] == 3
    assert np.all(mesh.vertices[:, 2] == 0.0)
    p = mesh.vertices[mesh.faces]
    normal_z = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])[:, 2]
    assert np.all(normal_z > 0), "consistent counter-clockwise winding seen from above"
    lo, hi = mesh.vertices[:, :2].min(axis=0), mesh.vertices[:, :2].max(axis=0)
    assert np.allclose((lo + hi) / 2, 0.0, atol=1e-9), "bounding box centred at the origin"
    assert np.all(hi - lo < 0.85) and np.all(hi - lo > 0.2), "garment-sized, and inside the 0.9 m view"


@pytest.mark.parametrize("category", CATEGORIES)
def test_at_least_40_distinct_variants_and_a_disjoint_split(category):
    params = [tuple(sorted(make_garment(category, v).params.items())) for v in range(NUM_VARIANTS)]
    assert NUM_VARIANTS >= 40 and len(set(params)) == NUM_VARIANTS
    train, test = variants(category, "train"), variants(category, "test")
    assert set(train).isdisjoint(test) and sorted(train + test) == list(range(NUM_VARIANTS))
    assert len(test) == NUM_VARIANTS // 5 and all(v % 5 == 4 for v in test)
    assert all(garment_split(category, v) == "test" for v in test)
    assert (
        make_garment(category, test[0]).split == "test" and make_garment(category, train[0]).split == "train"
    )


def test_same_instance_every_call_and_callers_cannot_corrupt_it():
    a = make_garment("tshirt", 7)
    a.vertices[:] = 0.0
    b, c = make_garment("tshirt", 7), make_garment("tshirt", 7)
    assert np.array_equal(b.vertices, c.vertices) and np.array_equal(b.faces, c.faces)
    assert b.keypoint_vertices == c.keypoint_vertices and not np.all(b.vertices == 0.0)


@pytest.mark.parametrize("category", CATEGORIES)
def test_every_descriptor_is_bound_to_a_vertex_in_ontology_order(category):
    mesh = make_garment(category, 3)
    assert tuple(mesh.keypoint_vertices) == DESCRIPTORS[category]
    assert len(set(mesh.keypoint_vertices.values())) == len(DESCRIPTORS[category])
    assert all(0 <= i < mesh.num_nodes for i in mesh.keypoint_vertices.values())
    moved = mesh.vertices + np.array([0.1, -0.2, 0.3])
    for name, point in mesh.keypoint_positions(moved).items():
        assert np.allclose(point, mesh.vertices[mesh.keypoint_vertices[name]] + [0.1, -0.2, 0.3])


def _kp(mesh):
    return {name: mesh.vertices[i, :2] for name, i in mesh.keypoint_vertices.items()}


@pytest.mark.parametrize("variant", [0, 4, 21, 49])
def test_tshirt_descriptors_sit_where_their_names_say(variant):
    k = _kp(make_garment("tshirt", variant))
    for side, sign in (("left", -1), ("right", 1)):
        assert sign * k[f"{side} sleeve"][0] > sign * k[f"{side} shoulder"][0] > 0
        assert k[f"{side} shoulder"][1] > k[f"{side} armpit"][1] > k[f"{side} hem"][1]
    assert abs(k["collar"][0]) < 1e-9 and k["collar"][1] > k["center"][1] > k["left hem"][1]
    assert k["collar"][1] > k["left armpit"][1]


@pytest.mark.parametrize("variant", [0, 4, 21, 49])
def test_trousers_and_skirt_descriptors(variant):
    k = _kp(make_garment("trousers", variant))
    assert (
        k["left leg outer"][0]
        < k["left leg inner"][0]
        < 0
        < k["right leg inner"][0]
        < k["right leg outer"][0]
    )
    assert k["left waist"][1] > k["center"][1] > k["crotch"][1] > k["left leg inner"][1]
    k = _kp(make_garment("skirt", variant))
    assert k["left hem"][0] < k["left waist"][0] < 0 < k["right waist"][0] < k["right hem"][0]
    assert k["waist middle"][1] > k["center"][1] > k["hem middle"][1]


def test_towel_corners_and_edge_midpoints():
    k = _kp(make_garment("towel", 12))
    assert np.allclose(k["top left"], -k["bottom right"]) and np.allclose(k["top right"], -k["bottom left"])
    assert k["top left"][0] < 0 < k["top left"][1] and k["bottom right"][0] > 0 > k["bottom right"][1]
    assert np.allclose(k["top middle"], (k["top left"] + k["top right"]) / 2)
    assert np.allclose(k["left middle"], (k["top left"] + k["bottom left"]) / 2)
    assert np.allclose(k["center"], 0.0)


@pytest.mark.parametrize("spacing", [0.02, 0.025, 0.04])
def test_resolution_sets_the_node_spacing(spacing):
    mesh = make_garment("towel", 5, resolution=spacing)
    edges = edge_list(mesh.faces)
    lengths = np.linalg.norm(mesh.vertices[edges[:, 0]] - mesh.vertices[edges[:, 1]], axis=1)
    assert abs(np.median(lengths) / spacing - 1.0) < 0.1
    assert lengths.min() > 0.3 * spacing


def test_symmetric_garments_have_mirror_symmetric_nodes():
    mesh = make_garment("tshirt", 2)
    mirrored = mesh.vertices[:, :2] * [-1.0, 1.0]
    distance = np.linalg.norm(mirrored[:, None, :] - mesh.vertices[None, :, :2], axis=-1).min(axis=1)
    assert distance.max() < 1e-6


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("tshrt", 0), "did you mean 'tshirt'"),
        (("sock", 0), "unknown garment 'sock'"),
        (("towel", NUM_VARIANTS), "out of range"),
        (("towel", -1), "out of range"),
    ],
)
def test_errors_say_what_is_wrong(args, message):
    with pytest.raises(GarmentError, match=message):
        make_garment(*args)


def test_unusable_resolution_and_split_are_errors():
    with pytest.raises(GarmentError, match="resolution"):
        make_garment("towel", 0, resolution=0.001)
    with pytest.raises(GarmentError, match="split"):
        variants("towel", "validation")


def _turned(points: dict, angle: float, mirror: bool = False) -> dict:
    c, s = np.cos(angle), np.sin(angle)
    out = {}
    for name, p in points.items():
        x, y = (-p[0] if mirror else p[0]), p[1]
        out[name] = np.array([c * x - s * y + 0.05, s * x + c * y - 0.02, p[2]])
    return out


def test_towel_names_follow_the_image_whatever_the_pose():
    mesh = make_garment("towel", 8)
    flat = mesh.keypoint_positions(mesh.vertices)
    assert {k: v.tolist() for k, v in named_by_position("towel", flat).items()} == {
        k: v.tolist() for k, v in flat.items()
    }, "canonical pose: names unchanged"
    for angle, mirror in ((np.pi / 2, False), (np.pi, False), (-np.pi / 2 + 0.3, False), (0.2, True)):
        named = named_by_position("towel", _turned(flat, angle, mirror))
        assert tuple(named) == DESCRIPTORS["towel"]
        centre = named["center"][:2]
        assert named["top left"][0] < centre[0] < named["top right"][0]
        assert named["bottom left"][1] < centre[1] < named["top left"][1]
        assert np.allclose(named["top middle"], (named["top left"] + named["top right"]) / 2)
        assert np.allclose(named["left middle"], (named["top left"] + named["bottom left"]) / 2)


def test_a_folded_towel_keeps_its_names():
    """Folded twice (left onto right, then bottom onto top) every corner lies on the top right one: their
    image directions say nothing, so the names of the flat towel are kept; once spread again, the image
    decides."""
    mesh = make_garment("towel", 8)
    flat = mesh.keypoint_positions(mesh.vertices)
    first = towel_renaming(flat)
    folded = {name: np.array(p, dtype=float) for name, p in flat.items()}
    for name in ("top left", "bottom left", "bottom right"):
        folded[name] = folded["top right"] + [0.002, -0.003, 0.006]
    assert corners_stacked(folded) and not corners_stacked(flat)
    assert towel_renaming(folded, first) == first
    turned = _turned(flat, np.pi)
    assert towel_renaming(turned, first)["top left"] == "bottom right"


def test_a_towel_folded_into_a_pile_keeps_its_names():
    """Folded twice, a landscape towel's four corners lay within 3 cm of one another (MuJoCo, variant 29):
    against their own spread the closest two (1 cm) looked apart and the towel was renamed by a quarter
    turn; against the flat towel's diagonal they are stacked, and the names are kept."""
    from clasp_cli.garments.naming import flat_diagonal

    mesh = make_garment("towel", 29)
    flat = mesh.keypoint_positions(mesh.vertices)
    first = towel_renaming(flat)
    piled = dict(flat)
    for name, xy in {"top left": (0.19, 0.12), "top right": (0.181, 0.125), "bottom right": (0.189, 0.1),
                     "bottom left": (0.191, 0.131)}.items():  # fmt: skip
        piled[name] = np.array([*xy, 0.01])
    assert not corners_stacked(piled)  # the farthest corners are no reference on a pile
    assert corners_stacked(piled, flat_diagonal(flat))
    assert towel_renaming(piled, first, flat_diagonal(flat)) == first


def test_other_garments_keep_their_canonical_names_when_turned():
    mesh = make_garment("tshirt", 1)
    turned = _turned(mesh.keypoint_positions(mesh.vertices), np.pi)
    assert named_by_position("tshirt", turned) == turned


@pytest.mark.parametrize(
    ("vertices", "faces", "problem"),
    [
        ([[0, 0], [1, 0], [0, 1], [-1, 0], [0, -1]], [[0, 1, 2], [0, 3, 4]], "non-manifold vertices"),
        ([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1, 2], [0, 3, 2]], "oppositely wound"),
        (
            [[0, 0], [1, 0], [0, 1], [0, -1], [1, 1]],
            [[0, 1, 2], [1, 0, 3], [0, 1, 4]],
            "shared by 3 triangles",
        ),
        ([[0, 0], [1, 0], [0, 1], [5, 5], [6, 5], [5, 6]], [[0, 1, 2], [3, 4, 5]], "2 connected pieces"),
        ([[0, 0], [1, 0], [2, 0], [0, 1]], [[0, 1, 2], [0, 1, 3]], "degenerate"),
    ],
)
def test_the_mesh_checker_catches_defects(vertices, faces, problem):
    report = check_mesh(np.array(vertices, dtype=float), np.array(faces))
    assert any(problem in p for p in report.problems()), report.problems()
