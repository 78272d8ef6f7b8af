"""Can two real arms play the shipped tasks? Every task's example plan, on several garment instances,
expanded in a workspace (default: the built-in one), timed, and solved in joint space (IK at every
knot, joint limits, the arms' clearance: clasp_cli/robot/joint_space.py).

    python benchmarks/robot_reach.py [--workspace cell.yaml] [--instances 3] [--flat-seeds N]
        [--json out.json]

Prints per task how many instances the arms can play, and the first failure's message.
"""

from __future__ import annotations

import argparse
import json
import sys
import time


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workspace", default=None, help="workspace YAML (default: the built-in one)")
    parser.add_argument(
        "--instances", type=int, default=3, help="garment instances per task (train and test)"
    )
    parser.add_argument("--tasks", default="*", help="task id pattern")
    parser.add_argument(
        "--flat-seeds",
        type=int,
        default=0,
        help="also lay each instance as the flat starts of seeds 0..N-1 do (default: canonical pose only)",
    )
    parser.add_argument(
        "--max-tilt", type=float, default=None, help="largest tool lean, degrees (default: the workspace's)"
    )
    parser.add_argument("--json", default=None, help="write the per-instance records here")
    args = parser.parse_args(argv)
    import fnmatch

    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.garments import variants
    from clasp_cli.motion import MotionLimits
    from clasp_cli.robot.joint_space import RobotMotionError, to_joint_space
    from clasp_cli.robot.reach import example_chunks
    from clasp_cli.robot.workspace import load_workspace
    from clasp_cli.sim.initial import InitialStateError

    workspace, _ = load_workspace(args.workspace)
    library = default_tasks()
    records, total_ok, total = [], 0, 0
    started = time.perf_counter()
    if args.max_tilt is not None:
        workspace = workspace.model_copy(update={"max_tool_tilt_deg": args.max_tilt})
    with workspace.dual_arm() as arms:
        for task_id in [t for t in library.ids() if fnmatch.fnmatch(t, args.tasks)]:
            loaded = library[task_id]
            pool = variants(loaded.task.garment, "train")[: (args.instances + 1) // 2]
            pool += variants(loaded.task.garment, "test")[: args.instances // 2]
            ok, first_failure = 0, ""
            cases = [(int(v), seed) for v in pool for seed in [None, *range(args.flat_seeds)]]
            for variant, seed in cases:
                where = {} if seed is None else {"seed": seed}
                try:
                    chunks, labels = example_chunks(loaded, workspace, variant, seed)
                except InitialStateError as exc:  # the garment cannot lie there clear of the cell's box
                    first_failure = first_failure or str(exc)
                    records.append({"task": task_id, "variant": variant, **where, "ok": False,
                                    "error": str(exc)})  # fmt: skip
                    continue
                try:
                    plan = to_joint_space(
                        chunks, labels, arms, workspace.base_from_table(), MotionLimits.uniform()
                    )
                    ok += 1
                    records.append({"task": task_id, "variant": variant, **where, "ok": True,
                                    "duration_s": round(plan.duration, 3),
                                    "tracking_error_mm": round(plan.tracking_error_m * 1000, 3),
                                    "min_clearance_cm": round(plan.min_clearance_m * 100, 2)})  # fmt: skip
                except RobotMotionError as exc:
                    first_failure = first_failure or str(exc)
                    records.append({"task": task_id, "variant": variant, **where, "ok": False,
                                    "error": str(exc)})  # fmt: skip
            total_ok, total = total_ok + ok, total + len(cases)
            print(f"{task_id:28s} {ok}/{len(cases)}  {first_failure}", flush=True)
    print(f"all: {total_ok}/{total} task instances playable ({time.perf_counter() - started:.0f} s)")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as out:
            json.dump(records, out, indent=1)
    return 0 if total_ok == total else 1


if __name__ == "__main__":
    sys.exit(main())
