"""Task planning: instruction (+ garment, detected keypoints, task library) -> a checked Plan.

    planner = make_planner("embedded")            # or "llm", url=..., model=...
    result = planner.plan("fold the towel from top to bottom", "towel", keypoints, default_tasks())
    result.plan, result.task_id, result.family, result.record.to_dict()

`resolve_task(instruction, garment, library)` picks the task file an instruction asks for. Planners raise
PlanningError (message, hint, diagnostics, record) instead of returning a plan that does not check.

Names are loaded on first use (PEP 562): the command line reads the planner registry
(clasp_cli/planning/factory.py) for its choices without importing a planner or the task library.
"""

from clasp_cli.lazy import lazy_getattr

_EXPORTS = {
    "Attempt": "base",
    "Planner": "base",
    "PlanningError": "base",
    "PlanRecord": "base",
    "PlanResult": "base",
    "PLANNERS": "factory",
    "make_planner": "factory",
    "resolve_task": "reading.resolve",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_getattr(__name__, _EXPORTS)
