"""Typer commands, one module per command group. Modules import only light things at top level:
torch, pybullet and cv2 are imported inside the command functions that need them."""

from __future__ import annotations

import importlib

import typer

# Command modules in the order `clasp --help` lists them. Each exposes `register(app)`.
COMMAND_MODULES: tuple[str, ...] = (
    "validate",
    "fmt",
    "schema",
    "tasks",
    "plan",
    "run",
    "execute",
    "bench",
    "report",
    "dataset",
    "train",
    "detect",
    "evaluate",
    "sim",
)


def register_all(app: typer.Typer) -> None:
    for name in COMMAND_MODULES:
        importlib.import_module(f"clasp_cli.commands.{name}").register(app)
