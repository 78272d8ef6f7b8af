"""Which task file an instruction asks for: family, garment and requirement must all agree.

`clasp run "fold the towel"` needs the task file (scene, success criterion). Each task's phrasings are
read with the same rules as the instruction, and a task matches when one of its phrasings asks for the
same thing: "fold the towel from top to bottom" matches a task phrased "fold the towel in half from top to
bottom" and not fold-towel, whose phrasings fold left to right or leave the direction open. Both seen and
unseen tasks are candidates: this picks a success criterion, it shows no example to a planner.
"""

from __future__ import annotations

from functools import lru_cache

from clasp_cli.dsl.task_library import TaskLibrary
from clasp_cli.dsl.task_spec import TaskSpec
from clasp_cli.planning.reading.intent import Intent, parse_instruction


def _requirement(intent: Intent) -> tuple:
    return tuple(c.signature() for c in intent.clauses)


@lru_cache(maxsize=1024)
def _phrasing_requirement(phrasing: str, garment: str) -> tuple:
    return _requirement(parse_instruction(phrasing, garment))


def resolve_task(instruction: str, garment: str | None, library: TaskLibrary) -> TaskSpec | None:
    """The task whose intent matches the instruction's, or None (no task asks for exactly this)."""
    intent = parse_instruction(instruction, garment)
    if intent.problems or intent.garment is None or intent.family is None:
        return None
    wanted = _requirement(intent)
    matches: list[tuple[int, str, TaskSpec]] = []
    for loaded in library:
        task = loaded.task
        if task.garment != intent.garment or task.family != intent.family:
            continue
        for phrasing in task.instructions:
            if _phrasing_requirement(phrasing, task.garment) == wanted:
                # Prefer the plain task (no requirement suffix) when several tasks share a phrasing.
                matches.append((0 if task.requirement is None else 1, task.id, task))
                break
    return min(matches, key=lambda m: (m[0], m[1]))[2] if matches else None
