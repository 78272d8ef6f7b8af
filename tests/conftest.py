"""Shared fixtures."""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
# The planner cases' scoring is benchmark code (benchmarks/planner_cases.py) that tests use too; appended,
# so that an installed clasp_cli (CI installs the wheel) still comes before the checkout's.
if str(REPO) not in sys.path:
    sys.path.append(str(REPO))

# clasp's user cache (clasp_cli/cache.py) for this run: a fresh folder, so that the tests build and then
# read entries as a first and a later command would, and never write to the user's ~/.cache/clasp.
if "CLASP_CACHE_DIR" not in os.environ:
    os.environ["CLASP_CACHE_DIR"] = tempfile.mkdtemp(prefix="clasp-test-cache-")
    atexit.register(shutil.rmtree, os.environ["CLASP_CACHE_DIR"], True)


@pytest.fixture
def repo() -> Path:
    return REPO


def _backend_param(name: str):
    from clasp_cli.sim.backends import available

    why = f"the {name} backend's extra is not installed (pip install 'clasp-cloth[{name}]')"
    skip = pytest.mark.skip(reason=why)
    return pytest.param(name, marks=() if available(name) else (skip,), id=name)


@pytest.fixture(params=[_backend_param("pybullet"), _backend_param("mujoco")])
def backend(request) -> str:
    """Each physics backend in turn; one whose optional package is missing is skipped, saying so."""
    return request.param


@pytest.fixture
def make_scene(backend):
    """ClothScene on the backend under test."""
    import functools

    from clasp_cli.sim import ClothScene

    return functools.partial(ClothScene, backend=backend)
