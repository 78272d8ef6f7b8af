"""The ray executor (clasp_cli/ray_executor.py) of `clasp bench` and `clasp dataset generate`: the same
records and the same shard files as the local executor, resume across the two, and a clear refusal when
Ray is missing or no cluster answers. The tests that run Ray skip, saying why, without the extra."""

from __future__ import annotations

import os
import sys
import types

import pytest
from bench_fakes import quick
from typer.testing import CliRunner

from clasp_cli.bench.bench import RESULTS, run_bench
from clasp_cli.bench.store import ResultStore
from clasp_cli.cli import app
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.perception.dataset.generate import GenerateConfig, generate, plan_shards
from clasp_cli.perception.dataset.shards import read_manifest
from clasp_cli.ray_executor import RAY_HINT, RayMissing, RayUnreachable, connect, require_ray, run_tasks

TINY = GenerateConfig(
    train_sequences=4, val_sequences=2, test_sequences=2, frames=2, size=64, sequences_per_shard=2, seed=3
)
TINY_ARGS = ["--sequences", "4", "--val-sequences", "2", "--test-sequences", "2", "--frames", "2"]
TINY_ARGS += ["--size", "64", "--per-shard", "2", "--seed", "3"]
TIMING = {"wall_time", "timings", "wall_s"}  # what may differ between two runs of the same trial


def without_timing(value):
    if isinstance(value, dict):
        return {k: without_timing(v) for k, v in value.items() if k not in TIMING}
    if isinstance(value, list):
        return [without_timing(v) for v in value]
    return value


def shard_bytes(root) -> dict[str, bytes]:
    return {spec.file: (root / spec.file).read_bytes() for spec in plan_shards(TINY)}


# Without Ray (these always run)


@pytest.fixture
def no_ray(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` raises ImportError, installed or not


def test_require_ray_says_how_to_install_it(no_ray):
    with pytest.raises(RayMissing, match="not installed") as caught:
        require_ray()
    assert 'pip install "clasp-cloth[ray]"' in caught.value.hint == RAY_HINT


@pytest.mark.parametrize(
    "argv",
    [["dataset", "generate", "{out}", *TINY_ARGS, "--executor", "ray"],
     ["bench", "--tasks", "fold-towel", "--trials", "1", "--executor", "ray", "-o", "{out}"]],
    ids=["dataset", "bench"],
)  # fmt: skip
def test_the_commands_refuse_the_ray_executor_without_ray_before_any_work(no_ray, tmp_path, argv):
    out = tmp_path / "out"
    result = CliRunner().invoke(app, [a.format(out=out) for a in argv], terminal_width=200)
    assert result.exit_code == 1, result.output
    assert "needs Ray" in result.output and 'pip install "clasp-cloth[ray]"' in result.output
    assert not (out / "manifest.json").exists() and not (out / RESULTS).exists()


def test_an_unknown_executor_is_a_usage_error(tmp_path):
    result = CliRunner().invoke(app, ["dataset", "generate", str(tmp_path / "d"), "--executor", "spark"])
    assert result.exit_code == 2
    with pytest.raises(ValueError, match="local or ray"):
        generate(tmp_path / "d", TINY, executor="spark")


class FakeRay(types.ModuleType):
    """Ray's task API in this process (tasks run when submitted), to test the stream without Ray."""

    def __init__(self, fail_init: BaseException | None = None):
        super().__init__("ray")
        self.fail_init, self.initialised, self.cancelled = fail_init, False, []

    def is_initialized(self):
        return self.initialised

    def init(self, address=None, **_):
        if self.fail_init is not None:
            raise self.fail_init
        self.initialised = True

    def put(self, value):
        return ("shared", value)

    def remote(self, num_cpus):
        def wrap(fn):
            def call(item, shared):
                try:
                    return ("ok", fn(item, shared[1]))
                except Exception as exc:
                    return ("error", exc)

            return types.SimpleNamespace(remote=call)

        return wrap

    def wait(self, refs, num_returns):
        return refs[:num_returns], refs[num_returns:]

    def get(self, ref):
        kind, value = ref
        if kind == "error":
            raise value
        return value

    def cancel(self, ref):
        self.cancelled.append(ref)


def test_run_tasks_streams_results_and_failures(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", FakeRay())

    def square(item, shared):
        if item == 2:
            raise ValueError("two")
        return item * item + shared

    got = list(run_tasks(square, [1, 2, 3], 10, on_failure=lambda item, exc: f"{item}: {exc}"))
    assert got == [(1, 11), (2, "2: two"), (3, 19)]
    with pytest.raises(ValueError, match="two"):  # without on_failure, the first failure stops the stream
        list(run_tasks(square, [1, 2, 3], 10))
    assert sys.modules["ray"].cancelled == [("ok", 19)]  # and what was still pending is cancelled
    assert list(run_tasks(square, [], 0)) == []


@pytest.mark.parametrize(
    "error", [ConnectionError("Could not find any running Ray instance"), SystemExit(15)]
)
def test_no_cluster_at_the_address_is_said_plainly(monkeypatch, error):
    monkeypatch.setitem(sys.modules, "ray", FakeRay(fail_init=error))
    with pytest.raises(RayUnreachable, match="no Ray cluster at auto") as caught:
        connect("auto")
    assert "ray start --head" in caught.value.hint


def test_a_dataset_is_not_begun_when_no_cluster_answers(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "ray", FakeRay(fail_init=ConnectionError("no running Ray instance")))
    with pytest.raises(RayUnreachable):
        generate(tmp_path / "kp", TINY, executor="ray", ray_address="auto")
    assert not (tmp_path / "kp").exists()  # so the same command, once a cluster runs, needs no --resume


# With Ray (the optional extra)


@pytest.fixture(scope="module")
def ray_session():
    ray = pytest.importorskip("ray", reason='the ray extra is not installed (pip install "clasp-cloth[ray]")')
    # Ray's workers must import the stand-in trial functions from this folder.
    path = os.pathsep.join([os.path.dirname(__file__), os.environ.get("PYTHONPATH", "")])
    ray.init(
        num_cpus=2,
        include_dashboard=False,
        log_to_driver=False,
        runtime_env={"env_vars": {"PYTHONPATH": path}},
    )
    yield ray
    ray.shutdown()


def test_ray_makes_the_same_shard_files_as_the_local_executor(ray_session, tmp_path):
    generate(tmp_path / "local", TINY)
    stats = generate(tmp_path / "ray", TINY, executor="ray")
    assert stats["made"] == 8 and stats["executor"] == "ray"
    assert shard_bytes(tmp_path / "ray") == shard_bytes(tmp_path / "local")  # byte for byte
    local, remote = read_manifest(tmp_path / "local"), read_manifest(tmp_path / "ray")
    assert remote["shards"] == local["shards"] and remote["config"] == local["config"]
    assert remote["stats"]["complete"] and remote["stats"]["executor"] == "ray"
    assert not list((tmp_path / "ray").glob(".*.tmp"))


def test_a_dataset_begun_locally_is_completed_by_ray_with_resume(ray_session, tmp_path):
    generate(tmp_path / "whole", TINY)

    def stop_after_first(n, made):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        generate(tmp_path / "kp", TINY, progress=stop_after_first)
    first = (tmp_path / "kp" / "shard-00000.npz").stat().st_mtime_ns
    stats = generate(tmp_path / "kp", TINY, resume=True, executor="ray")
    assert stats["made"] == 6  # the first shard kept, the other three made
    assert (tmp_path / "kp" / "shard-00000.npz").stat().st_mtime_ns == first
    assert shard_bytes(tmp_path / "kp") == shard_bytes(tmp_path / "whole")


def test_dataset_cli_with_the_ray_executor(ray_session, tmp_path):
    result = CliRunner().invoke(
        app, ["dataset", "generate", str(tmp_path / "d"), *TINY_ARGS, "--executor", "ray"]
    )
    assert result.exit_code == 0, result.output
    said = " ".join(result.output.split())  # the console wraps at its own width
    assert "8 sequences in 4 shards" in said and "sequences/min, ray)" in said
    generate(tmp_path / "local", TINY)
    assert shard_bytes(tmp_path / "d") == shard_bytes(tmp_path / "local")


def bench_records(folder) -> dict:
    return {key: without_timing(r) for key, r in ResultStore(folder / RESULTS).load().items()}


def test_bench_ray_executor_writes_the_local_executors_records(ray_session, tmp_path):
    tasks = default_tasks().select("fold-towel,hang-towel")
    local = run_bench(tasks, 2, tmp_path / "local", fn=quick)
    remote = run_bench(tasks, 2, tmp_path / "ray", executor="ray", fn=quick)
    assert remote == local and remote["trials"] == 4
    assert bench_records(tmp_path / "ray") == bench_records(tmp_path / "local")


@pytest.mark.slow
def test_bench_ray_executor_runs_real_trials_as_the_local_one(ray_session, tmp_path):
    """Two real fold-towel episodes (about 3 s each) through Ray: the same records, timings aside."""
    tasks = default_tasks().select("fold-towel")
    run_bench(tasks, 2, tmp_path / "local")
    run_bench(tasks, 2, tmp_path / "ray", executor="ray")
    remote = bench_records(tmp_path / "ray")
    assert all(r["stage"] != "crash" for r in remote.values()), remote
    assert remote == bench_records(tmp_path / "local")
