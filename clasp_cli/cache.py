"""A per-user cache of what is slow to build and a pure function of files and code: the plan grammar's
parser, the primitive library and the task library (issue 19: on every start `clasp validate` spent 16 ms
building the parser and 17 ms reading primitives/*.yaml, `clasp tasks list` 60 ms more reading
tasks/*.yaml with PyYAML's pure-Python parser).

Each entry is one file, `<folder>/<name>.pickle`: a first line holding the key (a digest of everything
the value depends on), then the pickled value. A wrong key, a damaged or unreadable entry and an
unwritable folder all mean building the value again, never a different result. Entries are written to a
temporary file and renamed, so a concurrent reader sees the old entry or the new one, never half of one.

The folder: CLASP_CACHE_DIR when set (an empty value turns the cache off), else
$XDG_CACHE_HOME/clasp, else ~/.cache/clasp. It is made private (0700): entries are pickles, to be read
only by the user who wrote them.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")


def cache_dir() -> Path | None:
    """Where entries live, or None when the cache is off (CLASP_CACHE_DIR set to an empty value)."""
    chosen = os.environ.get("CLASP_CACHE_DIR")
    if chosen is not None:
        return Path(chosen).expanduser() if chosen else None
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "clasp"


def digest(*parts: str | bytes) -> str:
    """A key from the parts a value depends on, each length-prefixed: ("ab", "c") is not ("a", "bc")."""
    h = hashlib.sha256()
    for part in parts:
        data = part.encode("utf-8", "surrogatepass") if isinstance(part, str) else part
        h.update(len(data).to_bytes(8, "little") + data)
    return h.hexdigest()


def code_stamp(paths: Iterable[Path], *versions: str) -> str:
    """What identifies the code that builds a value: Python's and clasp's versions, the given library
    versions, and the size and modification time of each source file (an edited checkout keeps its
    version number)."""
    from clasp_cli import __version__

    parts = [sys.version, __version__, *versions]
    for path in paths:
        try:
            st = os.stat(path)
            parts.append(f"{path}:{st.st_size}:{st.st_mtime_ns}")
        except OSError:
            parts.append(f"{path}:?")
    return digest(*parts)


MAX_READ = 2_000_000  # as clasp_cli.dsl.yaml_source.MAX_BYTES: a bigger file is refused by the loader


def files_key(folders: Iterable[Path], pattern: str = "*.yaml") -> str:
    """The names and contents of the files matching `pattern` in each folder, and which folders exist.

    Only regular files of at most MAX_READ bytes are read: a FIFO would block the open and a device read
    forever; those count by their kind (the loader that reads them reports them, and nothing is stored)."""
    import stat

    parts: list[str | bytes] = []
    for folder in folders:
        parts.append(f"folder {folder} {Path(folder).is_dir()}")
        for path in sorted(Path(folder).glob(pattern)):
            try:
                st = os.stat(path)
                if stat.S_ISREG(st.st_mode) and st.st_size <= MAX_READ:
                    with open(path, "rb") as handle:
                        parts += [str(path), handle.read(MAX_READ + 1)]
                    continue
                parts.append(f"{path} mode {st.st_mode} size {st.st_size}")
            except OSError as exc:
                parts.append(f"{path} unreadable {exc.errno}")
    return digest(*parts)


def cached(name: str, key: str, build: Callable[[], T]) -> T:
    """The value stored under `name` when it was stored with `key`; otherwise `build()`, stored.

    `name` is the entry's file name: a value that changes (a file edited) replaces its entry instead of
    adding one, so the folder holds one entry per thing cached. `build` may raise: nothing is stored."""
    folder = cache_dir()
    if folder is None:
        return build()
    path = folder / f"{name}.pickle"
    try:
        with open(path, "rb") as handle:
            if handle.readline() == key.encode("ascii") + b"\n":
                return pickle.load(handle)
    except FileNotFoundError:
        pass
    except Exception:  # noqa: BLE001 - a damaged or stale entry (any unpickling error): build it again
        pass
    value = build()
    _store(path, key, value)
    return value


def _store(path: Path, key: str, value: object) -> None:
    try:
        path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
        data = key.encode("ascii") + b"\n" + pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except (OSError, pickle.PicklingError, TypeError, AttributeError, RecursionError):
        pass  # a read-only home, a full disk, a value that does not pickle: no cache, the same result
