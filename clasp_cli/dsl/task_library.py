"""The task library: every task file found in the task folders, registered by id."""

from __future__ import annotations

import fnmatch
from functools import lru_cache
from pathlib import Path

from clasp_cli.dsl.diagnostics import DslError
from clasp_cli.dsl.files import LoadedTask, load_task
from clasp_cli.dsl.primitive_spec import PrimitiveLibrary, default_primitives
from clasp_cli.paths import task_dirs


class TaskLibrary:
    def __init__(self, tasks: dict[str, LoadedTask], warnings: list[str] | None = None):
        self.tasks = tasks
        self.warnings = warnings or []  # what was applied or ignored that the user may not have meant

    def __contains__(self, task_id: str) -> bool:
        return task_id in self.tasks

    def __getitem__(self, task_id: str) -> LoadedTask:
        return self.tasks[task_id]

    def __iter__(self):
        return iter(self.tasks.values())

    def __len__(self) -> int:
        return len(self.tasks)

    def ids(self) -> list[str]:
        return list(self.tasks)

    def seen(self) -> list[LoadedTask]:
        """Tasks whose example plans a planner may see. Unseen tasks are never shown to a planner."""
        return [t for t in self.tasks.values() if t.task.split == "seen"]

    def select(self, pattern: str | None) -> list[LoadedTask]:
        """Tasks whose id matches a glob (comma-separated globs allowed), in id order."""
        if not pattern:
            return list(self.tasks.values())
        globs = [p.strip() for p in pattern.split(",") if p.strip()]
        return [t for i, t in self.tasks.items() if any(fnmatch.fnmatch(i, g) for g in globs)]

    @classmethod
    def from_dirs(cls, dirs: list[Path], library: PrimitiveLibrary | None = None) -> TaskLibrary:
        library = library or default_primitives()
        tasks: dict[str, LoadedTask] = {}
        problems, warnings = [], []
        for index, folder in enumerate(dirs):
            if not Path(folder).is_dir():
                where = "the shipped task folder" if index == 0 else "the CLASP_TASK_PATH entry"
                warnings.append(f"{where} {folder} is not a folder: no tasks read from it")
                continue
            for path in sorted(Path(folder).glob("*.yaml")):
                try:
                    loaded = load_task(path, library)
                except DslError as exc:
                    problems += exc.diagnostics
                    continue
                earlier = tasks.get(loaded.task.id)
                if earlier is not None:  # later folders override the shipped library: say so
                    warnings.append(f"task {loaded.task.id!r} in {path} replaces the one in {earlier.path}")
                tasks[loaded.task.id] = loaded
        if problems:
            raise DslError(problems)
        return cls(dict(sorted(tasks.items())), warnings)


@lru_cache(maxsize=1)
def default_tasks() -> TaskLibrary:
    """The tasks of the shipped folder and CLASP_TASK_PATH, from the user cache when no task file, no
    primitive file and no code reading them changed: parsing 31 task files took 60 ms of every
    `clasp tasks list` (issue 19). A library with a broken file raises, as it did, and is not kept."""
    from clasp_cli.cache import cached, digest, files_key
    from clasp_cli.dsl.primitive_spec import primitives_key

    dirs = task_dirs()
    key = digest(files_key(dirs), primitives_key())
    return cached("tasks", key, lambda: TaskLibrary.from_dirs(dirs))
