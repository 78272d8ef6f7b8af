"""Whether a workspace's arms can play a task: its example plan on a flat garment instance, expanded
and timed as `clasp execute` does, then solved in joint space (benchmarks/robot_reach.py, the tests).
The garment lies in its canonical pose, or laid as the simulator's flat start of a seed lays it (up to
5 cm and 15 degrees off: clasp_cli/sim/initial.py), the way a person lays it out for the robot."""

from __future__ import annotations

import numpy as np


def example_chunks(loaded, workspace, variant: int, seed: int | None = None):
    """The example plan of a task on a flat instance, played on the recording robot: (chunks, labels).
    seed: lay the garment as the flat start of that seed does (None: the canonical pose)."""
    from clasp_cli.dsl.plan_text import step_text
    from clasp_cli.execution import Executor
    from clasp_cli.garments import make_garment
    from clasp_cli.primitives import ArmState, ExpandContext, Grounding, expand_step
    from clasp_cli.robot.recorder import RecordingRobot
    from clasp_cli.robot.session import task_in_workspace
    from clasp_cli.sim import initial
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.rigid import scene_parts

    task = task_in_workspace(loaded, workspace).task
    mesh = make_garment(task.garment, variant)
    rest = initial.flat_pose(mesh.vertices, 0.003)  # the cloth's resting height (its collision margin)
    if seed is not None:  # the scene generator's first draws, as ClothScene makes them
        keep_out = initial.keep_out_parts(scene_parts(task.scene))
        rest = initial.flat_placement(rest, np.random.default_rng(seed), Camera(), 0.003, keep_out)
    points = {n: rest[i].copy() for n, i in mesh.keypoint_vertices.items()}
    dt = 1 / workspace.control_rate_hz
    robot = RecordingRobot.for_garment(task.garment, dt, Camera(), workspace.home(), task.scene.floor_z())
    executor = Executor(robot)
    grounding = Grounding(points, task.scene, flat={k: p[:2] for k, p in points.items()})
    state = ArmState(positions=robot.gripper_positions())
    library, labels = workspace.primitives(), []
    for index, step in enumerate(loaded.example.steps):
        before = len(executor.record)
        context = ExpandContext(library[step.primitive], grounding, state, task.family)
        executor.play(expand_step(step, context))
        labels += [f"step {index + 1} ({step_text(step)})"] * (len(executor.record) - before)
    return executor.record, labels
