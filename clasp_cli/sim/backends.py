"""Physics backends by name: what simulates the cloth behind ClothScene.

Each backend is a ClothPhysics subclass (clasp_cli/sim/physics.py says what one implements) in a module
of its own, imported only when a scene uses it, plus its time-step rule. Adding an engine is one entry
here and one module.
"""

from __future__ import annotations

import difflib
import importlib
import importlib.util
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from clasp_cli.sim.params import ClothParams, GuardLimits, MujocoParams, choose_dt

if TYPE_CHECKING:
    from clasp_cli.dsl.scene import SceneSpec


class BackendError(ValueError):
    """An unknown backend, or one whose optional package is not installed; the message says what to do."""


@dataclass(frozen=True)
class Backend:
    name: str
    module: str  # clasp_cli.sim.<module> holds the ClothPhysics subclass `cls`
    cls: str
    package: str  # the engine's import name
    extra: str | None  # the pip extra that installs it (None: a core dependency)
    summary: str
    dt: Callable[[ClothParams, float, int, SceneSpec | None], float]  # (params, area, nodes, scene) -> dt
    limits: GuardLimits  # the stability guard's default limits for this engine
    # Whether a scene runs the engine in a fresh worker process by default (clasp_cli/sim/worker.py):
    # PyBullet must (its cloth leaves process-wide state: the second scene of a process diverges);
    # MuJoCo need not (a model is self-contained: episodes run one after another in one process give
    # the records of fresh processes, tested), and in-process it saves the worker's start-up.
    isolate: bool = True
    # The garment node spacing (m) this engine runs a task family at, when the episode does not set one;
    # None: the garments' default (clasp_cli/garments/mesh.py)
    spacing: Callable[[str | None], float | None] = lambda family: None
    # Whether an episode may end a settle once the cloth is calm (clasp_cli/execution.py): measured per
    # engine on the bench's trials (docs/bench.md, "Episode cost"). PyBullet kept its successes (2 more of
    # 410); on MuJoCo the trousers' storage fold lost 2 of 4 (its undamped layers still slide at the calm
    # speed), so MuJoCo waits every settle out.
    calm_settles: bool = False


def _mujoco_dt(params: ClothParams, area: float, nodes: int, scene: SceneSpec | None) -> float:
    """1/60 s, and 1/120 s in a scene with a hanger (see MujocoParams)."""
    mj = MujocoParams()
    return mj.hanger_dt if scene is not None and scene.hanger is not None else mj.dt


BACKENDS: dict[str, Backend] = {
    b.name: b
    for b in (
        Backend(
            "pybullet",
            "pybullet_physics",
            "PyBulletPhysics",
            "pybullet",
            None,
            "mass-spring cloth (the default; stable at 1/240 s on 25 mm meshes)",
            lambda params, area, nodes, scene: choose_dt(params, area, nodes),
            GuardLimits(),
            spacing=lambda family: ClothParams().spacing_for(family),
            calm_settles=True,
        ),
        Backend(
            "mujoco",
            "mujoco_physics",
            "MujocoPhysics",
            "mujoco",
            "mujoco",
            "MuJoCo elastic flex (optional extra; stable at 1/60 s)",
            _mujoco_dt,
            GuardLimits(min_z=MujocoParams().min_z),
            isolate=False,
            spacing=lambda family: MujocoParams().spacing_for(family),
        ),
    )
}


def available(name: str) -> bool:
    """Whether the backend's engine can be imported here."""
    return importlib.util.find_spec(BACKENDS[name].package) is not None


def garment_spacing(name: str, family: str | None) -> float | None:
    """The node spacing (m) the backend `name` runs a task family's garments at; None: the default."""
    backend = BACKENDS.get(name)
    return backend.spacing(family) if backend is not None else None


def settles_until_calm(name: str) -> bool:
    """Whether episodes on the backend `name` end their settles once the cloth is calm."""
    backend = BACKENDS.get(name)
    return backend.calm_settles if backend is not None else False


def check_backend(name: str) -> Backend:
    """The backend called `name`, ready to use, or a BackendError with a did-you-mean or an install hint."""
    backend = BACKENDS.get(name)
    if backend is None:
        close = difflib.get_close_matches(name, list(BACKENDS), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise BackendError(f"unknown backend {name!r}{hint}; expected one of {', '.join(BACKENDS)}")
    if not available(name):
        raise BackendError(
            f"the {name} backend needs the {backend.package!r} package: "
            f"pip install 'clasp-cloth[{backend.extra}]'"
        )
    return backend


def physics_class(name: str):
    backend = check_backend(name)
    return getattr(importlib.import_module(f"clasp_cli.sim.{backend.module}"), backend.cls)
