"""Physics rollouts for the dataset: the cloth simulator's own crumpled states and a pick-and-place.

The geometric programs (sequences.py) are cheap but idealised; the flattening tasks start from a pile
the physics made (`ClothScene(..., "crumpled")`), with hanging layers and folds no closed-form
deformation draws. So a share of each shard's sequences (``GenerateConfig.physics_share``) is rendered
from one rollout per shard: the crumpled pile settles (frame 0), one gripper picks a visible node and
lifts it (frame 1), carries it (frame 2), releases it and the cloth settles again (frame 3, and any
later frames). A failed rollout (None) leaves the shard's sequences to the geometric programs.
One rollout costs seconds, so every physics sequence of the shard re-renders the same
states under its own pose, mirror and sensor noise: many renders per simulated state.
"""

from __future__ import annotations

import numpy as np

from clasp_cli.sim import DEFAULT_BACKEND

PICK_RADIUS = 0.03  # metres: the gripper anchors the nodes this close to the picked point
LIFT = (0.08, 0.18)  # metres above the table
CARRY = 0.12  # metres: standard deviation of the horizontal carry


def physics_rollout(
    mesh, rng: np.random.Generator, frames: int, backend: str = DEFAULT_BACKEND
) -> list[np.ndarray] | None:
    """``frames`` node-position states (N, 3) in the garment's own frame (xy centred on the first
    state, z above the table minus the cloth's rest height), or None if the simulation failed."""
    from clasp_cli.sim import ClothScene
    from clasp_cli.sim.initial import smooth_path
    from clasp_cli.sim.render import visible_points

    with ClothScene(None, mesh, "crumpled", seed=rng, backend=backend) as scene:
        if not scene.status.ok:
            return None
        states = [scene.node_positions()]
        seen = np.flatnonzero(visible_points(scene.camera, scene.observe(), scene.node_positions()))
        if not len(seen):
            return None
        start = scene.node_positions()[seen[rng.integers(len(seen))]].copy()
        if scene.grasp("left", start, PICK_RADIUS).ok:
            lifted = start + np.array([0.0, 0.0, rng.uniform(*LIFT)])
            carried = lifted + np.append(rng.normal(0.0, CARRY, 2), 0.0)
            for goal in (lifted, carried):
                here = scene.gripper_positions()["left"]
                scene.follow({"left": smooth_path(here, goal, max(1, round(0.3 / scene.dt)))})
                states.append(scene.node_positions())
            scene.release("left")
        scene.settle(max_seconds=1.5)
        if not scene.status.ok:
            return None
        while len(states) < frames:
            states.append(scene.node_positions())
        rest = scene.rest_height
    out = [np.asarray(s, float).copy() for s in states[:frames]]
    centre = out[0][:, :2].mean(axis=0)
    for s in out:
        s[:, :2] -= centre
        s[:, 2] = np.maximum(s[:, 2] - rest, 0.0)
    return out
