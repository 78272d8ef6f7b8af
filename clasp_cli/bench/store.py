"""The result store: one JSON line per finished trial, flushed and fsync'd as each finishes.

A bench killed at any moment leaves at most one torn last line; `load` drops it (and `open_for_append`
cuts it off), so a resumed bench redoes exactly the trials that have no complete line: none lost,
none counted twice (the last complete line of a trial wins if one ever appears twice).
"""

from __future__ import annotations

import json
import os
from pathlib import Path


class ResultStore:
    def __init__(self, path: str | Path):
        self.path = Path(path)

    def load(self) -> dict[tuple[str, int], dict]:
        """Complete records by (task, trial)."""
        records: dict[tuple[str, int], dict] = {}
        if not self.path.exists():
            return records
        for line in self.path.read_bytes().split(b"\n"):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                continue  # a torn line from a killed run: that trial is redone
            if isinstance(record, dict) and "task" in record and "trial" in record:
                records[(record["task"], int(record["trial"]))] = record
        return records

    def _cut_torn_tail(self) -> None:
        if not self.path.exists():
            return
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            keep = data.rfind(b"\n") + 1
            with open(self.path, "r+b") as handle:
                handle.truncate(keep)

    def reset(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.path.write_bytes(b"")

    def append(self, record: dict) -> None:
        """Write one record durably: the line is on disk when this returns."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._cut_torn_tail()
        from clasp_cli.secrets import scrub

        line = scrub(json.dumps(record, separators=(",", ":"), default=_jsonable)) + "\n"
        with open(self.path, "ab") as handle:
            handle.write(line.encode("utf-8"))
            handle.flush()
            os.fsync(handle.fileno())


def _jsonable(value):
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
