"""Can two real arms play what the simulator played? Simulated episodes (closed loop, as `clasp run`
runs them) in the workspace's cell, their recorded motion solved in joint space as `clasp run --arms`
does, and each GIF frame's tool point (by forward kinematics) compared with the simulated gripper.

    python benchmarks/arms_in_sim.py [--tasks 'fold-*'] [--seeds 0,1] [--backend mujoco]
                                     [--keypoints oracle|model] [--json out.json]

Prints per task how many episodes the arms can play, the first failure's message, and the largest
distance between the drawn tool and the simulated gripper over all frames.
"""

from __future__ import annotations

import argparse
import fnmatch
import json
import sys
import time


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", default="*", help="task id pattern")
    parser.add_argument("--seeds", default="0,1", help="comma-separated episode seeds")
    parser.add_argument("--backend", default="mujoco", help="cloth physics engine")
    parser.add_argument("--keypoints", default="oracle", choices=("oracle", "model"), help="keypoint source")
    parser.add_argument("--workspace", default=None, help="workspace YAML (default: the built-in one)")
    parser.add_argument("--json", default=None, help="write the per-episode records here")
    args = parser.parse_args(argv)

    import numpy as np

    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, run_episode
    from clasp_cli.motion import ArmPlan
    from clasp_cli.robot.arm_frames import solve_arm_frames
    from clasp_cli.robot.joint_space import RobotMotionError
    from clasp_cli.robot.session import task_in_workspace
    from clasp_cli.robot.workspace import load_workspace

    workspace, _ = load_workspace(args.workspace)
    library = default_tasks()
    seeds = [int(s) for s in args.seeds.split(",")]
    records, started = [], time.perf_counter()
    with workspace.dual_arm() as arms:
        for task_id in [t for t in library.ids() if fnmatch.fnmatch(t, args.tasks)]:
            loaded = task_in_workspace(library[task_id], workspace, only_used=True)
            ok, first_failure, worst = 0, "", 0.0
            for seed in seeds:
                spec = EpisodeSpec(task=loaded, instruction=loaded.task.instructions[0], seed=seed,
                                   keypoints=args.keypoints, record_frames=True,
                                   backend=args.backend)  # fmt: skip
                result = run_episode(spec)
                record = {"task": task_id, "seed": seed, "variant": result.variant,
                          "success": bool(result.success), "frames": len(result.frames)}  # fmt: skip
                if not result.motion:  # it stopped before moving (a plan it could not make)
                    records.append(record | {"arms": None, "why": result.reason})
                    continue
                try:
                    frames = solve_arm_frames(
                        result.motion, result.motion_labels, result.frame_times, workspace, arms
                    )
                except RobotMotionError as exc:
                    record |= {"arms": False, "why": str(exc)}
                    first_failure = first_failure or str(exc)
                else:
                    whole = ArmPlan.concat(result.motion)
                    gap = max(
                        float(np.linalg.norm(
                            pose.chain[-1] - whole.trajectories[arm].evaluate([min(t, whole.duration)])[0][0]
                        ))
                        for t, frame in zip(result.frame_times, frames.poses, strict=True)
                        for arm, pose in frame.items()
                    )  # fmt: skip
                    worst = max(worst, gap)
                    ok += 1
                    record |= {"arms": True, "tool_vs_gripper_mm": round(gap * 1000, 3),
                               "duration_s": round(frames.joint_plan.duration, 3)}  # fmt: skip
                records.append(record)
            moved = sum(1 for r in records if r["task"] == task_id and r["arms"] is not None)
            line = f"{task_id:32s} {ok}/{moved}  tool-gripper max {worst * 1000:5.2f} mm"
            print(line + (f"  first failure: {first_failure}" if first_failure else ""), flush=True)
    played = sum(bool(r["arms"]) for r in records)
    moved = sum(r["arms"] is not None for r in records)
    elapsed = time.perf_counter() - started
    print(
        f"total: the arms can play {played} of the {moved} episodes that moved "
        f"({len(records) - moved} stopped before moving; {elapsed:.0f} s)"
    )
    if args.json:
        from pathlib import Path

        from clasp_cli.io_utils import write_text_atomic
        from clasp_cli.provenance import provenance

        summary = {"played": played, "moved": moved, "episodes": len(records), "seeds": seeds,
                   "keypoints": args.keypoints,
                   "backend": args.backend, "commit": provenance().get("commit"),
                   "wall_s": round(elapsed, 1), "records": records}  # fmt: skip
        write_text_atomic(Path(args.json), json.dumps(summary, indent=1) + "\n")
    return 0 if played == moved else 1


if __name__ == "__main__":
    sys.exit(main())
