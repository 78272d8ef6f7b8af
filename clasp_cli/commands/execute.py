"""`clasp execute`: a real depth frame to a trajectory in the robot's base frame (docs/robot.md)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from clasp_cli.commands._choices import (
    PLANNER_HELP,
    ConstrainName,
    PlannerName,
    ServerName,
    complete_garment,
    complete_task_id,
)
from clasp_cli.commands._common import (
    EXIT_OK,
    EXIT_USAGE,
    err_console,
    fail,
    fail_dsl,
    load_plan_file,
    note,
    print_json,
    quiet,
    require_file,
    require_writable_dir,
)
from clasp_cli.commands._llm_options import (
    BUDGET,
    CONSTRAIN,
    LLM_URL,
    MAX_REPAIRS,
    MODEL,
    RETRIES,
    SERVER,
    STRICT,
    TIMEOUT,
    llm_planner_options,
)

CYCLE_DIR = "cycles"


def execute(
    instruction: str = typer.Argument(None, help='What to do, e.g. "fold the towel". Optional with --task.'),
    depth: Path = typer.Option(
        ..., "--depth", "-d", help="The depth frame: .npy (float metres) or .png (16-bit millimetres)."
    ),
    workspace_file: Path | None = typer.Option(
        None,
        "--workspace",
        "-w",
        help="Workspace: table, camera, arms, receptacles (default: built in).",
    ),
    camera_info: Path | None = typer.Option(
        None, "--camera-info", help="The camera's intrinsics as a ROS CameraInfo YAML."
    ),
    intrinsics: str | None = typer.Option(
        None, "--intrinsics", help="The intrinsics as fx,fy,cx,cy (pixels)."
    ),
    camera_to_base: str | None = typer.Option(
        None,
        "--camera-to-base",
        help="The camera's optical frame in the robot's base frame: x,y,z,qx,qy,qz,qw or a YAML file "
        "with translation and rotation (see docs/robot.md).",
    ),
    task: str | None = typer.Option(
        None,
        "--task",
        "-t",
        help="Task id (default: resolved from the instruction).",
        autocompletion=complete_task_id,
    ),  # fmt: skip
    garment: str | None = typer.Option(
        None,
        "--garment",
        "-g",
        help="Garment category, when the instruction does not say.",
        autocompletion=complete_garment,
    ),  # fmt: skip
    plan_file: Path | None = typer.Option(None, "--plan", help="Use this plan (.clasp or .yaml) instead."),
    step: bool = typer.Option(
        False,
        "--step",
        help="Closed loop: write one grasp ... release cycle, then wait for the frame taken after it "
        "(--next-frame, or paths on stdin with --next-frames -).",
    ),
    next_frame: list[Path] = typer.Option(
        [], "--next-frame", help="--step: the frame after each cycle, in order (repeat the option)."
    ),
    next_frames_stdin: str | None = typer.Option(
        None, "--next-frames", help="--step: '-' reads each next frame's path as a line on stdin."
    ),
    max_cycles: int | None = typer.Option(None, "--max-cycles", min=1, help="--step: most cycles."),
    joints: bool = typer.Option(
        True,
        "--joints/--no-joints",
        help="Solve the workspace's arms in joint space (IK, joint limits, clearance) and write "
        "*.joints.json; a step the arms cannot do fails before anything is written for it.",
    ),
    checkpoint: Path | None = typer.Option(
        None, "--checkpoint", help="Detector checkpoint (default: shipped)."
    ),
    planner: PlannerName = typer.Option("embedded", "--planner", help=PLANNER_HELP),
    llm_url: str | None = LLM_URL,
    model: str | None = MODEL,
    constrain: ConstrainName = CONSTRAIN,
    server: ServerName = SERVER,
    strict: bool = STRICT,
    timeout: float = TIMEOUT,
    retries: int = RETRIES,
    max_repairs: int = MAX_REPAIRS,
    budget: float = BUDGET,
    outdir: Path = typer.Option(Path("runs/execute"), "-o", "--output", help="Folder for the files."),
    as_json: bool = typer.Option(False, "--json", help="Print the result record as JSON."),
) -> None:
    """Plan and time a task on a real depth frame: detect keypoints, plan, validate, expand the
    primitives, time them with TOPP-RA, and write the grippers' trajectory in the robot's base frame.
    No simulator runs.

    Writes to OUTDIR: plan.clasp, keypoints.json, topdown.png (what the detector saw),
    trajectory.multidof.json (MultiDOFJointTrajectory-like), trajectory.waypoints.json (MoveIt-style pose
    waypoints), trajectory.task-frame.json (clasp-trajectory/1) and result.json; with --step, each
    cycle's files under cycles/ as soon as it is planned, one JSON line on stdout per cycle.

    [bold]Examples[/]

      clasp execute "fold the towel" --depth frame.png --camera-info camera_info.yaml
        --camera-to-base 0.1,0.4,1.3,1,0,0,0 --workspace cell.yaml

      clasp execute "flatten the towel" -d f0.npy -w cell.yaml --step --next-frames -
    """
    if step and next_frame and next_frames_stdin:
        raise fail("give --next-frame or --next-frames -, not both", code=EXIT_USAGE)
    if next_frames_stdin not in (None, "-"):
        raise fail("--next-frames takes '-' (paths on stdin)", "or repeat --next-frame PATH", code=EXIT_USAGE)
    if (next_frame or next_frames_stdin) and not step:
        raise fail("--next-frame and --next-frames belong to --step", "add --step", code=EXIT_USAGE)
    if instruction is None and task is None and plan_file is None:
        raise fail("give an instruction, --task ID or --plan FILE", code=EXIT_USAGE)
    require_file(depth)
    for frame in next_frame:
        require_file(frame)
    require_writable_dir(outdir)

    from clasp_cli.dsl.diagnostics import DslError
    from clasp_cli.robot.workspace import load_workspace

    try:
        workspace, ws_path = load_workspace(workspace_file)
    except DslError as exc:
        raise fail_dsl(exc) from None
    setup = _camera_setup(workspace, ws_path, camera_info, intrinsics, camera_to_base)

    plan = load_plan_file(plan_file)
    from clasp_cli.commands.run import _resolve_task

    loaded, _derived = _resolve_task(
        instruction or (plan.instruction if plan else "") or "", task, garment, plan.garment if plan else None
    )
    instruction = instruction or (
        plan.instruction if plan and plan.instruction else loaded.task.instructions[0]
    )
    options: dict = {}
    if planner == "llm":
        options = llm_planner_options(
            llm_url=llm_url, model=model, constrain=constrain, server=server, strict=strict,
            timeout=timeout, retries=retries, max_repairs=max_repairs, budget=budget,
        )  # fmt: skip

    from clasp_cli.perception.detector import Detector
    from clasp_cli.robot.depth_io import DepthFrameError
    from clasp_cli.robot.session import ExecuteError, FrameObserver, run_execute
    from clasp_cli.sim.camera import Camera

    if setup.intrinsics.distorted:
        err_console.print(
            "[yellow]warning:[/] the camera info has distortion; the frame is used as rectified"
        )
    observer = FrameObserver(
        Detector.load(str(checkpoint) if checkpoint else None), loaded.task.garment, setup, workspace,
        Camera(), next_frames=_next_frames(next_frame, next_frames_stdin == "-"),
    )  # fmt: skip
    cycles_dir = outdir / CYCLE_DIR
    written: list[dict] = []

    def on_cycle_written(n: int, cycle_plan, joint_plan) -> None:
        if not step:
            return  # the whole plan is one trajectory: written below
        files = _write_trajectories(cycle_plan, workspace, cycles_dir, f"{n:03d}", joint_plan)
        entry = {"event": "cycle", "cycle": n, "duration_s": round(cycle_plan.duration, 4),
                 "files": {k: str(v) for k, v in files.items()}, "awaiting": "the next frame"}  # fmt: skip
        written.append(entry)
        # a driver reads this line, plays the cycle, and answers with the next frame's path
        sys.stdout.write(json.dumps(entry) + "\n")
        sys.stdout.flush()

    def on_cycle(record) -> None:
        note(f"cycle {record['cycle']} ({record['kind']}): {record['steps']} -> "
             f"{record['decision']['action']}: {record['decision']['why']}")  # fmt: skip

    from clasp_cli.garments import GarmentError
    from clasp_cli.planning import PlanningError
    from clasp_cli.robot.joint_space import RobotMotionError

    if step:
        cycles_dir.mkdir(parents=True, exist_ok=True)
    arms = None
    if joints:
        arms = workspace.dual_arm()
    import contextlib

    # whole-plan mode is one long computation (detection, planning, IK at every centimetre): say what it
    # is doing on stderr; step mode talks on stdout and waits on stdin, so it stays quiet there
    busy = (
        err_console.status(f"{loaded.task.id}: detecting, planning, timing and solving the arms")
        if not (step or as_json or quiet())
        else contextlib.nullcontext()
    )
    try:
        with busy:
            result = run_execute(
                loaded, instruction, workspace, observer, depth, planner, options, plan, step, max_cycles,
                on_cycle_written, on_cycle, arms,
            )  # fmt: skip
    except RobotMotionError as exc:
        raise fail(
            f"the workspace's arms cannot play the plan: {exc}",
            "move the garment or the arms (the workspace file), or pass --no-joints for Cartesian files only",
        ) from None
    except DslError as exc:
        raise fail_dsl(exc) from None
    except PlanningError as exc:
        if exc.diagnostics:
            from clasp_cli.commands._common import print_diagnostics

            print_diagnostics(exc.diagnostics)
        raise fail(exc.message) from None
    except (DepthFrameError, ExecuteError, GarmentError) as exc:
        raise fail(str(exc)) from None
    finally:
        if arms is not None:
            arms.close()
    files = _write_outputs(result, workspace, outdir)
    record = _record(result, workspace, files, written)
    from clasp_cli.io_utils import write_text_atomic

    write_text_atomic(outdir / "result.json", json.dumps(record, indent=2) + "\n")
    if as_json:
        print_json(record)
    elif not step:
        err_console.print(f"{result.task}: {result.stopped}; files in {outdir}", highlight=False)
    raise typer.Exit(EXIT_OK)


def _next_frames(paths: list[Path], stdin: bool):
    yield from (str(p) for p in paths)
    if stdin:
        for line in sys.stdin:
            line = line.strip()
            if not line or line in ("done", "stop"):
                return
            yield line


def _camera_setup(workspace, ws_path, camera_info, intrinsics_text, camera_to_base):
    """Intrinsics and the camera's pose: the command line's, else the workspace file's."""
    from clasp_cli.robot.intrinsics import Intrinsics, IntrinsicsError
    from clasp_cli.robot.session import CameraSetup

    if camera_info is not None and intrinsics_text is not None:
        raise fail("give --camera-info or --intrinsics, not both", code=EXIT_USAGE)
    try:
        if camera_info is not None:
            require_file(camera_info)
            intr = Intrinsics.load(camera_info)
        elif intrinsics_text is not None:
            intr = Intrinsics.parse(intrinsics_text)
        elif workspace.camera.info is not None:
            base = ws_path.parent if ws_path is not None else Path(".")
            intr = Intrinsics.load(base / workspace.camera.info)
        elif workspace.camera.intrinsics is not None:
            intr = Intrinsics(*workspace.camera.intrinsics)
        else:
            raise fail(
                "no camera intrinsics", "pass --camera-info FILE or --intrinsics fx,fy,cx,cy", code=EXIT_USAGE
            )
    except IntrinsicsError as exc:
        raise fail(str(exc)) from None
    if camera_to_base is not None:
        pose = _parse_pose(camera_to_base)
    elif workspace.camera.to_base is not None:
        pose = workspace.camera.to_base.transform()
    else:
        raise fail(
            "no camera pose",
            "pass --camera-to-base x,y,z,qx,qy,qz,qw (or set camera.to_base in the workspace)",
            code=EXIT_USAGE,
        )  # fmt: skip
    return CameraSetup(intr, pose)


def _parse_pose(text: str):
    from pydantic import ValidationError

    from clasp_cli.robot.workspace import Pose

    path = Path(text)
    if path.suffix.lower() in (".yaml", ".yml", ".json"):
        require_file(path)
        from clasp_cli.dsl.diagnostics import DslError
        from clasp_cli.dsl.yaml_source import load_yaml_model

        try:
            return load_yaml_model(path, Pose).transform()
        except DslError as exc:
            raise fail_dsl(exc) from None
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 7:
        raise fail(f"--camera-to-base {text!r}: expected x,y,z,qx,qy,qz,qw or a YAML file", code=EXIT_USAGE)
    try:
        return Pose(translation=tuple(values[:3]), rotation=tuple(values[3:])).transform()
    except ValidationError as exc:
        raise fail(f"--camera-to-base: {exc.errors()[0]['msg']}", code=EXIT_USAGE) from None


def _write_trajectories(
    plan, workspace, folder: Path, stem: str = "trajectory", joint_plan=None
) -> dict[str, Path]:
    """`stem`.multidof.json and .waypoints.json (base frame), .task-frame.json (clasp-trajectory/1),
    and .joints.json (one JointTrajectory per arm) when the arms were solved."""
    from clasp_cli.io_utils import write_text_atomic
    from clasp_cli.motion import export_trajectory
    from clasp_cli.robot.formats import ToolPath, joint_document, multidof_document, waypoint_document

    folder.mkdir(parents=True, exist_ok=True)
    path = ToolPath(plan, workspace.base_from_table())
    files = {kind: folder / f"{stem}.{kind}.json" for kind in ("multidof", "waypoints", "task-frame")}
    write_text_atomic(files["multidof"], multidof_document(path, workspace.frame).model_dump_json(indent=1))
    write_text_atomic(files["waypoints"], waypoint_document(path, workspace.frame).model_dump_json(indent=1))
    export_trajectory(plan, files["task-frame"])
    if joint_plan is not None:
        files["joints"] = folder / f"{stem}.joints.json"
        doc = joint_document(joint_plan, workspace.frame, workspace.robot_name())
        write_text_atomic(files["joints"], doc.model_dump_json(indent=1))
    return files


def _write_outputs(result, workspace, outdir: Path) -> dict[str, Path]:
    from clasp_cli.io_utils import write_bytes_atomic, write_text_atomic
    from clasp_cli.pictures import depth_picture

    files = {"plan": outdir / "plan.clasp", "keypoints": outdir / "keypoints.json"}
    write_text_atomic(files["plan"], result.plan_text)
    write_text_atomic(files["keypoints"], result.observation.keypoints.to_json())
    from clasp_cli.pictures import png_bytes

    files["topdown"] = outdir / "topdown.png"
    picture = depth_picture(result.observation.depth, result.observation.keypoints,
                            text=f"{result.task}: the first frame, seen from above")  # fmt: skip
    write_bytes_atomic(files["topdown"], png_bytes(picture))
    if result.trajectory is not None:
        whole = _joined(result.joint_plans)
        files.update(_write_trajectories(result.trajectory, workspace, outdir, joint_plan=whole))
    return files


def _joined(plans):
    """The cycles' joint plans one after the other (each starts where the last ended)."""
    if not plans:
        return None
    if len(plans) == 1:
        return plans[0]
    from dataclasses import replace

    from clasp_cli.motion import Trajectory

    offset, events = 0.0, []
    for p in plans:
        events += [e.shifted(offset) for e in p.events]
        offset += p.duration
    arms = {arm: Trajectory.concat([p.trajectories[arm] for p in plans]) for arm in plans[0].trajectories}
    return replace(plans[0], trajectories=arms, events=tuple(events),
                   tracking_error_m=max(p.tracking_error_m for p in plans),
                   min_clearance_m=min(p.min_clearance_m for p in plans))  # fmt: skip


def _record(result, workspace, files, written) -> dict:
    from clasp_cli.provenance import provenance

    return {
        "task": result.task,
        "instruction": result.instruction,
        "mode": result.mode,
        "frame_id": workspace.frame,
        "plan": result.plan_text,
        "stopped": result.stopped,
        "duration_s": round(result.trajectory.duration, 4) if result.trajectory is not None else 0.0,
        "frames": result.frames,
        "cycles": result.cycles,
        "written_cycles": written,
        "loop": result.loop,
        "planning": result.planning,
        "timings": {k: round(v, 4) for k, v in result.timings.items()},
        "joint_space": _joint_summary(result.joint_plans),
        "files": {k: str(v) for k, v in files.items()},
        "versions": provenance(),
    }


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel="Episodes")(execute)


def _joint_summary(plans) -> dict:
    if not plans:
        return {}
    return {
        "tracking_error_mm": round(max(p.tracking_error_m for p in plans) * 1000, 3),
        "min_clearance_cm": round(min(p.min_clearance_m for p in plans) * 100, 2),
        "duration_s": round(sum(p.duration for p in plans), 4),
    }
