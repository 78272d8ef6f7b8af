"""What produced a result: clasp's version and commit, and the engines' versions, for every record."""

from __future__ import annotations

import subprocess
from functools import lru_cache
from pathlib import Path

PACKAGES = ("pybullet", "mujoco", "toppra", "numpy", "torch")


@lru_cache(maxsize=1)
def provenance() -> dict[str, str | bool | None]:
    """{"clasp": version, "commit": sha or None, "dirty": bool or None, "python": ..., package: version}.

    The commit is read from the checkout the package runs from (None for an installed wheel); `dirty`
    says whether tracked files differed from it."""
    import importlib.metadata as md
    import platform

    from clasp_cli import __version__

    out: dict[str, str | bool | None] = {"clasp": __version__, "python": platform.python_version()}
    root = Path(__file__).resolve().parent.parent
    commit = dirty = None
    if (root / ".git").exists():
        try:
            commit = (
                subprocess.run(
                    ["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5
                ).stdout.strip()
                or None
            )
            status = subprocess.run(
                ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                capture_output=True, text=True, timeout=5,
            ).stdout  # fmt: skip
            dirty = bool(status.strip()) if commit else None
        except (OSError, subprocess.SubprocessError):
            commit = dirty = None
    out["commit"], out["dirty"] = commit, dirty
    for name in PACKAGES:
        try:
            out[name] = md.version(name)
        except md.PackageNotFoundError:
            out[name] = None
    return out
