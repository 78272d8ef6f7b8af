"""Where CLASP's data folders (tasks/, grammars/, primitives/) live.

In a wheel they are shipped inside the package as ``clasp_cli/_data/<name>``; in a source checkout
(editable install, or running from the repository) they are the top-level folders beside ``clasp_cli/``.
"""

from __future__ import annotations

import os
from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """The folder holding one kind of CLASP data: ``tasks``, ``grammars`` or ``primitives``."""
    for candidate in (_PACKAGE_DIR / "_data" / name, _PACKAGE_DIR.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(
        f"CLASP data folder {name!r} not found "
        f"(looked in {_PACKAGE_DIR / '_data'} and {_PACKAGE_DIR.parent}); "
        "reinstall the package with `pip install .`"
    )


def task_dirs() -> list[Path]:
    """Task folders: the shipped library, then any folders in CLASP_TASK_PATH (os.pathsep-separated)."""
    dirs = [data_dir("tasks")]
    extra = os.environ.get("CLASP_TASK_PATH", "")
    dirs += [Path(p) for p in extra.split(os.pathsep) if p]
    return dirs


def grammar_path(name: str = "plan.lark") -> Path:
    return data_dir("grammars") / name
