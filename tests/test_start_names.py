"""A task's keypoint names mean what the robot saw at the start: a turned towel's corners are renamed by
where they lie (garments/naming.py), and the success criterion must fold the corner the plan was told."""

from __future__ import annotations

import numpy as np
from loop_scene import towel
from test_loop import FOLD, _run

from clasp_cli import evaluation
from clasp_cli.garments import make_garment


def test_a_turned_towels_scene_says_which_name_each_corner_goes_by(make_scene):
    mesh = make_garment("towel", 3)
    renamed = 0
    for seed in range(6):
        with make_scene(None, mesh, "rotated", seed=seed) as scene:
            names = scene.keypoint_names()
            now = scene.keypoints_3d()
            bound = mesh.keypoint_positions(scene.node_positions())
            for name, position in bound.items():  # the mesh vertex of `name` goes by names[name] now
                assert np.allclose(now[names[name]], position)
            renamed += any(k != v for k, v in names.items())
    assert renamed, "some yaw turns a corner out of its canonical name"


def test_other_garments_keep_their_names(make_scene):
    with make_scene(None, make_garment("tshirt", 3), "rotated", seed=1) as scene:
        assert all(k == v for k, v in scene.keypoint_names().items())


def test_the_criterion_reads_the_flat_keypoints_under_the_names_of_the_start(monkeypatch):
    scene = towel()
    turned = {"top left": "top right", "top right": "bottom right", "bottom right": "bottom left",
              "bottom left": "top left"}  # fmt: skip
    scene.keypoint_names = lambda: {n: turned.get(n, n) for n in scene.keypoints}
    seen = {}
    original = evaluation.evaluate

    def spy(task, nodes, flat, flat_keypoints, box_floor_z=0.0):
        seen.update(flat_keypoints)
        return original(task, nodes, flat, flat_keypoints, box_floor_z)

    monkeypatch.setattr(evaluation, "evaluate", spy)
    _run("fold-towel", scene, FOLD)
    mesh = scene.garment
    for bound, name in turned.items():  # the vertex bound to `bound` is judged as `name`
        assert seen[name][0] == mesh.vertices[mesh.keypoint_vertices[bound]][0]
