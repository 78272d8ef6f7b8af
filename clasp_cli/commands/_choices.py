"""The closed sets the command line takes, as Literal types: typer shows them in help and completion and
rejects anything else as a usage error (exit 2) listing the choices.

They mirror constants defined elsewhere (planners, servers, backends, families, schema kinds...), kept
here as literals so `clasp --help` imports nothing heavy (the planners' are their registry's names:
planning/factory.py imports no planner); tests/test_cli_help.py checks that each equals its source. Open
sets with aliases (garment names: "T-shirt", "tee") stay strings, with completion.
"""

from __future__ import annotations

from typing import Literal

from clasp_cli.garments.ontology import CATEGORIES
from clasp_cli.planning.factory import PLANNERS, planner_help

# from the registry: a planner registered in planning/factory.py is a choice at once
PlannerName = Literal[PLANNERS]  # type: ignore[valid-type]
PLANNER_HELP = planner_help()
KeypointSource = Literal["model", "oracle"]
ConstrainName = Literal["none", "grammar", "json"]
ServerName = Literal["auto", "llamacpp", "vllm", "ollama", "openai"]
ExecutorName = Literal["local", "ray"]
PlanForm = Literal["text", "yaml"]
FmtForm = Literal["clasp", "yaml"]
BackendName = Literal["pybullet", "mujoco"]
InitialState = Literal["flat", "rotated", "crumpled"]
FamilyName = Literal["fold", "flatten", "hang", "place"]
SchemaKind = Literal[
    "plan",
    "task",
    "primitive",
    "keypoints",
    "plan-model",
    "workspace",
    "multidof",
    "waypoints",
    "joint-trajectory",
]
SplitName = Literal["train", "val", "test"]
ListFormat = Literal["table", "plain", "json"]
KeypointsFormat = Literal["table", "clasp", "coco"]

GARMENTS = CATEGORIES  # one per garment card


def complete_garment(incomplete: str) -> list[str]:
    return [g for g in GARMENTS if g.startswith(incomplete)]


def complete_task_id(incomplete: str) -> list[str]:
    """Task ids for shell completion (reads the task folders; a broken one completes nothing)."""
    try:
        from clasp_cli.dsl.task_library import default_tasks

        return [t for t in default_tasks().ids() if t.startswith(incomplete)]
    except Exception:  # noqa: BLE001 - completion must never crash the shell
        return []
