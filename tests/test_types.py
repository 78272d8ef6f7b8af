"""The type checker passes on the typed packages ([tool.mypy] in pyproject.toml lists them), and with
it tests/backend_types.py: ClothScene, the kinematic towel and RecordingRobot are ExecutionBackends."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import tomllib

import pytest

needs_mypy = pytest.mark.skipif(
    importlib.util.find_spec("mypy") is None, reason="mypy is not installed (pip install -e '.[test]')"
)


def _mypy(repo, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "mypy", *args], cwd=repo, capture_output=True, text=True, timeout=600
    )


@needs_mypy
def test_mypy_passes_on_the_typed_packages(repo):
    out = _mypy(repo)
    assert out.returncode == 0, f"mypy reports errors:\n{out.stdout}{out.stderr}"


@needs_mypy
def test_the_backend_check_fails_on_a_backend_that_drifts_from_the_protocol(repo, tmp_path):
    """The assignability check can fail: a stand-in whose grasp lost its default radius is refused."""
    drifted = tmp_path / "drifted.py"
    drifted.write_text(
        "from loop_scene import KinematicTowel\n"
        "from clasp_cli.sim.protocol import ExecutionBackend\n\n\n"
        "class Drifted(KinematicTowel):\n"
        "    def grasp(self, arm, point, radius, stack_radius=0.0):\n"
        "        return super().grasp(arm, point, radius, stack_radius)\n\n\n"
        "def backend(scene: Drifted) -> ExecutionBackend:\n"
        "    return scene\n"
    )
    out = _mypy(repo, "--cache-dir", str(tmp_path / "cache"), str(drifted))
    assert out.returncode == 1 and "grasp" in out.stdout, out.stdout + out.stderr


def test_the_typed_set_covers_the_protocol_and_the_executor(repo):
    config = tomllib.loads((repo / "pyproject.toml").read_text())["tool"]["mypy"]
    files = set(config["files"])
    for path in ("clasp_cli/sim", "clasp_cli/dsl", "clasp_cli/primitives", "clasp_cli/motion",
                 "clasp_cli/execution.py", "tests/backend_types.py"):  # fmt: skip
        assert path in files, f"{path} is not type-checked"
    assert not config.get("ignore_errors") and not config.get("ignore_missing_imports"), "no blanket ignores"
