"""Perception building blocks: heatmap targets and decoding, metrics, masking, checkpoints."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from tiny_models import tiny_config

from clasp_cli.garments.ontology import DESCRIPTORS
from clasp_cli.perception.channels import num_channels
from clasp_cli.perception.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from clasp_cli.perception.heatmaps import (
    decode_heatmaps,
    gaussian_targets,
    heatmap_to_image,
    image_to_heatmap,
    peak_weighted_mse,
)
from clasp_cli.perception.metrics import KeypointErrors, summarise
from clasp_cli.perception.model import KeypointModel, MaskedAutoencoder, ModelConfig, random_masking

TINY = tiny_config(image_size=32, patch_size=8, max_frames=2)


@pytest.mark.parametrize("sigma", [1.0, 1.5, 2.5])
def test_heatmap_round_trip_is_sub_pixel(sigma: float) -> None:
    rng = np.random.default_rng(0)
    uv = torch.tensor(rng.uniform(8, 216, size=(3, 5, 2)))
    xy = image_to_heatmap(uv, 4.0)
    decoded, peak = decode_heatmaps(gaussian_targets(xy, (56, 56), sigma))
    error = (heatmap_to_image(decoded, 4.0) - uv).abs().max()
    assert error < 0.05, error  # pixels at 224, where one heatmap cell is 4 pixels
    assert torch.all(peak > 0.8)


def test_decoding_refines_beyond_the_argmax_cell() -> None:
    xy = torch.tensor([[[10.3, 20.7]]])
    decoded, _ = decode_heatmaps(gaussian_targets(xy, (32, 32), 1.5))
    assert torch.allclose(decoded, xy, atol=0.01)
    noisy = gaussian_targets(xy, (32, 32), 1.5) + 0.01 * torch.randn(
        1, 1, 32, 32, generator=torch.Generator().manual_seed(1)
    )
    decoded, _ = decode_heatmaps(noisy)
    assert (decoded - xy).abs().max() < 0.25  # still far better than the 0.5-cell argmax error


def test_coordinate_conversions_are_inverse() -> None:
    uv = torch.tensor([[0.0, 0.0], [223.0, 111.5]])
    assert torch.allclose(heatmap_to_image(image_to_heatmap(uv, 4.0), 4.0), uv)
    assert torch.allclose(image_to_heatmap(torch.tensor([1.5, 1.5]), 4.0), torch.tensor([0.0, 0.0]))


def test_peak_weighted_loss_ignores_unsupervised_channels_and_weights_peaks() -> None:
    target = gaussian_targets(torch.tensor([[[8.0, 8.0], [3.0, 3.0]]]), (16, 16), 1.5)
    pred = torch.zeros_like(target)
    only_first = peak_weighted_mse(pred, target, torch.tensor([[1.0, 0.0]]))
    pred_bad_second = pred.clone()
    pred_bad_second[0, 1] = 5.0
    assert peak_weighted_mse(pred_bad_second, target, torch.tensor([[1.0, 0.0]])) == only_first
    plain = peak_weighted_mse(pred, target, torch.tensor([[1.0, 0.0]]), peak_weight=0.0)
    assert only_first > 5 * plain


def test_metrics_on_hand_made_cases() -> None:
    errors = KeypointErrors()
    true = np.array([[10.0, 10.0], [50.0, 50.0], [100.0, 100.0], [0.0, 0.0]])
    pred = true + np.array([[1.0, 0.0], [3.0, 4.0], [0.0, 9.0], [100.0, 0.0]])  # 1, 5, 9, 100 px
    errors.add("towel", pred, true, np.array([True, True, True, False]))  # the 100-px miss is occluded
    errors.add("skirt", np.array([[0.0, 2.0]]), np.array([[0.0, 0.0]]), np.array([True]))  # 2 px
    rows = errors.summary()
    assert rows["towel"]["akd"] == pytest.approx(5.0)
    assert rows["towel"]["ap8"] == pytest.approx(200 / 3)
    assert rows["towel"]["ap4"] == pytest.approx(100 / 3)
    assert rows["towel"]["ap2"] == pytest.approx(100 / 3)
    assert rows["overall"]["akd"] == pytest.approx(17 / 4)
    assert rows["overall"]["ap2"] == pytest.approx(50.0)  # 1 px and exactly 2 px both count
    assert rows["overall"]["count"] == 4
    assert np.isnan(summarise(np.zeros(0))["akd"])


def test_any_name_error_separates_naming_from_placing() -> None:
    errors = KeypointErrors()
    true = np.array([[[10.0, 10.0], [90.0, 10.0], [50.0, 80.0]]])  # left, right, middle
    pred = np.array([[[91.0, 10.0], [10.0, 12.0], [50.0, 60.0]]])  # left/right swapped, middle 20 px off
    errors.add("towel", pred, true, np.array([[True, True, True]]))
    row = errors.summary()["towel"]
    assert row["akd"] == pytest.approx((81.0 + 80.0249 + 20.0) / 3, abs=1e-3)
    assert row["akd_any_name"] == pytest.approx((1.0 + 2.0 + 20.0) / 3)
    assert row["ap8_any_name"] == pytest.approx(200 / 3)
    hidden = KeypointErrors()  # an occluded ground-truth keypoint is no match for anyone
    hidden.add("towel", pred, true, np.array([[True, False, True]]))
    assert hidden.summary()["towel"]["akd_any_name"] == pytest.approx((81.0 + 20.0) / 2)


def test_random_masking_keeps_the_ratio_and_is_seeded() -> None:
    keep, mask = random_masking(4, 100, 0.75, torch.Generator().manual_seed(0))
    assert keep.shape == (4, 25) and mask.sum(1).tolist() == [75] * 4
    assert not mask.gather(1, keep).any()
    again, _ = random_masking(4, 100, 0.75, torch.Generator().manual_seed(0))
    assert torch.equal(keep, again)
    assert random_masking(1, 10, 0.9)[0].shape == (1, 1)
    with pytest.raises(ValueError):
        random_masking(1, 10, 1.0)


def test_mae_encoder_sees_only_unmasked_patches() -> None:
    torch.manual_seed(0)
    mae = MaskedAutoencoder(TINY).eval()
    clip = torch.rand(2, 2, 32, 32)
    keep, mask = random_masking(2, 32, 0.75, torch.Generator().manual_seed(3))
    seen = []
    hook = mae.encoder.blocks[0].register_forward_pre_hook(lambda m, args: seen.append(args[0].shape[1]))
    latent = mae.encoder(clip, keep)
    hook.remove()
    assert seen == [8] and latent.shape == (2, 8, 16)
    # Changing the masked patches' pixels leaves the encoding of the kept ones unchanged.
    patches = mae.encoder.patchify(clip)
    changed = patches.clone()
    changed[mask] = 99.0
    clip2 = changed.reshape(2, 2, 4, 4, 8, 8).permute(0, 1, 2, 4, 3, 5).reshape(2, 2, 32, 32)
    assert torch.allclose(mae.encoder(clip2, keep), latent, atol=1e-6)
    loss, pred, mask_out = mae(clip, 0.5, torch.Generator().manual_seed(0))
    assert pred.shape == (2, 32, 64) and mask_out.sum() == 32 and torch.isfinite(loss)


def test_mae_loss_counts_masked_patches_only() -> None:
    torch.manual_seed(0)
    mae = MaskedAutoencoder(TINY)
    clip = torch.rand(1, 2, 32, 32)
    loss, pred, mask = mae(clip, 0.75, torch.Generator().manual_seed(5))
    target = mae.encoder.patchify(clip)
    target = (target - target.mean(-1, keepdim=True)) / (target.var(-1, keepdim=True) + 1e-6).sqrt()
    per_patch = ((pred - target) ** 2).mean(-1)
    assert torch.allclose(loss, per_patch[mask].mean(), atol=1e-5)


def test_keypoint_model_shapes() -> None:
    heat, vis = KeypointModel(TINY)(torch.rand(3, 1, 32, 32))
    assert heat.shape == vis.shape == (3, num_channels(), 16, 16)


def test_checkpoint_round_trip_and_errors(tmp_path) -> None:
    model = KeypointModel(TINY)
    path = tmp_path / "k.pt"
    save_checkpoint(path, "keypoints", TINY, model.state_dict(), {"note": "x"}, half=True)
    payload = load_checkpoint(path, kind="keypoints")
    assert payload["config"] == TINY and payload["meta"]["note"] == "x"
    assert all(t.dtype != torch.float16 for t in payload["state_dict"].values())
    raw = torch.load(path, weights_only=True)
    assert raw["state_dict"]["head.out.weight"].dtype == torch.float16

    with pytest.raises(CheckpointError, match="expected 'mae'"):
        load_checkpoint(path, kind="mae")
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(path.read_bytes()[: len(path.read_bytes()) // 2])
    with pytest.raises(CheckpointError, match="corrupt or truncated"):
        load_checkpoint(corrupt)
    (tmp_path / "text.pt").write_text("hello")
    with pytest.raises(CheckpointError, match="not a readable"):
        load_checkpoint(tmp_path / "text.pt")
    with pytest.raises(CheckpointError, match="no such"):
        load_checkpoint(tmp_path / "missing.pt")

    raw["descriptors"]["towel"] = raw["descriptors"]["towel"][::-1]
    torch.save(raw, tmp_path / "renamed.pt")
    with pytest.raises(CheckpointError, match="other keypoint descriptors.*towel"):
        load_checkpoint(tmp_path / "renamed.pt")
    torch.save({"format": "something else"}, tmp_path / "other.pt")
    with pytest.raises(CheckpointError, match="not a CLASP"):
        load_checkpoint(tmp_path / "other.pt")


def test_checkpoint_with_wrong_shapes_is_refused(tmp_path) -> None:
    from clasp_cli.perception.checkpoint import load_into

    path = tmp_path / "k.pt"
    save_checkpoint(path, "keypoints", TINY, KeypointModel(TINY).state_dict())
    payload = load_checkpoint(path)
    other = KeypointModel(ModelConfig(**(TINY.to_dict() | {"dim": 32})))
    with pytest.raises(CheckpointError, match="do not fit"):
        load_into(other, payload["state_dict"], path)


def test_a_checkpoint_older_than_a_garment_card_serves_its_categories_and_grows_for_fine_tuning(tmp_path):
    from dataclasses import replace

    from clasp_cli.garments.ontology import CATEGORIES
    from clasp_cli.perception.channels import channel_layout
    from clasp_cli.perception.checkpoint import widen_keypoint_state

    first_four = {c: list(DESCRIPTORS[c]) for c in CATEGORIES[:4]}
    narrow_k = sum(len(v) for v in first_four.values())
    narrow = KeypointModel(replace(TINY, num_keypoints=narrow_k))
    path = tmp_path / "old.pt"
    save_checkpoint(path, "keypoints", narrow.config, narrow.state_dict())
    raw = torch.load(path, weights_only=True)
    raw["descriptors"] = first_four  # as saved before the shorts and dress cards existed
    torch.save(raw, path)
    payload = load_checkpoint(path)
    assert payload["categories"] == CATEGORIES[:4]

    config, grown = widen_keypoint_state(payload["config"], payload["state_dict"], payload["categories"])
    wide = KeypointModel(config)
    wide.load_state_dict(grown)  # fits the full ontology's head
    old_w, new_w = payload["state_dict"]["head.out.weight"], grown["head.out.weight"]
    k = num_channels()
    assert torch.equal(new_w[:narrow_k], old_w[:narrow_k])  # old heatmap channels keep their places
    assert torch.equal(new_w[k : k + narrow_k], old_w[narrow_k:])  # and so do their visibility channels
    layout = channel_layout()
    shorts_waist = layout["shorts"].start + DESCRIPTORS["shorts"].index("left waist")
    trousers_waist = layout["trousers"].start + DESCRIPTORS["trousers"].index("left waist")
    assert torch.equal(new_w[shorts_waist], old_w[trousers_waist])  # a new channel starts from a neighbour's


def test_a_detector_refuses_a_category_its_checkpoint_has_no_channels_for():
    from clasp_cli.perception.detector import Detector

    detector = Detector(model=None, meta={"categories": ["towel", "tshirt"]}, path=Path("old.pt"))
    with pytest.raises(CheckpointError, match="no channels for 'skirt'.*trained for towel, tshirt"):
        detector.detect_full(np.zeros((8, 8)), "skirt")
