"""COCO keypoints in and out: a round trip keeps every labelled keypoint, a malformed file names its bad
field, and `clasp eval keypoints --coco` scores the detector on labelled frames of one's own."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from clasp_cli.cli import app
from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.garments.ontology import CATEGORIES, DESCRIPTORS
from clasp_cli.perception.coco import CocoError, categories, keypoint_sets, load_coco, skeleton, to_coco


def test_a_round_trip_keeps_labelled_keypoints_and_their_visibility(tmp_path):
    truth = KeypointSet(
        garment="tshirt",
        image_size=(224, 224),
        keypoints={
            "collar": Keypoint(u=110.5, v=40.25, visible=True),
            "left sleeve": Keypoint(u=30.0, v=80.0, visible=False),
        },  # fmt: skip
    )
    path = tmp_path / "labels.json"
    path.write_text(json.dumps(to_coco([("frame.npy", truth)])))
    ((image, back, annotation),) = keypoint_sets(load_coco(path))
    assert image.file_name == "frame.npy" and annotation.num_keypoints == 2
    assert back.garment == "tshirt" and set(back.keypoints) == {
        "collar",
        "left sleeve",
    }  # unlabelled left out
    assert back.keypoints["collar"].u == 110.5 and not back.keypoints["left sleeve"].visible


def test_each_garment_is_a_category_with_its_descriptors_and_outline_skeleton():
    cats = {c["name"]: c for c in categories()}
    assert list(cats) == list(CATEGORIES)
    for garment, cat in cats.items():
        assert cat["keypoints"] == list(DESCRIPTORS[garment])
        assert all(1 <= i <= len(cat["keypoints"]) for edge in cat["skeleton"] for i in edge)
    assert ("left sleeve", "left shoulder") in skeleton("tshirt")


def test_a_malformed_file_names_the_field(tmp_path):
    data = to_coco([("f.npy", KeypointSet(garment="towel", image_size=(8, 8)))])
    data["annotations"][0]["keypoints"] = [1, 2]
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(CocoError, match="annotations.0"):
        load_coco(path)
    path.write_text("{\n  nope")
    with pytest.raises(CocoError, match=r"bad.json:2:"):
        load_coco(path)


def test_detect_writes_coco_and_eval_scores_labelled_frames(tmp_path):
    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.render import project_keypoints, render_depth

    camera = Camera.top_down()
    frames = []
    for variant in (4, 9):  # test instances
        mesh = make_garment("towel", variant)
        vertices = mesh.vertices.copy()
        vertices[:, 2] = 0.003
        depth = render_depth(camera, vertices, mesh.faces).astype(np.float32)
        np.save(tmp_path / f"towel{variant}.npy", depth)
        frames.append(
            (f"towel{variant}.npy", project_keypoints(camera, depth, mesh.keypoint_positions(vertices), mesh))
        )
    labels = tmp_path / "labels.json"
    labels.write_text(json.dumps(to_coco(frames)))
    runner = CliRunner()
    detected = runner.invoke(
        app, ["detect", str(tmp_path / "towel4.npy"), "--garment", "towel", "--format", "coco"]
    )
    assert detected.exit_code == 0, detected.output
    found = json.loads(detected.stdout)
    towel = next(c["id"] for c in found["categories"] if c["name"] == "towel")
    assert found["annotations"][0]["score"] > 0 and found["annotations"][0]["category_id"] == towel
    scored = runner.invoke(app, ["eval", "keypoints", "--coco", str(labels), "--json"])
    assert scored.exit_code == 0, scored.output
    metrics = json.loads(scored.stdout)["metrics"]
    assert metrics["towel"]["count"] == 18 and metrics["towel"]["akd"] < 10  # px, 9 visible keypoints x 2
    assert runner.invoke(app, ["eval", "keypoints"]).exit_code == 2  # neither --data nor --coco
