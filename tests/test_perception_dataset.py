"""Dataset writing, resume after interruption, splits, labels, loading, and resumable training."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from tiny_models import tiny_config
from typer.testing import CliRunner

from clasp_cli.cli import app
from clasp_cli.garments.ontology import DESCRIPTORS
from clasp_cli.perception.dataset.generate import GenerateConfig, generate, plan_shards, split_variants
from clasp_cli.perception.dataset.labels import apply_permutation, mirror_permutation, towel_permutation
from clasp_cli.perception.dataset.shards import DatasetError, read_manifest, read_shard

runner = CliRunner()
SMALL = GenerateConfig(
    train_sequences=4, val_sequences=2, test_sequences=2, frames=2, size=64, sequences_per_shard=2, seed=3
)


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp("ds") / "kp"
    generate(root, SMALL)
    return root


def test_shards_manifest_and_splits(dataset) -> None:
    manifest = read_manifest(dataset)
    assert manifest["stats"]["complete"] and len(manifest["shards"]) == 4
    for row in manifest["shards"]:
        assert row["variant"] in split_variants(row["garment"])[row["split"]]
        shard = read_shard(dataset / row["file"])
        k = len(DESCRIPTORS[row["garment"]])
        assert shard["depth"].shape == (2, 2, 64, 64) and shard["depth"].dtype == np.uint16
        assert shard["uv"].shape == (2, 2, k, 2) and shard["visible"].shape == (2, 2, k)
    variants = {s: set() for s in ("train", "val", "test")}
    for category in DESCRIPTORS:
        for split, pool in split_variants(category).items():
            variants[split] |= {(category, v) for v in pool}
    assert not (variants["train"] & variants["val"]) and not (variants["train"] & variants["test"])
    assert not list(dataset.glob("*.tmp")) and not list(dataset.glob(".*.tmp"))


def test_interrupted_generation_resumes_to_the_same_dataset(tmp_path, dataset) -> None:
    root = tmp_path / "kp"

    def stop_after_first(n, made):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate(root, SMALL, progress=stop_after_first)
    assert len(read_manifest(root)["shards"]) == 1
    # A shard half-written by a killed process can only be a temporary file (atomic writes); simulate
    # one, plus a truncated shard from a broken disk, which resume must redo.
    (root / ".shard-00001.npz.abc.tmp").write_bytes(b"partial")
    good = (dataset / "shard-00002.npz").read_bytes()
    (root / "shard-00002.npz").write_bytes(good[: len(good) // 3])
    with pytest.raises(DatasetError, match="--resume"):
        generate(root, SMALL)
    with pytest.raises(DatasetError, match="other settings"):
        generate(root, GenerateConfig(**(SMALL.__dict__ | {"seed": 4})), resume=True)
    stats = generate(root, SMALL, resume=True)
    assert stats["made"] == 6
    assert read_manifest(root)["stats"]["complete"]
    for spec in plan_shards(SMALL):  # deterministic: identical to the uninterrupted run
        a, b = read_shard(root / spec.file), read_shard(dataset / spec.file)
        assert np.array_equal(a["depth"], b["depth"]) and np.array_equal(a["uv"], b["uv"])


def test_a_shard_with_a_corrupt_member_does_not_count_as_complete(tmp_path, dataset) -> None:
    import zipfile

    from clasp_cli.perception.dataset.shards import shard_is_complete

    spec = plan_shards(SMALL)[0]
    assert shard_is_complete(dataset, spec)
    root = tmp_path / "kp"
    root.mkdir()
    data = bytearray((dataset / spec.file).read_bytes())
    with zipfile.ZipFile(dataset / spec.file) as src:
        uv = src.getinfo("uv.npy")
    start = uv.header_offset + 30 + len(uv.filename) + len(uv.extra)  # past the local file header
    for i in range(start + uv.compress_size // 2, start + uv.compress_size // 2 + 8):
        data[i] ^= 0xFF  # uv's stored bytes damaged: the other members still read
    (root / spec.file).write_bytes(bytes(data))
    assert not shard_is_complete(root, spec)
    with zipfile.ZipFile(dataset / spec.file) as src, zipfile.ZipFile(root / spec.file, "w") as dst:
        for item in src.infolist():  # a member missing
            if item.filename != "visible.npy":
                dst.writestr(item, src.read(item))
    assert not shard_is_complete(root, spec)


def test_towel_labels_follow_image_position() -> None:
    names = DESCRIPTORS["towel"]
    canonical = {
        "top left": (-1, 1),
        "top right": (1, 1),
        "bottom left": (-1, -1),
        "bottom right": (1, -1),
        "top middle": (0, 1),
        "bottom middle": (0, -1),
        "left middle": (-1, 0),
        "right middle": (1, 0),
        "center": (0, 0),
    }
    xy = np.array([canonical[n] for n in names], float) * [0.3, 0.2]
    assert np.array_equal(towel_permutation(xy), np.arange(9))
    turned = xy @ np.array([[0.0, 1.0], [-1.0, 0.0]])  # 90 degrees counter-clockwise: (x, y) -> (-y, x)
    perm = towel_permutation(turned)
    relabelled = apply_permutation(turned, perm)
    for i, name in enumerate(names):
        direction = np.sign(np.round(relabelled[i], 6))
        assert tuple(direction) == canonical[name], name


def test_mirroring_swaps_left_and_right() -> None:
    names = DESCRIPTORS["tshirt"]
    perm = mirror_permutation("tshirt")
    assert names[perm[names.index("left sleeve")]] == "right sleeve"
    assert names[perm[names.index("collar")]] == "collar"
    assert np.array_equal(perm[perm], np.arange(len(names)))


def test_loader_lays_out_channels(dataset) -> None:
    from clasp_cli.perception.channels import channel_layout, num_channels
    from clasp_cli.perception.dataset.loader import load_split

    store = load_split(dataset, "train")
    assert store.inputs.shape == (4, 2, 64, 64) and store.uv.shape[2] == num_channels()
    layout = channel_layout()
    for i, category in enumerate(store.category):
        name = list(DESCRIPTORS)[int(category)]
        outside = np.ones(num_channels(), bool)
        outside[layout[name]] = False
        assert not store.in_image[i][:, outside].any()
        assert store.in_image[i][:, layout[name]].any()
    assert (dataset / "cache-train.npz").is_file()
    again = load_split(dataset, "train")
    assert np.array_equal(again.inputs, store.inputs)


def _tiny_model():
    return tiny_config(image_size=64, patch_size=16, max_frames=2)


def test_training_resumes_bit_for_bit_and_fine_tunes_from_mae(dataset, tmp_path) -> None:
    from clasp_cli.perception.checkpoint import load_checkpoint
    from clasp_cli.perception.dataset.loader import load_split
    from clasp_cli.perception.train.config import TrainConfig
    from clasp_cli.perception.train.loop import TrainingError, train

    torch.set_num_threads(1)
    store = load_split(dataset, "train")
    cfg = TrainConfig(stage="pretrain", steps=4, batch_size=2, save_every=1)
    train(cfg, _tiny_model(), store, tmp_path / "straight")
    train(TrainConfig(**(cfg.__dict__ | {"steps": 2})), _tiny_model(), store, tmp_path / "split")
    with pytest.raises(TrainingError, match="--resume"):
        train(cfg, _tiny_model(), store, tmp_path / "split")
    summary = train(cfg, _tiny_model(), store, tmp_path / "split", resume=True)
    assert summary["step"] == 4 and summary["finished"]
    a = load_checkpoint(tmp_path / "straight" / "mae.pt")["state_dict"]
    b = load_checkpoint(tmp_path / "split" / "mae.pt")["state_dict"]
    assert all(torch.equal(a[k], b[k]) for k in a)
    with pytest.raises(TrainingError, match="other settings"):
        train(
            TrainConfig(**(cfg.__dict__ | {"mask_ratio": 0.5})),
            _tiny_model(),
            store,
            tmp_path / "split",
            resume=True,
        )

    val = load_split(dataset, "val")
    kcfg = TrainConfig(stage="keypoints", steps=2, batch_size=2, frames=1, eval_every=2, eval_frames=4)
    summary = train(
        kcfg, _tiny_model(), store, tmp_path / "kp", init=tmp_path / "straight" / "mae.pt", val_store=val
    )
    assert summary["val"]["count"] > 0 and summary["init"]["path"].endswith("mae.pt")
    kp = load_checkpoint(tmp_path / "kp" / "keypoints.pt", kind="keypoints")
    assert torch.equal(
        kp["state_dict"]["encoder.patch_embed.weight"].half().float(),
        kp["state_dict"]["encoder.patch_embed.weight"],
    )  # shipped weights are fp16
    lines = [json.loads(x) for x in (tmp_path / "kp" / "log.jsonl").read_text().splitlines()]
    assert lines[-1]["step"] == 2 and "val" in lines[-1]


def test_cli_show_train_and_eval(dataset, tmp_path) -> None:
    png = tmp_path / "seq.png"
    result = runner.invoke(app, ["dataset", "show", str(dataset), "--index", "1", "-o", str(png)])
    assert result.exit_code == 0, result.output
    import cv2

    assert cv2.imread(str(png)).shape == (128, 256 + 58, 3)  # two 64 px frames at 2x, the colour bar
    assert runner.invoke(app, ["dataset", "show", str(dataset), "--index", "99"]).exit_code == 1
    assert runner.invoke(app, ["dataset", "show", str(tmp_path)]).exit_code == 1
    small = ["--patch-size", "16", "--dim", "16", "--depth", "1", "--heads", "2", "--batch-size", "2"]
    result = runner.invoke(
        app,
        [
            "train",
            "keypoints",
            "--data",
            str(dataset),
            "--out",
            str(tmp_path / "k"),
            "--steps",
            "1",
            "--eval-every",
            "1",
            "--orientation-weight",
            "0.5",
            *small,
        ],
    )
    assert result.exit_code == 0, result.output
    from clasp_cli.perception.checkpoint import load_checkpoint

    trained = load_checkpoint(tmp_path / "k" / "keypoints.pt", kind="keypoints")
    assert trained["config"].orientation_head and "orientation.1.weight" in trained["state_dict"]
    out = tmp_path / "metrics.json"
    result = runner.invoke(
        app,
        [
            "eval",
            "keypoints",
            "--data",
            str(dataset),
            "--checkpoint",
            str(tmp_path / "k" / "keypoints.pt"),
            "--json-out",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    assert "overall" in result.stdout and json.loads(out.read_text())["metrics"]["overall"]["count"] > 0


def test_pose_prior_keeps_old_datasets_and_bounds_upright_yaw() -> None:
    from clasp_cli.perception.dataset.generate import sample_yaw

    a, b = np.random.default_rng(7), np.random.default_rng(7)
    assert sample_yaw(a, 0.0, 25.0) == b.uniform(0.0, 2.0 * np.pi)  # share 0: the same single draw
    rng = np.random.default_rng(0)
    upright = np.degrees([sample_yaw(rng, 1.0, 25.0) for _ in range(200)])
    assert np.abs(upright).max() <= 25.0 and upright.std() > 10.0
    mixed = np.degrees([sample_yaw(rng, 0.5, 10.0) for _ in range(400)]) % 360.0
    near = np.minimum(mixed, 360.0 - mixed) <= 10.0
    assert 0.45 < near.mean() < 0.65  # half upright, plus the uniform draws that land near 0


def test_physics_rollouts_are_rendered_like_any_sequence_and_reproduce(tmp_path) -> None:
    config = GenerateConfig(
        train_sequences=2,
        val_sequences=0,
        test_sequences=0,
        frames=3,
        size=64,
        sequences_per_shard=2,
        seed=5,
        categories=("towel",),
        physics_share=1.0,
    )
    generate(tmp_path / "a", config)
    generate(tmp_path / "b", config)
    a, b = read_shard(tmp_path / "a" / "shard-00000.npz"), read_shard(tmp_path / "b" / "shard-00000.npz")
    assert list(a["program"]) == ["physics", "physics"]
    assert np.array_equal(a["depth"], b["depth"]) and np.array_equal(a["uv"], b["uv"])
    # Both sequences re-render one rollout under their own pose: same state, different images.
    assert not np.array_equal(a["depth"][0], a["depth"][1])
    # The crumpled pile stands well above a flat cloth (3 mm) somewhere in the first frame.
    heights = a["table_depth"] * 1000.0 - a["depth"][:, 0].astype(float)
    assert heights[a["depth"][:, 0] > 0].max() > 20.0
    assert a["visible"].any() and ((a["uv"] >= -1) & (a["uv"] <= 64)).all()
