"""Ray tasks for the commands that fan work out (`clasp bench`'s trials, `clasp dataset generate`'s shards).

One place imports Ray (the optional extra, `pip install "clasp-cloth[ray]"`), joins or starts a cluster
and streams each task's result back as it finishes. Ray is imported only when a command asks for the ray
executor, never at module level, so `clasp --help` and the light commands never load it.

A task runs `fn(item, shared)` on a cluster worker, one CPU each (Ray sets OMP_NUM_THREADS to the task's
CPUs, so numpy's BLAS and torch run one thread a task, as the local executors' workers do); `shared` is
put in the object store once, not sent with every task. Results come back to the driver, which writes
them: a cluster needs no shared folder for the records or the shards.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import Any, TypeVar

RAY_HINT = 'install the extra: pip install "clasp-cloth[ray]"'

Item = TypeVar("Item")


class RayMissing(RuntimeError):
    """The ray executor was asked for and Ray is not installed; `hint` says how to install it."""

    hint = RAY_HINT


class RayUnreachable(RuntimeError):
    """No Ray cluster at the address given (or none running, for "auto")."""

    hint = "start one with `ray start --head` (and `ray start --address HEAD:6379` on each worker node)"


def require_ray():
    """The `ray` module, or RayMissing (before any work starts, so a command can refuse cleanly)."""
    try:
        import ray
    except ImportError as exc:
        raise RayMissing(f"--executor ray needs Ray, which is not installed here ({exc})") from None
    return ray


def connect(address: str | None = None):
    """Ray, initialised: this process's running session if there is one, else `address` ("auto": the
    cluster `ray start` made on this machine; "ray://host:10001": a remote head), else Ray's own choice
    (RAY_ADDRESS, then a cluster started on this machine, then a new local one with a CPU per core)."""
    ray = require_ray()
    if not ray.is_initialized():
        try:
            ray.init(address=address, ignore_reinit_error=True, log_to_driver=False)
        except (ConnectionError, SystemExit) as exc:  # Ray exits when a given address does not answer
            where = f"at {address}" if address else "to join or start"
            raise RayUnreachable(f"no Ray cluster {where} ({type(exc).__name__}: {exc})") from None
    return ray


def run_tasks(
    fn: Callable[[Item, Any], Any],
    items: Iterable[Item],
    shared: Any = None,
    address: str | None = None,
    on_failure: Callable[[Item, Exception], Any] | None = None,
) -> Iterator[tuple[Item, Any]]:
    """(item, fn(item, shared)) for every item, as each task finishes (in no fixed order).

    A task that raised, or whose worker or node was lost, gives `on_failure(item, error)` instead, or,
    without `on_failure`, stops the stream with that error. Tasks still pending when the stream stops
    (an error, Ctrl-C, the consumer closing it) are cancelled."""
    items = list(items)
    if not items:
        return
    ray = connect(address)
    remote = ray.remote(num_cpus=1)(fn)
    shared_ref = ray.put(shared)
    refs = {remote.remote(item, shared_ref): item for item in items}
    pending = list(refs)
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            ref = done[0]
            try:
                result = ray.get(ref)
            except Exception as exc:  # the task raised (RayTaskError) or its worker died
                if on_failure is None:
                    raise
                result = on_failure(refs[ref], exc)
            yield refs[ref], result
    finally:
        for ref in pending:
            ray.cancel(ref)
