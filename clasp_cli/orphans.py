"""Worker processes that end with their parent.

A pool worker blocks on its task queue; when the parent is killed outright (SIGKILL, an out-of-memory
kill, a default SIGTERM) nothing tells it, so it finished the trial under way and then waited forever:
after a killed `clasp bench --workers 2`, its workers were measured still alive 20 minutes later, one of
them still simulating. `exit_with_parent` (a pool initializer's call) watches for the re-parenting that
the parent's death causes and ends the worker then.
"""

from __future__ import annotations

import os
import threading
import time

ORPHAN_EXIT_CODE = 143  # as if terminated: the parent that would have read it is gone


def _watch(parent: int, period: float) -> None:
    while True:
        time.sleep(period)
        if os.getppid() != parent:
            os._exit(ORPHAN_EXIT_CODE)  # no cleanup to wait for: the parent owned every file


def exit_with_parent(period: float = 0.5) -> None:
    """From now on, end this process within `period` seconds of its parent's death (POSIX: the
    orphan is re-parented, so its parent id changes; elsewhere a no-op)."""
    if os.name != "posix":
        return
    threading.Thread(target=_watch, args=(os.getppid(), period), name="exit-with-parent", daemon=True).start()
