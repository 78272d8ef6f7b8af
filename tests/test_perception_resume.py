"""Training that lasts (issue 14, item 3): continuing a released checkpoint (`--resume-from`), data made
again from the spec a checkpoint records, runs cut off outright or by a signal that continue to the
same weights, refused architecture changes, and data-parallel training on CPU (gloo, 2 processes)."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch
from tiny_models import tiny_config
from typer.testing import CliRunner

from clasp_cli.cli import app
from clasp_cli.perception.checkpoint import load_checkpoint, save_checkpoint
from clasp_cli.perception.dataset.generate import GenerateConfig, generate
from clasp_cli.perception.dataset.shards import read_manifest, read_shard

runner = CliRunner()
SMALL_DATA = GenerateConfig(
    train_sequences=4, val_sequences=2, test_sequences=2, frames=2, size=64, sequences_per_shard=2, seed=3
)
TINY = ["--patch-size", "16", "--dim", "16", "--depth", "1", "--heads", "2", "--batch-size", "2"]
QUICK = ["--eval-every", "1000", "--threads", "1"]  # evaluation at the last step only


@pytest.fixture(scope="module")
def dataset(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("resume-ds") / "kp"
    generate(root, SMALL_DATA)
    return root


@pytest.fixture(scope="module")
def released(dataset, tmp_path_factory) -> Path:
    """A released-style checkpoint: the exported keypoints.pt of a 4-step run (fp16 weights and
    metadata, no optimizer state), as the shipped file is."""
    out = tmp_path_factory.mktemp("released") / "run"
    result = runner.invoke(
        app, ["train", "keypoints", "--data", str(dataset), "--out", str(out), "--steps", "4", *TINY, *QUICK]
    )
    assert result.exit_code == 0, result.output
    return out / "keypoints.pt"


def _weights(path: Path) -> dict[str, torch.Tensor]:
    return load_checkpoint(path)["state_dict"]


def _log_steps(run: Path) -> list[int]:
    return [json.loads(line)["step"] for line in (run / "log.jsonl").read_text().splitlines()]


def test_released_checkpoint_continues_the_step_count_and_changes_the_weights(released, dataset, tmp_path):
    payload = torch.load(released, weights_only=True)
    assert "extra" not in payload and payload["meta"]["step"] == 4  # weights + metadata only
    assert payload["meta"]["dataset_config"] == read_manifest(dataset)["config"]
    out = tmp_path / "more"
    command = ["train", "keypoints", "--data", str(dataset), "--out", str(out), "--steps", "7"]
    command += ["--resume-from", str(released), "--batch-size", "2", *QUICK, "--json"]
    result = runner.invoke(app, command)
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert summary["step"] == 7 and summary["finished"]
    assert summary["resumed_from"]["step"] == 4 and not summary["resumed_from"]["full_state"]
    assert "fresh AdamW" in result.stderr
    assert _log_steps(out) == [7]  # steps 5-7 only: the first 4 are the checkpoint's
    state = load_checkpoint(out / "state.pt")
    assert state["extra"]["step"] == 7 and state["extra"]["origin"] == 4
    before, after = _weights(released), _weights(out / "keypoints.pt")
    assert before.keys() == after.keys() and any(not torch.equal(before[k], after[k]) for k in before)
    # The same command again finds the run finished: nothing trained twice, nothing logged twice.
    again = runner.invoke(app, command)
    assert again.exit_code == 0, again.output
    assert json.loads(again.stdout)["step"] == 7 and _log_steps(out) == [7]
    assert all(torch.equal(after[k], v) for k, v in _weights(out / "keypoints.pt").items())
    # Fewer total steps than the checkpoint already has is refused, with the arithmetic spelt out.
    short = runner.invoke(
        app,
        ["train", "keypoints", "--data", str(dataset), "--out", str(tmp_path / "s"), "--steps", "4"]
        + ["--resume-from", str(released), "--batch-size", "2", *QUICK],
    )
    assert short.exit_code == 1 and "at step 4 already" in short.output


def test_missing_data_is_made_again_from_the_spec_the_checkpoint_records(released, dataset, tmp_path):
    data = tmp_path / "gone"  # the data folder did not survive: the checkpoint's spec makes it again
    result = runner.invoke(
        app,
        ["train", "keypoints", "--data", str(data), "--out", str(tmp_path / "r"), "--steps", "5"]
        + ["--resume-from", str(released), "--batch-size", "2", *QUICK],
    )
    assert result.exit_code == 0, result.output
    assert "making the dataset" in result.output
    assert read_manifest(data)["config"] == read_manifest(dataset)["config"]
    for row in read_manifest(dataset)["shards"]:
        a, b = read_shard(dataset / row["file"]), read_shard(data / row["file"])
        assert all(np.array_equal(a[k], b[k]) for k in a), row["file"]
    # Without a spec anywhere, a missing folder is an error that says what to do.
    bare = runner.invoke(
        app, ["train", "keypoints", "--data", str(tmp_path / "none"), "--out", str(tmp_path / "n"), *TINY]
    )
    assert bare.exit_code == 1 and "--data-spec" in bare.output and "Traceback" not in bare.output


def test_shipped_checkpoint_names_its_data_and_step():
    from clasp_cli.perception.detector import default_checkpoint
    from clasp_cli.perception.train.resume import load_source

    source = load_source(default_checkpoint(), "keypoints")
    assert not source.full_state and source.step == 6000
    spec = source.dataset_config()  # recorded in the file itself
    assert spec is not None and GenerateConfig.from_dict(spec).to_dict() == spec
    assert spec["train_sequences"] == source.meta["train_sequences"] == 2400
    assert spec["seed"] == 3 and spec["upright_share"] == 0.5  # kp-v5 of the recipe: all six garments
    assert spec["categories"] == ["towel", "tshirt", "trousers", "skirt", "shorts", "dress"]
    assert source.meta["resumed_from"]["step"] == 4000  # fine-tuned from the four-garment checkpoint


def _train_api(dataset: Path, out: Path, steps: int, **kw):
    from clasp_cli.perception.dataset.loader import load_split
    from clasp_cli.perception.train.config import TrainConfig
    from clasp_cli.perception.train.loop import train

    cfg = TrainConfig(stage="keypoints", steps=steps, batch_size=2, save_every=2, eval_every=1, eval_frames=2)
    store, val = load_split(dataset, "train"), load_split(dataset, "val")
    return train(cfg, tiny_config(max_frames=2), store, out, val_store=val, **kw)


def _stop_at(monkeypatch, call: int, action) -> None:
    """Make the `call`-th loss evaluation (1-based) do `action` first: the simulated cut-off."""
    from clasp_cli.perception.train import loop

    real, calls = loop.keypoint_loss, {"n": 0}

    def loss(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == call:
            action()
        return real(*args, **kwargs)

    monkeypatch.setattr(loop, "keypoint_loss", loss)


def test_a_run_killed_mid_interval_resumes_to_the_same_weights_bit_for_bit(dataset, tmp_path, monkeypatch):
    """Killed in step 6 with saves every 2 steps: state.pt holds step 4, the resumed run redoes 5-6
    from the saved generators, and the log counts each step once. Bit for bit on CPU (same threads)."""
    torch.set_num_threads(1)
    _train_api(dataset, tmp_path / "straight", 8)

    def kill() -> None:
        raise KeyboardInterrupt  # what an outright stop leaves behind: no save after the last one

    with monkeypatch.context() as patch:
        _stop_at(patch, 6, kill)
        with pytest.raises(KeyboardInterrupt):
            _train_api(dataset, tmp_path / "cut", 8)
    assert load_checkpoint(tmp_path / "cut" / "state.pt")["extra"]["step"] == 4
    assert _log_steps(tmp_path / "cut") == [1, 2, 3, 4, 5]  # step 5 was logged, then lost
    summary = _train_api(dataset, tmp_path / "cut", 8, resume=True)
    assert summary["step"] == 8 and _log_steps(tmp_path / "cut") == list(range(1, 9))
    # The work state continued into another folder (the run folder copied off the machine) likewise.
    _train_api(dataset, tmp_path / "moved", 8, resume_from=tmp_path / "cut" / "state.pt")
    straight = _weights(tmp_path / "straight" / "keypoints.pt")
    for run in ("cut", "moved"):
        other = _weights(tmp_path / run / "keypoints.pt")
        assert all(torch.equal(straight[k], other[k]) for k in straight), run


def test_sigint_saves_the_step_and_the_same_command_continues(released, dataset, tmp_path, monkeypatch):
    """Ctrl-C (or kill -TERM) ends the step under way, saves it, exits 130; the same command again
    finishes the run to the weights of one never interrupted."""
    command = ["train", "keypoints", "--data", str(dataset), "--steps", "8", "--save-every", "100"]
    command += ["--resume-from", str(released), "--batch-size", "2", *QUICK]
    straight = runner.invoke(app, [*command, "--out", str(tmp_path / "straight")])
    assert straight.exit_code == 0, straight.output
    with monkeypatch.context() as patch:
        _stop_at(patch, 2, lambda: signal.raise_signal(signal.SIGINT))
        cut = runner.invoke(app, [*command, "--out", str(tmp_path / "cut")])
    assert cut.exit_code == 130, cut.output
    assert "interrupted (SIGINT) at step 6/8" in cut.output and "Traceback" not in cut.output
    assert load_checkpoint(tmp_path / "cut" / "state.pt")["extra"]["step"] == 6  # not a multiple of 100
    again = runner.invoke(app, [*command, "--out", str(tmp_path / "cut")])
    assert again.exit_code == 0, again.output
    a, b = _weights(tmp_path / "straight" / "keypoints.pt"), _weights(tmp_path / "cut" / "keypoints.pt")
    assert all(torch.equal(a[k], b[k]) for k in a)
    # Another checkpoint into the same folder is not this run: refused rather than mixed.
    other = tmp_path / "other.pt"
    payload = load_checkpoint(released)
    save_checkpoint(
        other, "keypoints", payload["config"], payload["state_dict"], payload["meta"] | {"step": 5}
    )
    mixed = runner.invoke(
        app,
        ["train", "keypoints", "--data", str(dataset), "--steps", "8", "--out", str(tmp_path / "cut")]
        + ["--resume-from", str(other), "--batch-size", "2", *QUICK],
    )
    assert mixed.exit_code == 1 and "did not continue from" in mixed.output


def test_architecture_mismatch_is_refused_naming_the_field(released, dataset, tmp_path):
    base = ["train", "keypoints", "--data", str(dataset), "--out", str(tmp_path / "x"), "--steps", "9"]
    result = runner.invoke(app, [*base, "--resume-from", str(released), "--dim", "32"])
    assert result.exit_code == 1, result.output
    assert "architecture mismatch" in result.output and "dim is 16 in the checkpoint" in result.output
    assert "--dim asks 32" in result.output and "Traceback" not in result.output
    # A model made for larger frames than the dataset's.
    wide = tmp_path / "wide.pt"
    config = tiny_config(image_size=128)
    from clasp_cli.perception.model import KeypointModel

    save_checkpoint(wide, "keypoints", config, KeypointModel(config).state_dict(), {"step": 3})
    result = runner.invoke(app, [*base, "--resume-from", str(wide)])
    assert result.exit_code == 1 and "image_size is 128 in the checkpoint" in result.output
    assert "Traceback" not in result.output and not (tmp_path / "x" / "state.pt").exists()
    # The orientation loss needs the head the tiny checkpoint lacks.
    result = runner.invoke(app, [*base, "--resume-from", str(released), "--orientation-weight", "0.5"])
    assert result.exit_code == 1 and "orientation_head" in result.output


def test_ranks_sample_slices_of_one_global_batch():
    from clasp_cli.perception.model.mae import random_masking
    from clasp_cli.perception.train.batches import sample_frames

    store = _synthetic_store()
    one = sample_frames(store, np.random.default_rng(4), 6)
    parts = [sample_frames(store, np.random.default_rng(4), 3, (r, 2)) for r in range(2)]
    assert all(np.array_equal(one[i], np.concatenate([p[i] for p in parts])) for i in range(2))
    whole = random_masking(6, 16, 0.75, torch.Generator().manual_seed(1))[1]
    halves = [random_masking(3, 16, 0.75, torch.Generator().manual_seed(1), (r, 2))[1] for r in range(2)]
    assert torch.equal(whole, torch.cat(halves))


def _synthetic_store(sequences: int = 4, size: int = 64):
    """Random frames and labels in the loader's layout: all a training step needs, in no time."""
    from clasp_cli.garments.ontology import CATEGORIES
    from clasp_cli.perception.channels import channel_layout, num_channels
    from clasp_cli.perception.dataset.loader import FrameStore

    rng = np.random.default_rng(0)
    channels, layout = num_channels(), channel_layout()
    category = np.arange(sequences) % len(CATEGORIES)
    in_image = np.zeros((sequences, 1, channels), bool)
    for i, c in enumerate(category):
        in_image[i, :, layout[CATEGORIES[c]]] = True
    return FrameStore(
        inputs=rng.uniform(0, 1, (sequences, 1, size, size)).astype(np.float16),
        uv=rng.uniform(4, size - 4, (sequences, 1, channels, 2)).astype(np.float32),
        visible=in_image & (rng.random(in_image.shape) < 0.7),
        in_image=in_image,
        category=category.astype(np.int64),
    )


def _ddp_worker(rank: int, world: int, port: int, root: str) -> None:
    """One rank of a real 2-process gloo run: train both stages a few steps in one shared folder,
    then leave this rank's final weights and the files it wrote where the test reads them."""
    os.environ.update(
        MASTER_ADDR="127.0.0.1",
        MASTER_PORT=str(port),
        RANK=str(rank),
        WORLD_SIZE=str(world),
        LOCAL_RANK=str(rank),
    )
    torch.set_num_threads(1)
    from clasp_cli.perception.train import distributed, loop
    from clasp_cli.perception.train.config import TrainConfig

    assert distributed.setup(distributed.Rank.from_env(), "cpu") == "cpu"
    written, models = [], []
    real_save, real_build = loop.save_checkpoint, loop.build_model

    def save(path, *args, **kwargs):
        written.append(Path(path).name)
        return real_save(path, *args, **kwargs)

    def build(*args, **kwargs):
        models.append(real_build(*args, **kwargs))
        return models[-1]

    loop.save_checkpoint, loop.build_model = save, build
    store = _synthetic_store()
    weights = {}
    for stage in ("keypoints", "pretrain"):
        cfg = TrainConfig(stage=stage, steps=3, batch_size=2, save_every=2, frames=1)
        summary = loop.train(cfg, tiny_config(), store, Path(root) / stage)
        assert summary["processes"] == world and summary["global_batch"] == 2 * world
        weights[stage] = {k: v.detach().clone() for k, v in models[-1].state_dict().items()}
    distributed.teardown()
    torch.save({"weights": weights, "written": written}, Path(root) / f"rank{rank}.pt")


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def test_ddp_on_cpu_two_ranks_end_equal_and_only_rank_0_writes(tmp_path):
    import torch.multiprocessing as mp

    started = time.monotonic()
    context = mp.start_processes(
        _ddp_worker, args=(2, _free_port(), str(tmp_path)), nprocs=2, join=False, start_method="spawn"
    )
    try:
        while not context.join(timeout=5):
            assert time.monotonic() - started < 120, "the DDP run hung"
    finally:
        for process in context.processes:
            if process.is_alive():
                process.terminate()
    ranks = [torch.load(tmp_path / f"rank{r}.pt", weights_only=True) for r in range(2)]
    assert ranks[1]["written"] == []  # rank 1 wrote no checkpoint, no log
    assert set(ranks[0]["written"]) == {"state.pt", "keypoints.pt", "mae.pt"}
    for stage, exported in (("keypoints", "keypoints.pt"), ("pretrain", "mae.pt")):
        a, b = ranks[0]["weights"][stage], ranks[1]["weights"][stage]
        assert all(torch.equal(a[k], b[k]) for k in a), stage  # DDP kept the ranks identical
        saved = load_checkpoint(tmp_path / stage / "state.pt")
        assert saved["extra"]["step"] == 3 and saved["extra"]["world"] == 2
        assert all(torch.equal(saved["state_dict"][k], a[k]) for k in a)
        assert (tmp_path / stage / exported).is_file()
    assert _log_steps(tmp_path / "keypoints") == [3]


def test_the_other_ranks_poll_until_the_data_rank_0_makes_is_whole():
    """The torchrun test's waiting, fast (that test is slow: three Python processes that import torch);
    the two-rank training it leads to is test_ddp_on_cpu_two_ranks_end_equal_and_only_rank_0_writes."""
    from clasp_cli.perception.train import distributed

    answers, asked = iter([False, False, True]), []
    distributed.wait_for_data(lambda: asked.append(1) or next(answers), poll_seconds=0.001)
    assert len(asked) == 3


@pytest.mark.slow
def test_torchrun_trains_the_cli_on_two_cpu_processes(dataset, tmp_path):
    """The command line under torchrun, end to end: rank 0 makes the missing data from --data-spec while
    rank 1 waits for it, both train, rank 0 alone prints the summary and writes the run."""
    data, out = tmp_path / "kp", tmp_path / "run"
    command = [sys.executable, "-m", "torch.distributed.run", "--standalone", "--nproc_per_node=2"]
    command += ["-m", "clasp_cli", "train", "keypoints", "--data", str(data), "--out", str(out)]
    command += ["--data-spec", str(dataset / "manifest.json"), "--steps", "2", *TINY, *QUICK, "--json"]
    env = os.environ | {"OMP_NUM_THREADS": "1"}
    done = subprocess.run(command, capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    summary = json.loads(done.stdout)  # one summary: rank 1 printed nothing on stdout
    assert summary["processes"] == 2 and summary["global_batch"] == 4 and summary["step"] == 2
    assert load_checkpoint(out / "keypoints.pt")["meta"]["processes"] == 2
    assert read_manifest(data)["config"] == read_manifest(dataset)["config"]
