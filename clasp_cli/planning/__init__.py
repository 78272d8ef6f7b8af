"""Task planning: instruction (+ garment, detected keypoints, task library) -> a checked Plan.

    planner = make_planner("embedded")            # or "llm", url=..., model=...
    result = planner.plan("fold the towel from top to bottom", "towel", keypoints, default_tasks())
    result.plan, result.task_id, result.family, result.record.to_dict()

`resolve_task(instruction, garment, library)` picks the task file an instruction asks for. Planners raise
PlanningError (message, hint, diagnostics, record) instead of returning a plan that does not check.
"""

from clasp_cli.planning.base import Attempt, Planner, PlanningError, PlanRecord, PlanResult
from clasp_cli.planning.factory import PLANNERS, make_planner
from clasp_cli.planning.resolve import resolve_task

__all__ = [
    "PLANNERS",
    "Attempt",
    "PlanRecord",
    "PlanResult",
    "Planner",
    "PlanningError",
    "make_planner",
    "resolve_task",
]
