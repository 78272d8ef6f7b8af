"""`clasp dataset generate`: sharded synthetic depth sequences with keypoint labels.

Work plan: shard i holds ``sequences_per_shard`` sequences of one garment instance; shards cycle
through the categories and through each split's instances, so every split covers all four categories
evenly. Splits are by garment instance: test = the garments' test variants (unseen shapes); val = a
fixed fifth of the training variants; train = the rest. Every shard's randomness comes from
SeedSequence([seed, shard index]), so a shard is the same whether made first, last, in another worker,
on a Ray node (``executor="ray"``) or after a resume; its file is too, byte for byte (shards.encode_shard).

Cost per frame (one core): deformation well under 1 ms, numpy render a few ms, sensor noise ~1 ms.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clasp_cli.garments.ontology import CATEGORIES, DESCRIPTORS
from clasp_cli.perception.dataset import augment
from clasp_cli.perception.dataset.labels import apply_permutation, mirror_permutation, towel_permutation
from clasp_cli.perception.dataset.noise import sensor_noise, to_millimetres
from clasp_cli.perception.dataset.sequences import sample_sequence
from clasp_cli.perception.dataset.shards import (
    DatasetError,
    ShardSpec,
    encode_shard,
    read_manifest,
    shard_is_complete,
    write_manifest,
    write_shard,
)
from clasp_cli.sim import DEFAULT_BACKEND

SPLITS: tuple[str, ...] = ("train", "val", "test")
EXECUTORS: tuple[str, ...] = ("local", "ray")
REST_HEIGHT = 0.003  # a lying cloth's nodes rest this high (the simulator's collision margin)


@dataclass(frozen=True)
class GenerateConfig:
    train_sequences: int = 2000
    val_sequences: int = 160
    test_sequences: int = 320
    frames: int = 4
    size: int = 224
    sequences_per_shard: int = 8
    seed: int = 0
    noise: float = 1.0  # sensor-noise strength (0 = clean renders)
    resolution: float = 0.03  # mesh node spacing, metres: coarse is enough for a 4 mm pixel
    categories: tuple[str, ...] = CATEGORIES
    # Pose prior: this share of sequences lies near the canonical pose (yaw within +-upright_yaw
    # degrees), as garments laid out for folding, hanging or placing do (the task files' `flat` state);
    # the rest take a uniform yaw. 0 = uniform yaw for all (the first datasets).
    upright_share: float = 0.0
    upright_yaw: float = 25.0
    # Share of sequences rendered from a physics rollout (dataset/physics.py: one per shard, re-rendered
    # under each sequence's own pose); 0 = geometric programs only (the first datasets).
    physics_share: float = 0.0
    physics_backend: str = DEFAULT_BACKEND  # the cloth engine of those rollouts

    @property
    def metres_per_pixel(self) -> float:
        from clasp_cli.sim.camera import DEFAULT_VIEW

        return DEFAULT_VIEW / self.size

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self) | {"categories": list(self.categories), "metres_per_pixel": self.metres_per_pixel}
        if out["physics_backend"] == DEFAULT_BACKEND:  # the default is left out: older manifests still resume
            del out["physics_backend"]
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> GenerateConfig:
        """The config a manifest (or a checkpoint's `dataset_config`) records: `to_dict`'s inverse, so a
        dataset can be made again from its spec alone. Unknown keys are refused (a spec from a newer
        version would otherwise make other data silently)."""
        from dataclasses import fields

        values = {k: v for k, v in data.items() if k != "metres_per_pixel"}  # derived, not a setting
        unknown = set(values) - {f.name for f in fields(cls)}
        if unknown:
            raise DatasetError(f"unknown dataset settings: {', '.join(sorted(unknown))}")
        if "categories" in values:
            values["categories"] = tuple(values["categories"])
        return cls(**values)


def split_variants(category: str) -> dict[str, list[int]]:
    from clasp_cli.garments.mesh import variants

    train = variants(category, "train")
    val = [v for v in train if v % 5 == 3]
    return {"train": [v for v in train if v % 5 != 3], "val": val, "test": variants(category, "test")}


def plan_shards(config: GenerateConfig) -> list[ShardSpec]:
    specs: list[ShardSpec] = []
    per = config.sequences_per_shard
    for split in SPLITS:
        total = getattr(config, f"{split}_sequences")
        pools = {c: split_variants(c)[split] for c in config.categories}
        for k in range((total + per - 1) // per):
            category = config.categories[k % len(config.categories)]
            pool = pools[category]
            variant = pool[(k // len(config.categories)) % len(pool)]
            index = len(specs)
            seed = int(np.random.SeedSequence([config.seed, index]).generate_state(1)[0])
            specs.append(ShardSpec(index, category, variant, split, seed, min(per, total - k * per)))
    return specs


def sample_yaw(rng: np.random.Generator, upright_share: float, upright_yaw: float) -> float:
    """The sequence's yaw in radians: near upright with probability ``upright_share``, else uniform.
    (No extra draw when the share is 0, so datasets made before the prior existed reproduce.)"""
    if upright_share > 0 and rng.random() < upright_share:
        return float(np.radians(rng.uniform(-upright_yaw, upright_yaw)))
    return float(rng.uniform(0.0, 2.0 * np.pi))


def render_sequence(
    mesh,
    camera,
    rng: np.random.Generator,
    frames: int,
    noise: float,
    upright_share: float = 0.0,
    upright_yaw: float = 25.0,
    physics_states: list[np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """One sequence: clean geometry -> pose -> render -> labels -> sensor noise.

    With ``physics_states`` (a rollout in the garment's frame), those states replace the geometric
    program; the pose, mirror, labels and noise are drawn as for any sequence."""
    from clasp_cli.sim.render import project_keypoints, render_depth

    category = mesh.category
    names = DESCRIPTORS[category]
    kp_index = np.array([mesh.keypoint_vertices[n] for n in names])
    flat = mesh.vertices.copy()
    # Shape and size augmentation beyond the procedural variants: anisotropic scale.
    scale = rng.uniform(0.88, 1.06) * np.exp(rng.normal(0.0, 0.04, 2))
    mirrored = rng.random() < 0.5
    if mirrored:
        flat = augment.mirror_x(flat)
    if physics_states is not None:
        program = "physics"
        states = [augment.mirror_x(x) if mirrored else x for x in physics_states[:frames]]
    else:
        program, states = sample_sequence(flat, rng, frames)
    angle = sample_yaw(rng, upright_share, upright_yaw)
    shift = rng.uniform(-0.08, 0.08, 2)
    drift_angle = np.cumsum(rng.normal(0.0, 0.03, frames))
    drift_shift = np.cumsum(rng.normal(0.0, 0.006, (frames, 2)), axis=0)
    posed_flat = augment.rigid(flat, angle, shift, scale)
    perm = np.arange(len(names))
    if category == "towel":
        perm = towel_permutation(posed_flat[kp_index, :2])
    elif mirrored:
        perm = mirror_permutation(category)
    depth = np.zeros((frames, camera.height, camera.width), np.uint16)
    uv = np.zeros((frames, len(names), 2), np.float32)
    visible = np.zeros((frames, len(names)), bool)
    for t, state in enumerate(states):
        posed = augment.rigid(state, angle + drift_angle[t], shift + drift_shift[t], scale)
        posed[:, 2] = np.maximum(posed[:, 2], 0.0) + REST_HEIGHT
        clean = render_depth(camera, posed, mesh.faces)
        if physics_states is not None and category == "towel":  # named where it lies now, as the oracle does
            perm = towel_permutation(posed[kp_index, :2])
        points = {n: posed[kp_index[i]] for i, n in enumerate(names)}
        labelled = project_keypoints(camera, clean, points, category)
        raw_uv = np.array([[labelled.keypoints[n].u, labelled.keypoints[n].v] for n in names])
        raw_vis = np.array([labelled.keypoints[n].visible for n in names])
        uv[t] = apply_permutation(raw_uv, perm)
        visible[t] = apply_permutation(raw_vis, perm)
        depth[t] = to_millimetres(sensor_noise(clean, rng, noise) if noise > 0 else clean)
    return depth, uv, visible, program


def shard_arrays(spec: ShardSpec, config: GenerateConfig) -> dict[str, np.ndarray]:
    """One shard's arrays: a function of the spec (its seed, garment, variant) and the config alone."""
    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.sim.camera import Camera

    rng = np.random.default_rng(spec.seed)
    mesh = make_garment(spec.garment, spec.variant, resolution=config.resolution)
    camera = Camera.top_down(size=config.size)
    physical = (
        rng.random(spec.sequences) < config.physics_share
        if config.physics_share > 0
        else np.zeros(spec.sequences, bool)
    )
    rollout = None
    if physical.any():
        from clasp_cli.perception.dataset.physics import physics_rollout

        rollout = physics_rollout(
            mesh, np.random.default_rng([spec.seed, 1]), config.frames, backend=config.physics_backend
        )
    parts = [
        render_sequence(
            mesh,
            camera,
            rng,
            config.frames,
            config.noise,
            config.upright_share,
            config.upright_yaw,
            rollout if is_physical else None,
        )
        for is_physical in physical
    ]
    return {
        "depth": np.stack([p[0] for p in parts]),
        "uv": np.stack([p[1] for p in parts]),
        "visible": np.stack([p[2] for p in parts]),
        "program": np.array([p[3] for p in parts]),
        "table_depth": np.float32(camera.camera_height),
        "garment": np.array(spec.garment),
        "variant": np.int64(spec.variant),
    }


def make_shard(root: Path, spec: ShardSpec, config: GenerateConfig) -> dict[str, Any]:
    """Generate and write one shard (atomically); returns its statistics."""
    started = time.perf_counter()
    write_shard(root, spec, shard_arrays(spec, config))
    return {"index": spec.index, "seconds": time.perf_counter() - started}


def shard_file(spec: ShardSpec, config: GenerateConfig) -> dict[str, Any]:
    """One shard as its file's bytes, for an executor whose workers may not share this disk (Ray): the
    process that asked writes them (the same bytes `make_shard` writes)."""
    started = time.perf_counter()
    data = encode_shard(shard_arrays(spec, config))
    return {"index": spec.index, "seconds": time.perf_counter() - started, "data": data}


def _work(job: tuple[str, ShardSpec, GenerateConfig]) -> dict[str, Any]:
    root, spec, config = job
    return make_shard(Path(root), spec, config)


def generate(
    root: str | Path,
    config: GenerateConfig,
    workers: int = 1,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    executor: str = "local",
    ray_address: str | None = None,
) -> dict[str, Any]:
    """Make (or, with ``resume``, complete) a dataset folder. Returns its statistics.

    ``executor``: "local" (``workers`` processes; 1: this one) or "ray" (a task per shard on the Ray
    cluster at ``ray_address``, clasp_cli/ray_executor.py). Either makes the same shard files."""
    if executor not in EXECUTORS:
        raise ValueError(f"unknown executor {executor!r}: use {' or '.join(EXECUTORS)}")
    root = Path(root)
    specs = plan_shards(config)
    done: list[ShardSpec] = []
    if (root / "manifest.json").exists():
        if not resume:
            raise DatasetError(f"{root} holds a dataset already: pass --resume to complete it")
        manifest = read_manifest(root)
        if manifest["config"] != config.to_dict():
            raise DatasetError(f"{root}: --resume with other settings than the dataset was started with")
    # Shards already on disk (finished before an interruption, listed or not) are kept as they are.
    done = [s for s in specs if shard_is_complete(root, s)] if resume else []
    if not resume and root.exists() and any(root.glob("shard-*.npz")):
        raise DatasetError(f"{root} holds shards already: pass --resume to complete the dataset")
    pending = [s for s in specs if s not in done]
    if executor == "ray" and pending:  # join the cluster before writing anything: none there, no folder
        from clasp_cli.ray_executor import connect

        connect(ray_address)
    root.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    stats = {"shards": len(specs), "sequences": sum(s.sequences for s in specs)}
    write_manifest(root, config.to_dict(), done, stats | {"complete": not pending})
    made = 0
    if executor == "ray":
        stream = _run_ray(root, pending, config, ray_address)
    else:
        stream = _run(root, pending, config, workers)
    for result in stream:
        done.append(specs[result["index"]])
        made += specs[result["index"]].sequences
        complete = len(done) == len(specs)
        elapsed = time.perf_counter() - started
        rate = {"sequences_per_minute": round(60.0 * made / max(elapsed, 1e-9), 1)}
        rate |= {"executor": "ray"} if executor == "ray" else {"workers": workers}
        write_manifest(root, config.to_dict(), done, stats | {"complete": complete} | rate)
        if progress is not None:
            progress(specs[result["index"]].sequences, made)
    elapsed = time.perf_counter() - started
    return stats | {
        "executor": executor,
        "made": made,
        "seconds": elapsed,
        "sequences_per_minute": 60.0 * made / max(elapsed, 1e-9),
    }


def _run(root: Path, pending: list[ShardSpec], config: GenerateConfig, workers: int) -> Iterator[dict]:
    jobs = [(str(root), spec, config) for spec in pending]
    if workers <= 1:
        for job in jobs:
            yield _work(job)
        return
    import multiprocessing

    from clasp_cli.orphans import exit_with_parent

    with multiprocessing.get_context("spawn").Pool(workers, initializer=exit_with_parent) as pool:
        yield from pool.imap_unordered(_work, jobs)  # leaving the block terminates the workers


def _run_ray(
    root: Path, pending: list[ShardSpec], config: GenerateConfig, address: str | None
) -> Iterator[dict]:
    """A Ray task per shard; this process writes each returned file (atomically) as it comes back."""
    from clasp_cli.ray_executor import run_tasks

    for spec, result in run_tasks(shard_file, pending, config, address):
        write_shard(root, spec, result.pop("data"))
        yield result
