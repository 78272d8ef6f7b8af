"""Shared fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent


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
