"""`clasp sim render`: files written, byte-identical on repeat, clear errors with exit code 1."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from clasp_cli.cli import app
from clasp_cli.dsl.keypoints import KeypointSet

runner = CliRunner()


def _render(tmp_path, name: str, *args: str):
    out = tmp_path / name
    result = runner.invoke(
        app,
        [
            "sim",
            "render",
            *args,
            "-o",
            str(out / "f.png"),
            "--npy",
            str(out / "d.npy"),
            "--keypoints-out",
            str(out / "k.json"),
        ],
    )
    return result, out


def test_render_writes_picture_depth_and_keypoints_byte_identically(tmp_path):
    args = ("--garment", "towel", "--variant", "3", "--state", "rotated", "--seed", "7", "--resolution", "4")
    first, a = _render(tmp_path, "a", *args)
    second, b = _render(tmp_path, "b", *args)
    assert first.exit_code == 0, first.output
    assert second.exit_code == 0
    for name in ("f.png", "d.npy", "k.json"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    assert (a / "f.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    depth = np.load(a / "d.npy")
    assert depth.dtype == np.float32 and depth.shape == (224, 224)
    assert depth.max() == pytest.approx(1.2) and depth.min() < 1.2 - 0.002
    keypoints = KeypointSet.load(a / "k.json")
    assert keypoints.garment == "towel" and len(keypoints.keypoints) == 9
    assert "towel variant 3 (train), rotated" in " ".join(first.output.split())


def test_render_json_prints_only_json(tmp_path):
    import json

    result = runner.invoke(app, ["sim", "render", "--garment", "towel", "--resolution", "4", "-o",
                                 str(tmp_path / "f.png"), "--json"])  # fmt: skip
    assert result.exit_code == 0, result.output
    shown = json.loads(result.stdout)
    assert shown["picture"].endswith("f.png") and shown["keypoints"]["garment"] == "towel"


def test_other_seeds_give_other_pictures(tmp_path):
    _, a = _render(
        tmp_path, "a", "--garment", "towel", "--state", "rotated", "--seed", "1", "--resolution", "4"
    )
    _, b = _render(
        tmp_path, "b", "--garment", "towel", "--state", "rotated", "--seed", "2", "--resolution", "4"
    )
    assert (a / "d.npy").read_bytes() != (b / "d.npy").read_bytes()


def test_flat_tshirt_keypoints_follow_the_image_convention(tmp_path):
    result, out = _render(tmp_path, "t", "--garment", "T-shirt", "--variant", "4", "--size", "112")
    assert result.exit_code == 0, result.output
    data = json.loads((out / "k.json").read_text())
    k = data["keypoints"]
    assert data["image_size"] == [112, 112]
    assert k["left sleeve"]["u"] < k["collar"]["u"] < k["right sleeve"]["u"]
    assert k["collar"]["v"] < k["center"]["v"] and all(p["visible"] for p in k.values())
    assert "(test)" in result.output


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--garment", "tshrt"], "did you mean 'tshirt'"),
        (["--garment", "sock"], "unknown garment 'sock'"),
        (["--garment", "towel", "--variant", "50"], "out of range: use 0 to 49"),
        (["--garment", "towel", "--state", "folded"], "is not one of 'flat', 'rotated', 'crumpled'"),
        (["--garment", "towel", "--resolution", "0.1"], "resolution"),
        (["--garment", "towel", "--size", "8"], "--size"),
    ],
)
def test_bad_arguments_exit_2_with_a_message_and_no_traceback(tmp_path, args, message):
    """What was typed is wrong: the usage code, as every command answers a bad option value."""
    result = runner.invoke(app, ["sim", "render", *args, "-o", str(tmp_path / "x.png")])
    assert result.exit_code == 2
    said = " ".join(result.output.replace("│", " ").split())  # rich wraps the error box's lines
    assert message in said and "Traceback" not in said
    assert not (tmp_path / "x.png").exists()


def test_help_has_examples():
    result = runner.invoke(app, ["sim", "render", "--help"])
    assert result.exit_code == 0 and "clasp sim render --garment tshirt" in result.output
