"""Depth pre-processing, the Detector and `clasp detect`, with hand-made depth images and a tiny
(untrained) checkpoint: shapes, coordinate mapping and every kind of bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
from tiny_models import tiny_config
from typer.testing import CliRunner

from clasp_cli.cli import app
from clasp_cli.perception.checkpoint import save_checkpoint
from clasp_cli.perception.model import KeypointModel
from clasp_cli.perception.preprocess import DepthError, fit_table_plane, prepare_depth, validate_depth

runner = CliRunner()
TINY = tiny_config(image_size=64, patch_size=16, max_frames=1)


def scene(height: int = 224, width: int = 224, garment: float = 0.02, tilt: float = 0.0) -> np.ndarray:
    """A table at 1.2 m (optionally tilted) with a raised rectangle (the 'garment')."""
    vs, us = np.mgrid[0:height, 0:width].astype(float)
    depth = 1.2 + tilt * (us - width / 2) / width
    box = (slice(height // 4, height // 2), slice(width // 3, 2 * width // 3))
    depth[box] -= garment
    return depth


@pytest.fixture
def checkpoint(tmp_path):
    import torch

    torch.manual_seed(0)
    path = tmp_path / "tiny.pt"
    save_checkpoint(
        path, "keypoints", TINY, KeypointModel(TINY).state_dict(), {"metres_per_pixel": None}, half=True
    )
    return path


def test_table_plane_and_mask_of_a_tilted_scene() -> None:
    depth = scene(tilt=0.05)
    prepared = prepare_depth(depth)
    expected = np.zeros((224, 224), bool)
    expected[56:112, 74:149] = True
    assert (prepared.mask ^ expected).sum() < 0.02 * expected.sum()
    assert abs(float(prepared.height[80, 100]) - 0.02) < 1e-3
    assert prepared.input[0, 0] == 0 and prepared.input[80, 100] == pytest.approx(0.7, abs=0.01)


def test_ransac_prefers_the_table_under_a_large_flat_garment() -> None:
    rng = np.random.default_rng(0)
    # A cloth lying flat rests 3 mm high; with 1 mm noise a 5 mm layer is still told from the table.
    for lift, noise in ((0.005, 0.0), (0.003, 0.0005), (0.005, 0.001)):
        depth = np.full((100, 100), 1.2)
        depth[5:95, 5:95] -= lift  # a flat garment covering 81% of the view
        depth += rng.normal(0.0, noise, depth.shape)
        plane = fit_table_plane(depth)
        assert 1.0 / plane[2] == pytest.approx(1.2, abs=5e-4)


def test_missing_pixels_are_filled_and_do_not_become_garment() -> None:
    depth = scene()
    rng = np.random.default_rng(0)
    holes = rng.random(depth.shape) < 0.05
    depth[holes] = 0.0
    prepared = prepare_depth(depth)
    assert prepared.mask[0:40].sum() == 0  # holes on the table stay table
    assert prepared.mask[60:108, 80:145].all()  # holes in the garment are filled


def test_crop_of_a_non_square_image_maps_back() -> None:
    depth = scene(300, 400)
    prepared = prepare_depth(depth, size=224)
    t = prepared.transform
    assert (t.x0, t.y0) == (50.0, 0.0) and t.scale == pytest.approx(224 / 300)
    uv = np.array([[10.0, 20.0]])
    assert np.allclose(t.to_model(t.to_source(uv)), uv)
    fx, fy, cx, cy = t.intrinsics(400.0, 400.0, 199.5, 149.5)
    assert fx == pytest.approx(400 * 224 / 300) and cx == pytest.approx(111.5) and cy == pytest.approx(111.5)


@pytest.mark.parametrize(
    "depth, message",
    [
        (np.full((64, 64), np.nan), "NaN"),
        (np.zeros((64, 64)), "all zeros"),
        (np.ones((2, 64, 64)), "2-D"),
        (np.full((64, 64), 1200.0), "millimetres"),
        (np.full((64, 64), -1.0), "negative"),
        (np.full((8, 8), 1.0), "too small"),
        (np.array([["a"] * 64] * 64), "numeric"),
    ],
)
def test_bad_depth_is_refused(depth, message) -> None:
    with pytest.raises(DepthError, match=message):
        validate_depth(depth)


def test_no_garment_is_refused() -> None:
    with pytest.raises(DepthError, match="no garment"):
        prepare_depth(np.full((224, 224), 1.2))


def test_detector_returns_keypoints_in_source_pixels(checkpoint) -> None:
    from clasp_cli.perception.detector import Detector

    detector = Detector.load(checkpoint)
    result = detector.detect(scene(300, 400), "T-shirt")
    assert result.garment == "tshirt" and result.image_size == (400, 300)
    assert len(result.keypoints) == 10
    for kp in result.keypoints.values():
        assert 50 - 0.5 <= kp.u <= 350 + 0.5 and -0.5 <= kp.v <= 300 and 0 <= kp.score <= 1
    with pytest.raises(ValueError, match="unknown garment"):
        detector.detect(scene(), "sock")


def test_cli_detect_json_overlay_and_png_input(checkpoint, tmp_path) -> None:
    import cv2

    npy = tmp_path / "d.npy"
    np.save(npy, scene().astype(np.float32))
    out = tmp_path / "overlay.png"
    result = runner.invoke(
        app,
        ["detect", str(npy), "--garment", "towel", "--checkpoint", str(checkpoint), "--json", "-o", str(out)],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["garment"] == "towel" and len(data["keypoints"]) == 9
    assert cv2.imread(str(out)).shape[2] == 3
    png = tmp_path / "d.png"
    cv2.imwrite(str(png), np.round(scene(120, 160) * 1000).astype(np.uint16))
    wide = {"COLUMNS": "200"}  # the table's caption on one line
    argv = ["detect", str(png), "-g", "skirt"]
    result = runner.invoke(app, [*argv, "--checkpoint", str(checkpoint)], env=wide)
    assert result.exit_code == 0, result.output
    assert "waist middle" in result.stdout
    assert "score: the heatmap peak (no calibration beside the checkpoint" in result.stdout
    shipped = runner.invoke(app, argv, env=wide)  # the shipped checkpoint is calibrated: it says so
    assert "score: the probability that the keypoint lies within 8 px" in shipped.stdout, shipped.output


def test_cli_detect_bad_inputs_exit_1(checkpoint, tmp_path) -> None:
    import cv2

    def run(path, *extra):
        return runner.invoke(app, ["detect", str(path), "--checkpoint", str(checkpoint), *extra])

    text = tmp_path / "notes.png"
    text.write_text("not an image")
    eight_bit = tmp_path / "rgb.png"
    cv2.imwrite(str(eight_bit), np.zeros((64, 64, 3), np.uint8))
    cases = {
        text: "not a readable PNG",
        eight_bit: "16-bit",
        tmp_path / "zeros.npy": "all zeros",
        tmp_path / "nan.npy": "NaN",
        tmp_path / "table.npy": "no garment",
        tmp_path / "bool.npy": "float",
        tmp_path / "depth.txt": "expected a .npy",
        tmp_path / "huge.npy": "more than a depth frame",
        tmp_path / "huge.png": "more than a depth frame",
        tmp_path / "cube.npy": "2-D array",
    }
    # headers claiming huge images: refused from the header, nothing allocated
    with open(tmp_path / "huge.npy", "wb") as f:
        np.lib.format.write_array_header_1_0(
            f, {"descr": "<f4", "fortran_order": False, "shape": (200000, 200000)}
        )
    import struct
    import zlib

    ihdr = struct.pack(">IIBBBBB", 25000, 25000, 16, 0, 0, 0, 0)
    chunk = struct.pack(">I", len(ihdr)) + b"IHDR" + ihdr + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr))
    (tmp_path / "huge.png").write_bytes(b"\x89PNG\r\n\x1a\n" + chunk)
    np.save(tmp_path / "cube.npy", np.ones((4, 4, 4), np.float32))
    np.save(tmp_path / "zeros.npy", np.zeros((64, 64), np.float32))
    np.save(tmp_path / "nan.npy", np.full((64, 64), np.nan, np.float32))
    np.save(tmp_path / "table.npy", np.full((64, 64), 1.2, np.float32))
    np.save(tmp_path / "bool.npy", np.ones((64, 64), bool))
    (tmp_path / "depth.txt").write_text("1 2 3")
    for path, message in cases.items():
        result = run(path)
        assert result.exit_code == 1, (path, result.output)
        assert message in result.output, (path, result.output)
        assert "Traceback" not in result.output
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(checkpoint.read_bytes()[:1000])
    np.save(tmp_path / "ok.npy", scene().astype(np.float32))
    result = runner.invoke(app, ["detect", str(tmp_path / "ok.npy"), "--checkpoint", str(corrupt)])
    assert result.exit_code == 1 and "corrupt or truncated" in result.output
    assert run(tmp_path / "ok.npy", "--garment", "sockk").exit_code == 2
    assert run(tmp_path / "missing.npy").exit_code == 2


def test_the_model_observer_sees_no_keypoint_when_nothing_lies_on_the_table():
    """A garment on the hanger (or in the box) leaves the table bare: no keypoint seen, not a crash."""
    from types import SimpleNamespace

    from clasp_cli.observation import ModelObserver
    from clasp_cli.sim.camera import Camera

    scene = SimpleNamespace(
        observe=lambda: np.full((224, 224), 1.2, np.float32),
        garment=SimpleNamespace(category="tshirt"),
        camera=Camera.top_down(),
    )
    observation = ModelObserver().observe(scene)
    assert observation.keypoints.visible_names() == [] and observation.points == {}
    assert len(observation.keypoints.keypoints) == 10
