"""`clasp sim render`: one garment in the PyBullet cloth world, seen by the top-down depth camera."""

from __future__ import annotations

from pathlib import Path

import typer

from clasp_cli.commands._choices import GARMENTS, BackendName, InitialState, complete_garment
from clasp_cli.commands._common import (
    BACKEND_HELP,
    EXIT_USAGE,
    check_backend_option,
    console,
    fail,
    print_json,
)
from clasp_cli.sim import DEFAULT_BACKEND

sim_app = typer.Typer(
    help="The cloth world (PyBullet, or MuJoCo): procedural garments, scenes, depth camera.",
    no_args_is_help=True,
)

_RENDER_EPILOG = (
    "Examples:\n\n"
    "  clasp sim render --garment tshirt --variant 3 -o frame.png\n\n"
    "  clasp sim render --garment towel --state crumpled --seed 7 -o towel.png --npy d.npy --json k.json\n\n"
    "  clasp sim render --garment trousers --state rotated --resolution 1.7 -o fine.png\n\n"
    "Same arguments, same files, byte for byte."
)


@sim_app.command("render", epilog=_RENDER_EPILOG)
def render(
    garment: str = typer.Option(
        ...,
        "--garment",
        "-g",
        help=f"Garment category: {', '.join(GARMENTS)}.",
        autocompletion=complete_garment,
    ),
    variant: int = typer.Option(
        0, "--variant", help="Garment instance, 0-49 (every fifth, 4, 9, ..., is a test one)."
    ),
    state: InitialState = typer.Option("flat", "--state", help="Initial state: flat, rotated or crumpled."),
    seed: int = typer.Option(0, "--seed", min=0, help="Seed of the rotated/crumpled initial state."),
    out: Path = typer.Option(
        ..., "-o", "--output", "--out", help="Colour-mapped depth picture (PNG) with keypoints labelled."
    ),
    npy: Path | None = typer.Option(None, "--npy", help="Also write the raw float32 depth (metres) as .npy."),
    json_path: Path | None = typer.Option(
        None, "--keypoints-out", help="Also write the keypoints here (KeypointSet JSON)."
    ),
    resolution: float | None = typer.Option(
        None, "--resolution", help="Mesh node spacing in cm (default 2.5; smaller is finer and slower)."
    ),
    size: int = typer.Option(224, "--size", help="Image width and height in pixels."),
    backend: BackendName = typer.Option(DEFAULT_BACKEND, "--backend", help=BACKEND_HELP),
    as_json: bool = typer.Option(
        False, "--json", help="Print what was written and the keypoints as JSON (nothing else on stdout)."
    ),
) -> None:
    """Build a garment in its initial state, render its depth image and keypoints, write the files."""
    import io

    import numpy as np

    from clasp_cli.garments.mesh import DEFAULT_SPACING, GarmentError, make_garment
    from clasp_cli.garments.ontology import canonical_garment
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.initial import STATES
    from clasp_cli.sim.render import png_bytes, project_keypoints
    from clasp_cli.sim.scene import ClothScene

    backend = check_backend_option(backend)
    if state not in STATES:
        raise fail(f"unknown state {state!r}", hint=f"use one of {', '.join(STATES)}", code=EXIT_USAGE)
    if not 32 <= size <= 2048:
        raise fail(f"--size {size} is out of range", hint="use 32 to 2048 pixels", code=EXIT_USAGE)
    spacing = DEFAULT_SPACING if resolution is None else resolution / 100.0
    try:
        mesh = make_garment(canonical_garment(garment) or garment, variant, resolution=spacing)
    except GarmentError as exc:  # an unknown garment or variant: what was typed is wrong
        raise fail(str(exc), code=EXIT_USAGE) from None
    camera = Camera.top_down(size=size)
    with ClothScene(None, mesh, state, seed, camera=camera, backend=backend) as scene:
        if not scene.status.ok:
            raise fail(f"the simulation failed while preparing the {state} state: {scene.status.reason}")
        depth = scene.observe()
        keypoints = project_keypoints(camera, depth, scene.keypoints_3d(), mesh)
    from clasp_cli.pictures import depth_picture

    title = f"{mesh.category} #{mesh.variant} ({mesh.split}), {state}, seed {seed}"
    _write(out, png_bytes(depth_picture(depth, keypoints, text=title)))
    if npy is not None:
        buffer = io.BytesIO()
        np.save(buffer, depth, allow_pickle=False)
        _write(npy, buffer.getvalue())
    if json_path is not None:
        _write(json_path, keypoints.to_json().encode())
    visible = len(keypoints.visible_names())
    if as_json:
        import json

        print_json({"picture": str(out), "depth": str(npy) if npy else None,
                    "keypoints_file": str(json_path) if json_path else None, "garment": mesh.category,
                    "variant": mesh.variant, "split": mesh.split, "state": state, "nodes": mesh.num_nodes,
                    "keypoints": json.loads(keypoints.to_json())})  # fmt: skip
        return
    console.print(
        f"{out}: {mesh.category} variant {mesh.variant} ({mesh.split}), {state}, {mesh.num_nodes} nodes, "
        f"{visible}/{len(keypoints.keypoints)} keypoints visible"
    )


def _write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


def register(app: typer.Typer) -> None:
    app.add_typer(sim_app, name="sim")
